<mujoco model="rotormj_16x14_16_double_suction_pump">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="1e-05" gravity="0 0 0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <worldbody>
    <body name="seg4" pos="0.698 0 0">
      <inertial pos="0 0 0" mass="12.558152781104415" diaginertia="0.02157681782879067 0.033711223790837935 0.033711223790837935"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_z" type="slide"/>
      <joint name="root_ry" axis="0 1 0"/>
      <joint name="root_rz"/>
      <joint name="spin" axis="1 0 0"/>
      <geom name="seg4.geom" size="0.05862 0.07400000000000001" pos="5.551115123125783e-17 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
      <body name="seg5" pos="0.07400000000000007 0 0">
        <inertial pos="0.07799999999999996 0 0" mass="13.236971850353294" diaginertia="0.02274313230602258 0.03821614506552774 0.03821614506552774"/>
        <joint name="seg5_ry" armature="0.002088517378568979" axis="0 1 0"/>
        <joint name="seg5_rz" armature="0.002088517378568979"/>
        <geom name="seg5.geom" size="0.05862 0.07799999999999996" pos="0.07799999999999996 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
        <site name="impeller" size="0.005 0 0" pos="0.07799999999999996 0 0"/>
        <site name="impeller_unbalance" size="0.005 0 0" pos="0.07799999999999996 0 0"/>
        <body name="seg6" pos="0.15599999999999992 0 0">
          <inertial pos="0.11099999999999999 0 0" mass="18.837229171656617" diaginertia="0.032365226743185996 0.0935471135795867 0.0935471135795867"/>
          <joint name="seg6_ry" axis="0 1 0"/>
          <joint name="seg6_rz"/>
          <geom name="seg6.geom" size="0.05862 0.11099999999999999" pos="0.11099999999999999 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="seg7" pos="0.22199999999999998 0 0">
            <inertial pos="0.11099999999999999 0 0" mass="13.704569632754755" diaginertia="0.017130712040943446 0.06485002350219549 0.06485002350219549"/>
            <joint name="seg7_ry" axis="0 1 0"/>
            <joint name="seg7_rz"/>
            <geom name="seg7.geom" size="0.05 0.11099999999999999" pos="0.11099999999999999 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
            <body name="seg8" pos="0.22199999999999998 0 0">
              <inertial pos="0.07274325805744342 0 0" mass="8.446830012837095" diaginertia="0.009408516934840992 0.021336998960830078 0.021336998960830078"/>
              <joint name="seg8_ry" axis="0 1 0"/>
              <joint name="seg8_rz"/>
              <geom name="seg8.geom" size="0.0475 0.07800000000000007" pos="0.07800000000000007 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
              <site name="ob" size="0.005 0 0" pos="0.07800000000000007 0 0"/>
              <body name="seg9" pos="0.15600000000000014 0 0">
                <inertial pos="0.016000000000000014 0 0" mass="1.4272506752670735" diaginertia="0.001288985766100576 0.0007662849406730786 0.0007662849406730786"/>
                <joint name="seg9_ry" axis="0 1 0"/>
                <joint name="seg9_rz"/>
                <geom name="seg9.geom" size="0.0425 0.016000000000000014" pos="0.016000000000000014 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
              </body>
            </body>
          </body>
        </body>
        <body name="impeller.disk" pos="0.07799999999999996 0 0">
          <inertial pos="0 0 0" mass="53.8461" diaginertia="0.9679906474953618 0.7499953237476809 0.7499953237476809"/>
          <joint name="impeller.disk_ry" axis="0 1 0"/>
          <joint name="impeller.disk_rz"/>
          <geom name="impeller.geom" size="0.18952141659173713 0.02" quat="0.7071067811865476 0 0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.2 0.4 0.8 1"/>
        </body>
        <body name="impeller_unbalance.mass" pos="0.07799999999999996 0.013172541743970317 0">
          <inertial pos="0 0 0" mass="0.053899999999999997" diaginertia="5.39e-10 5.39e-10 5.39e-10"/>
          <site name="impeller_unbalance.mass"/>
        </body>
      </body>
      <body name="seg3" pos="-0.07399999999999995 0 0">
        <inertial pos="-0.06816417008534814 0 0" mass="10.847266268137126" diaginertia="0.01649864626137648 0.02767977544582208 0.02767977544582208"/>
        <joint name="seg4_ry" armature="0.002088517378568979" axis="0 1 0"/>
        <joint name="seg4_rz" armature="0.002088517378568979"/>
        <geom name="seg3.geom" size="0.05862 0.07400000000000001" pos="-0.07400000000000001 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
        <body name="seg2" pos="-0.14800000000000002 0 0">
          <inertial pos="-0.07399999999999995 0 0" mass="9.136379755169836" diaginertia="0.011420474693962297 0.02238717586008448 0.02238717586008448"/>
          <joint name="seg3_ry" axis="0 1 0"/>
          <joint name="seg3_rz"/>
          <geom name="seg2.geom" size="0.05 0.07399999999999998" pos="-0.07399999999999998 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="seg1" pos="-0.14799999999999996 0 0">
            <inertial pos="-0.07450797702616463 0 0" mass="8.706105654537852" diaginertia="0.009905191835974013 0.022518414989985407 0.022518414989985407"/>
            <joint name="seg2_ry" axis="0 1 0"/>
            <joint name="seg2_rz"/>
            <geom name="seg1.geom" size="0.0475 0.07800000000000001" pos="-0.07800000000000001 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
            <site name="ib" size="0.005 0 0" pos="-0.07800000000000001 0 0"/>
            <body name="seg0" pos="-0.15600000000000003 0 0">
              <inertial pos="-0.08270360110803324 0 0" mass="7.131314792683915" diaginertia="0.0060450733185489925 0.021372389804302387 0.021372389804302387"/>
              <joint name="seg1_ry" axis="0 1 0"/>
              <joint name="seg1_rz"/>
              <geom name="seg0.geom" size="0.04 0.086" pos="-0.086 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="ib.housing.y" pos="0.25 -1 0">
      <inertial pos="0 0 0" mass="97.85094540101463" diaginertia="0.09785094540101463 0.09785094540101463 0.09785094540101463"/>
      <joint name="ib.housing.y" type="slide" axis="0 1 0"/>
      <geom name="ib.housing.y.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
      <site name="ib.lever.y" size="0.01 0 0"/>
      <site name="ib.housing.y" size="0.01 0 0"/>
    </body>
    <body name="ob.housing.y" pos="1.45 -1 0">
      <inertial pos="0 0 0" mass="118.00995052492777" diaginertia="0.11800995052492777 0.11800995052492777 0.11800995052492777"/>
      <joint name="ob.housing.y" type="slide" axis="0 1 0"/>
      <geom name="ob.housing.y.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
      <site name="ob.lever.y" size="0.01 0 0"/>
      <site name="ob.housing.y" size="0.01 0 0"/>
    </body>
    <body name="ib.housing.z" pos="0.25 0 -1">
      <inertial pos="0 0 0" mass="84.35357083733267" diaginertia="0.08435357083733266 0.08435357083733266 0.08435357083733266"/>
      <joint name="ib.housing.z" type="slide"/>
      <geom name="ib.housing.z.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
      <site name="ib.lever.z" size="0.01 0 0"/>
      <site name="ib.housing.z" size="0.01 0 0"/>
    </body>
    <body name="ob.housing.z" pos="1.45 0 -1">
      <inertial pos="0 0 0" mass="108.68817800853309" diaginertia="0.10868817800853309 0.10868817800853309 0.10868817800853309"/>
      <joint name="ob.housing.z" type="slide"/>
      <geom name="ob.housing.z.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
      <site name="ob.lever.z" size="0.01 0 0"/>
      <site name="ob.housing.z" size="0.01 0 0"/>
    </body>
    <body name="support.q1" pos="0 0.7 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q1" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q2" pos="0 0.75 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q2" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q3" pos="0 0.8 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q3" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q4" pos="0 0.8500000000000001 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q4" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q5" pos="0 0.9 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q5" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q6" pos="0 0.95 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q6" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q7" pos="0 1 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q7" type="slide" axis="1 0 0"/>
    </body>
    <body name="support.q8" pos="0 1.05 -2">
      <inertial pos="0 0 0" mass="101.43605690313338" diaginertia="0.10143605690313338 0.10143605690313338 0.10143605690313338"/>
      <joint name="support.q8" type="slide" axis="1 0 0"/>
    </body>
  </worldbody>

  <tendon>
    <fixed name="bend1.ry" stiffness="2097349.221478393" springlength="0">
      <joint joint="seg1_ry" coef="1"/>
      <joint joint="seg2_ry" coef="0.32407595241880766"/>
      <joint joint="seg3_ry" coef="-0.03125486223166484"/>
      <joint joint="seg4_ry" coef="0.06430052026268625"/>
      <joint joint="seg5_ry" coef="0.00987713366107808"/>
      <joint joint="impeller.disk_ry" coef="-0.012746595809775461"/>
    </fixed>
    <fixed name="bend2.ry" stiffness="5027414.808787837" springlength="0">
      <joint joint="seg2_ry" coef="1"/>
      <joint joint="seg3_ry" coef="-0.0063428078156598285"/>
      <joint joint="seg4_ry" coef="-0.01749782943369374"/>
      <joint joint="seg5_ry" coef="-0.018823026362183085"/>
      <joint joint="impeller.disk_ry" coef="0.024291410563872823"/>
    </fixed>
    <fixed name="bend3.ry" stiffness="6680243.040911082" springlength="0">
      <joint joint="seg3_ry" coef="1"/>
      <joint joint="seg4_ry" coef="-0.022193909992916594"/>
      <joint joint="seg5_ry" coef="-0.03397663873462087"/>
      <joint joint="impeller.disk_ry" coef="-0.06043744410464545"/>
    </fixed>
    <fixed name="bend4.ry" stiffness="11049338.305806916" springlength="0">
      <joint joint="seg4_ry" coef="1"/>
      <joint joint="seg5_ry" coef="0.04911404296269375"/>
      <joint joint="impeller.disk_ry" coef="0.281866287346551"/>
      <joint joint="seg6_ry" coef="-0.060222163433781756"/>
    </fixed>
    <fixed name="bend5.ry" stiffness="14166016.61274122" springlength="0">
      <joint joint="seg5_ry" coef="1"/>
      <joint joint="impeller.disk_ry" coef="0.9889463941423271"/>
      <joint joint="seg6_ry" coef="-0.1830947782907215"/>
      <joint joint="seg7_ry" coef="0.03558166595729303"/>
    </fixed>
    <fixed name="impeller.disk.shear.ry" stiffness="47908039.57978646" springlength="0">
      <joint joint="impeller.disk_ry" coef="1"/>
      <joint joint="seg6_ry" coef="-0.19339137282156546"/>
      <joint joint="seg7_ry" coef="0.034077483738534885"/>
      <joint joint="seg8_ry" coef="-0.014666306210619793"/>
      <joint joint="seg9_ry" coef="0.0042271825774141195"/>
    </fixed>
    <fixed name="bend6.ry" stiffness="9581703.960476374" springlength="0">
      <joint joint="seg6_ry" coef="1"/>
      <joint joint="seg7_ry" coef="-0.05481183756425424"/>
      <joint joint="seg8_ry" coef="-0.0003647874856468158"/>
      <joint joint="seg9_ry" coef="0.012764665155429875"/>
    </fixed>
    <fixed name="bend7.ry" stiffness="6372967.688936571" springlength="0">
      <joint joint="seg7_ry" coef="1"/>
      <joint joint="seg8_ry" coef="-0.08106260096671239"/>
      <joint joint="seg9_ry" coef="0.022145556797535916"/>
    </fixed>
    <fixed name="bend8.ry" stiffness="5143893.151731219" springlength="0">
      <joint joint="seg8_ry" coef="1"/>
      <joint joint="seg9_ry" coef="0.006747740474554958"/>
    </fixed>
    <fixed name="bend9.ry" stiffness="673193.8458252226" springlength="0">
      <joint joint="seg9_ry" coef="1"/>
    </fixed>
    <fixed name="bend1.rz" stiffness="2097349.221478393" springlength="0">
      <joint joint="seg1_rz" coef="1"/>
      <joint joint="seg2_rz" coef="0.32407595241880766"/>
      <joint joint="seg3_rz" coef="-0.03125486223166484"/>
      <joint joint="seg4_rz" coef="0.06430052026268625"/>
      <joint joint="seg5_rz" coef="0.00987713366107808"/>
      <joint joint="impeller.disk_rz" coef="-0.012746595809775461"/>
    </fixed>
    <fixed name="bend2.rz" stiffness="5027414.808787837" springlength="0">
      <joint joint="seg2_rz" coef="1"/>
      <joint joint="seg3_rz" coef="-0.0063428078156598285"/>
      <joint joint="seg4_rz" coef="-0.01749782943369374"/>
      <joint joint="seg5_rz" coef="-0.018823026362183085"/>
      <joint joint="impeller.disk_rz" coef="0.024291410563872823"/>
    </fixed>
    <fixed name="bend3.rz" stiffness="6680243.040911082" springlength="0">
      <joint joint="seg3_rz" coef="1"/>
      <joint joint="seg4_rz" coef="-0.022193909992916594"/>
      <joint joint="seg5_rz" coef="-0.03397663873462087"/>
      <joint joint="impeller.disk_rz" coef="-0.06043744410464545"/>
    </fixed>
    <fixed name="bend4.rz" stiffness="11049338.305806916" springlength="0">
      <joint joint="seg4_rz" coef="1"/>
      <joint joint="seg5_rz" coef="0.04911404296269375"/>
      <joint joint="impeller.disk_rz" coef="0.281866287346551"/>
      <joint joint="seg6_rz" coef="-0.060222163433781756"/>
    </fixed>
    <fixed name="bend5.rz" stiffness="14166016.61274122" springlength="0">
      <joint joint="seg5_rz" coef="1"/>
      <joint joint="impeller.disk_rz" coef="0.9889463941423271"/>
      <joint joint="seg6_rz" coef="-0.1830947782907215"/>
      <joint joint="seg7_rz" coef="0.03558166595729303"/>
    </fixed>
    <fixed name="impeller.disk.shear.rz" stiffness="47908039.57978646" springlength="0">
      <joint joint="impeller.disk_rz" coef="1"/>
      <joint joint="seg6_rz" coef="-0.19339137282156546"/>
      <joint joint="seg7_rz" coef="0.034077483738534885"/>
      <joint joint="seg8_rz" coef="-0.014666306210619793"/>
      <joint joint="seg9_rz" coef="0.0042271825774141195"/>
    </fixed>
    <fixed name="bend6.rz" stiffness="9581703.960476374" springlength="0">
      <joint joint="seg6_rz" coef="1"/>
      <joint joint="seg7_rz" coef="-0.05481183756425424"/>
      <joint joint="seg8_rz" coef="-0.0003647874856468158"/>
      <joint joint="seg9_rz" coef="0.012764665155429875"/>
    </fixed>
    <fixed name="bend7.rz" stiffness="6372967.688936571" springlength="0">
      <joint joint="seg7_rz" coef="1"/>
      <joint joint="seg8_rz" coef="-0.08106260096671239"/>
      <joint joint="seg9_rz" coef="0.022145556797535916"/>
    </fixed>
    <fixed name="bend8.rz" stiffness="5143893.151731219" springlength="0">
      <joint joint="seg8_rz" coef="1"/>
      <joint joint="seg9_rz" coef="0.006747740474554958"/>
    </fixed>
    <fixed name="bend9.rz" stiffness="673193.8458252226" springlength="0">
      <joint joint="seg9_rz" coef="1"/>
    </fixed>
    <fixed name="zz1.ry" armature="0.0032285585889064283">
      <joint joint="seg1_ry" coef="-0.5"/>
      <joint joint="seg2_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz2.ry" armature="0.004327924280391299">
      <joint joint="seg2_ry" coef="-0.5"/>
      <joint joint="seg3_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz3.ry" armature="0.00647308529787355">
      <joint joint="seg3_ry" coef="-0.5"/>
      <joint joint="seg4_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz5.ry" armature="0.007435858558138922">
      <joint joint="seg5_ry" coef="0.5"/>
      <joint joint="seg6_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz6.ry" armature="0.005267799847728901">
      <joint joint="seg6_ry" coef="0.5"/>
      <joint joint="seg7_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz7.ry" armature="0.0036464303471986457">
      <joint joint="seg7_ry" coef="0.5"/>
      <joint joint="seg8_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz8.ry" armature="0.0037728085515945833">
      <joint joint="seg8_ry" coef="0.5"/>
      <joint joint="seg9_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz1.rz" armature="0.0032285585889064283">
      <joint joint="seg1_rz" coef="-0.5"/>
      <joint joint="seg2_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz2.rz" armature="0.004327924280391299">
      <joint joint="seg2_rz" coef="-0.5"/>
      <joint joint="seg3_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz3.rz" armature="0.00647308529787355">
      <joint joint="seg3_rz" coef="-0.5"/>
      <joint joint="seg4_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz5.rz" armature="0.007435858558138922">
      <joint joint="seg5_rz" coef="0.5"/>
      <joint joint="seg6_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz6.rz" armature="0.005267799847728901">
      <joint joint="seg6_rz" coef="0.5"/>
      <joint joint="seg7_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz7.rz" armature="0.0036464303471986457">
      <joint joint="seg7_rz" coef="0.5"/>
      <joint joint="seg8_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz8.rz" armature="0.0037728085515945833">
      <joint joint="seg8_rz" coef="0.5"/>
      <joint joint="seg9_rz" coef="-0.5"/>
    </fixed>
    <fixed name="support.e1" stiffness="16908971.245263144" damping="1058.4977305065536" springlength="0">
      <joint joint="ib.housing.y" coef="0.4209110338024647"/>
      <joint joint="ob.housing.y" coef="0.5355234653841326"/>
      <joint joint="ib.housing.z" coef="1.1330163445978734e-11"/>
      <joint joint="ob.housing.z" coef="-1.3915825241015167e-11"/>
      <joint joint="support.q1" coef="-0.05928567589524965"/>
      <joint joint="support.q2" coef="-0.2013005508940156"/>
      <joint joint="support.q3" coef="0.7149078240485203"/>
      <joint joint="support.q4" coef="-0.11396586084465778"/>
      <joint joint="support.q5" coef="0.1259501709145931"/>
      <joint joint="support.q6" coef="1"/>
      <joint joint="support.q7" coef="-0.5940111631775118"/>
      <joint joint="support.q8" coef="-0.28696247001134567"/>
    </fixed>
    <fixed name="support.e2" stiffness="28666673.607806366" damping="1443.1979110855184" springlength="0">
      <joint joint="ib.housing.y" coef="1.2947917195808277e-10"/>
      <joint joint="ob.housing.y" coef="1.6729958436181748e-10"/>
      <joint joint="ib.housing.z" coef="-0.03089766878451206"/>
      <joint joint="ob.housing.z" coef="0.040857017608960745"/>
      <joint joint="support.q1" coef="0.1809612795893295"/>
      <joint joint="support.q2" coef="0.356621632135101"/>
      <joint joint="support.q3" coef="0.417966171834526"/>
      <joint joint="support.q4" coef="0.33088362321485904"/>
      <joint joint="support.q5" coef="-0.36308097835873043"/>
      <joint joint="support.q6" coef="0.6128740997823922"/>
      <joint joint="support.q7" coef="1"/>
      <joint joint="support.q8" coef="0.5286898044315878"/>
    </fixed>
    <fixed name="support.e3" stiffness="29874250.511500128" damping="1097.091028611879" springlength="0">
      <joint joint="ib.housing.y" coef="-0.8212065096260361"/>
      <joint joint="ob.housing.y" coef="0.9353085255655205"/>
      <joint joint="ib.housing.z" coef="-1.595181981202824e-12"/>
      <joint joint="ob.housing.z" coef="-1.5338711441928608e-12"/>
      <joint joint="support.q1" coef="-0.31015817848196875"/>
      <joint joint="support.q2" coef="-0.4899305168893092"/>
      <joint joint="support.q3" coef="0.014005033430938759"/>
      <joint joint="support.q4" coef="-0.5591278050937913"/>
      <joint joint="support.q5" coef="0.6122502184587084"/>
      <joint joint="support.q6" coef="0.04078755852820665"/>
      <joint joint="support.q7" coef="1"/>
      <joint joint="support.q8" coef="-0.7427837295715074"/>
    </fixed>
    <fixed name="support.e4" stiffness="33130128.37593959" damping="1174.0536751385757" springlength="0">
      <joint joint="ib.housing.y" coef="0.133497190668889"/>
      <joint joint="ob.housing.y" coef="0.026275093027375147"/>
      <joint joint="ib.housing.z" coef="3.770557775881881e-11"/>
      <joint joint="ob.housing.z" coef="5.0997669715197144e-11"/>
      <joint joint="support.q1" coef="-0.5804488274588725"/>
      <joint joint="support.q2" coef="0.8426191832513366"/>
      <joint joint="support.q3" coef="0.031480078778515004"/>
      <joint joint="support.q4" coef="-0.9304960271374197"/>
      <joint joint="support.q5" coef="1"/>
      <joint joint="support.q6" coef="0.04286786412015024"/>
      <joint joint="support.q7" coef="-0.08179790942782646"/>
      <joint joint="support.q8" coef="0.9795481259047061"/>
    </fixed>
    <fixed name="support.e5" stiffness="133462567.11309306" damping="4007.8451238320345" springlength="0">
      <joint joint="ib.housing.y" coef="-8.563122352615379e-12"/>
      <joint joint="ob.housing.y" coef="-1.414385726794683e-13"/>
      <joint joint="ib.housing.z" coef="0.24979233138565357"/>
      <joint joint="ob.housing.z" coef="0.34617453761322653"/>
      <joint joint="support.q1" coef="1"/>
      <joint joint="support.q2" coef="0.03496941354193445"/>
      <joint joint="support.q3" coef="-0.000734176391231507"/>
      <joint joint="support.q4" coef="-0.27160500375509433"/>
      <joint joint="support.q5" coef="0.29429808876533636"/>
      <joint joint="support.q6" coef="-0.0010765409388548389"/>
      <joint joint="support.q7" coef="-0.0017565449964629363"/>
      <joint joint="support.q8" coef="0.003964115876274588"/>
    </fixed>
    <fixed name="support.e6" stiffness="192822293.5274257" damping="3603.883710554135" springlength="0">
      <joint joint="ib.housing.y" coef="-6.296648682312929e-13"/>
      <joint joint="ob.housing.y" coef="-1.255609970518048e-13"/>
      <joint joint="ib.housing.z" coef="0.5774099831788654"/>
      <joint joint="ob.housing.z" coef="-0.7076038157830539"/>
      <joint joint="support.q1" coef="0.05151007993691984"/>
      <joint joint="support.q2" coef="1"/>
      <joint joint="support.q3" coef="0.009073811440478866"/>
      <joint joint="support.q4" coef="0.05112452786084226"/>
      <joint joint="support.q5" coef="-0.04917496949607779"/>
      <joint joint="support.q6" coef="0.013305153366757617"/>
      <joint joint="support.q7" coef="0.02170943980372398"/>
      <joint joint="support.q8" coef="-0.7299838367171196"/>
    </fixed>
    <fixed name="support.e7" stiffness="1701807149.3525002" damping="13126.139611283914" springlength="0">
      <joint joint="ib.housing.y" coef="-0.45366937904532534"/>
      <joint joint="ob.housing.y" coef="-0.5111432483870556"/>
      <joint joint="ib.housing.z" coef="-7.536259903002927e-13"/>
      <joint joint="ob.housing.z" coef="-8.251155330685735e-13"/>
      <joint joint="support.q1" coef="-0.030577539383846598"/>
      <joint joint="support.q2" coef="-0.03158912722228114"/>
      <joint joint="support.q3" coef="1"/>
      <joint joint="support.q4" coef="-0.05402197873411189"/>
      <joint joint="support.q5" coef="0.058975047369688983"/>
      <joint joint="support.q6" coef="-0.37902811991228846"/>
      <joint joint="support.q7" coef="-0.1027669461699476"/>
      <joint joint="support.q8" coef="-0.05072215277483406"/>
    </fixed>
    <fixed name="support.e8" stiffness="1340595714.9750354" damping="8922.022621369144" springlength="0">
      <joint joint="ib.housing.y" coef="-8.826232282394444e-13"/>
      <joint joint="ob.housing.y" coef="-9.659548863665198e-13"/>
      <joint joint="ib.housing.z" coef="0.6446027353165141"/>
      <joint joint="ob.housing.z" coef="0.7875485671057461"/>
      <joint joint="support.q1" coef="-0.386348199638616"/>
      <joint joint="support.q2" coef="0.04582861479572469"/>
      <joint joint="support.q3" coef="-0.0011389958292463442"/>
      <joint joint="support.q4" coef="1"/>
      <joint joint="support.q5" coef="0.7082799577179006"/>
      <joint joint="support.q6" coef="-0.001670137659866242"/>
      <joint joint="support.q7" coef="-0.0027250909453058695"/>
      <joint joint="support.q8" coef="-0.04162206515255578"/>
    </fixed>
    <fixed name="support.e9" stiffness="5826483944.64593" damping="17174.69081815585" springlength="0">
      <joint joint="ib.housing.y" coef="-2.586638051925633e-13"/>
      <joint joint="ob.housing.y" coef="-6.479011005034619e-14"/>
      <joint joint="ib.housing.z" coef="1"/>
      <joint joint="ob.housing.z" coef="-0.9564582218954851"/>
      <joint joint="support.q1" coef="0.013515747271306607"/>
      <joint joint="support.q2" coef="-0.8434852872189919"/>
      <joint joint="support.q3" coef="0.013792947685471164"/>
      <joint joint="support.q4" coef="-0.03259720808746755"/>
      <joint joint="support.q5" coef="0.044984957109201834"/>
      <joint joint="support.q6" coef="0.02022493915993964"/>
      <joint joint="support.q7" coef="0.03300015318235785"/>
      <joint joint="support.q8" coef="0.6581235543163717"/>
    </fixed>
    <fixed name="support.e10" stiffness="7083768305.731796" damping="19968.538836483833" springlength="0">
      <joint joint="ib.housing.y" coef="1"/>
      <joint joint="ob.housing.y" coef="-0.9684688666886128"/>
      <joint joint="ib.housing.z" coef="-8.910036301038362e-14"/>
      <joint joint="ob.housing.z" coef="-2.675290098464396e-13"/>
      <joint joint="support.q1" coef="-0.17246673829462097"/>
      <joint joint="support.q2" coef="-0.35382061710243595"/>
      <joint joint="support.q3" coef="0.0427127537754428"/>
      <joint joint="support.q4" coef="-0.31626965256552625"/>
      <joint joint="support.q5" coef="0.3471925994635088"/>
      <joint joint="support.q6" coef="0.03796993524526874"/>
      <joint joint="support.q7" coef="0.6232913476973262"/>
      <joint joint="support.q8" coef="-0.5226453330364567"/>
    </fixed>
    <fixed name="support.e11" stiffness="9836251305.309626" damping="23320.93898737824" springlength="0">
      <joint joint="ib.housing.y" coef="0.8482432577533533"/>
      <joint joint="ob.housing.y" coef="1"/>
      <joint joint="ob.housing.z" coef="-2.469113942897201e-13"/>
      <joint joint="support.q1" coef="0.0622432673922155"/>
      <joint joint="support.q2" coef="0.06801598420117176"/>
      <joint joint="support.q3" coef="0.5090705585813452"/>
      <joint joint="support.q4" coef="0.1102110751868428"/>
      <joint joint="support.q5" coef="-0.1203566136816975"/>
      <joint joint="support.q6" coef="-0.987722263773077"/>
      <joint joint="support.q7" coef="0.2196582693304846"/>
      <joint joint="support.q8" coef="0.10825066244753061"/>
    </fixed>
    <fixed name="support.e12" stiffness="12257169602.433855" damping="23885.275650422725" springlength="0">
      <joint joint="ib.housing.y" coef="-3.1516228241921444e-13"/>
      <joint joint="ob.housing.y" coef="5.686335797902724e-14"/>
      <joint joint="ib.housing.z" coef="-0.7978861434206673"/>
      <joint joint="ob.housing.z" coef="-0.9554439754881852"/>
      <joint joint="support.q1" coef="0.4727671205036083"/>
      <joint joint="support.q2" coef="-0.04858930939394369"/>
      <joint joint="support.q3" coef="0.0012714052157187816"/>
      <joint joint="support.q4" coef="0.7998783071998783"/>
      <joint joint="support.q5" coef="1"/>
      <joint joint="support.q6" coef="0.0018642928072349159"/>
      <joint joint="support.q7" coef="0.003041885452200978"/>
      <joint joint="support.q8" coef="0.06101983984370001"/>
    </fixed>
    <spatial name="ib.y" stiffness="276000000" springlength="1">
      <site site="ib"/>
      <site site="ib.lever.y"/>
    </spatial>
    <spatial name="ib.z" stiffness="276000000" springlength="1">
      <site site="ib"/>
      <site site="ib.lever.z"/>
    </spatial>
    <spatial name="ob.y" stiffness="503000000" springlength="1">
      <site site="ob"/>
      <site site="ob.lever.y"/>
    </spatial>
    <spatial name="ob.z" stiffness="503000000" springlength="1">
      <site site="ob"/>
      <site site="ob.lever.z"/>
    </spatial>
  </tendon>

  <actuator>
    <general name="spin_servo" joint="spin" ctrllimited="false" forcelimited="false" biastype="affine" gainprm="2232.7655554594917" biasprm="0 0 -2232.7655554594917"/>
  </actuator>

  <sensor>
    <jointpos joint="spin" name="spin.pos"/>
    <jointvel joint="spin" name="spin.vel"/>
    <framepos objtype="site" objname="impeller" name="impeller.pos"/>
    <framelinvel objtype="site" objname="impeller" name="impeller.vel"/>
    <framepos objtype="site" objname="ib" name="ib.pos"/>
    <framelinvel objtype="site" objname="ib" name="ib.vel"/>
    <framepos objtype="site" objname="ob" name="ob.pos"/>
    <framelinvel objtype="site" objname="ob" name="ob.vel"/>
    <framepos objtype="site" objname="impeller_unbalance" name="impeller_unbalance.pos"/>
    <framelinvel objtype="site" objname="impeller_unbalance" name="impeller_unbalance.vel"/>

    <tendonpos tendon="ib.y" name="ib.y.len"/>

    <tendonvel tendon="ib.y" name="ib.y.lenvel"/>
    <framepos objtype="site" objname="ib.housing.y" name="ib.housing.y.pos"/>
    <framelinvel objtype="site" objname="ib.housing.y" name="ib.housing.y.vel"/>

    <tendonpos tendon="ib.z" name="ib.z.len"/>

    <tendonvel tendon="ib.z" name="ib.z.lenvel"/>
    <framepos objtype="site" objname="ib.housing.z" name="ib.housing.z.pos"/>
    <framelinvel objtype="site" objname="ib.housing.z" name="ib.housing.z.vel"/>

    <tendonpos tendon="ob.y" name="ob.y.len"/>

    <tendonvel tendon="ob.y" name="ob.y.lenvel"/>
    <framepos objtype="site" objname="ob.housing.y" name="ob.housing.y.pos"/>
    <framelinvel objtype="site" objname="ob.housing.y" name="ob.housing.y.vel"/>

    <tendonpos tendon="ob.z" name="ob.z.len"/>

    <tendonvel tendon="ob.z" name="ob.z.lenvel"/>
    <framepos objtype="site" objname="ob.housing.z" name="ob.housing.z.pos"/>
    <framelinvel objtype="site" objname="ob.housing.z" name="ob.housing.z.vel"/>
  </sensor>
</mujoco>
