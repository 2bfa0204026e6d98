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
    <body name="ib.chain4.y" pos="0.25 -1 0">
      <inertial pos="0 0 0" mass="1399267.7875691545" diaginertia="1399.2677875691545 1399.2677875691545 1399.2677875691545"/>
      <joint name="ib.chain4.y" type="slide" stiffness="1729071599921.0925" damping="58816057.48799059" axis="0 1 0"/>
      <body name="ib.chain3.y">
        <inertial pos="0 0 0" mass="2613.338719090465" diaginertia="2.613338719090465 2.613338719090465 2.613338719090465"/>
        <joint name="ib.chain3.y" type="slide" stiffness="2729888997.2495522" damping="94112.92276996614" axis="0 1 0"/>
        <body name="ib.chain2.y">
          <inertial pos="0 0 0" mass="437.3713059336692" diaginertia="0.4373713059336692 0.4373713059336692 0.4373713059336692"/>
          <joint name="ib.chain2.y" type="slide" stiffness="284536765.4343786" damping="18853.1154689078" axis="0 1 0"/>
          <body name="ib.chain1.y">
            <inertial pos="0 0 0" mass="155.14417075237628" diaginertia="0.1551441707523763 0.1551441707523763 0.1551441707523763"/>
            <joint name="ib.chain1.y" type="slide" stiffness="4501312548.588393" damping="15236.023025432653" axis="0 1 0"/>
            <geom name="ib.chain1.y.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
            <site name="ib.lever.y" size="0.01 0 0"/>
            <site name="ib.chain1.y" size="0.01 0 0"/>
          </body>
        </body>
      </body>
    </body>
    <body name="ib.chain3.z" pos="0.25 0 -1">
      <inertial pos="0 0 0" mass="6682.427103047093" diaginertia="6.682427103047093 6.682427103047093 6.682427103047093"/>
      <joint name="ib.chain3.z" type="slide" stiffness="28082094357.48682" damping="520451.8211166944"/>
      <body name="ib.chain2.z">
        <inertial pos="0 0 0" mass="608.5516327786448" diaginertia="0.6085516327786449 0.6085516327786449 0.6085516327786449"/>
        <joint name="ib.chain2.z" type="slide" stiffness="1480191893.230897" damping="45516.75927390654"/>
        <body name="ib.chain1.z">
          <inertial pos="0 0 0" mass="147.1481688166829" diaginertia="0.1471481688166829 0.1471481688166829 0.1471481688166829"/>
          <joint name="ib.chain1.z" type="slide" stiffness="4618582951.374694" damping="8278.803210386757"/>
          <geom name="ib.chain1.z.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
          <site name="ib.lever.z" size="0.01 0 0"/>
          <site name="ib.chain1.z" size="0.01 0 0"/>
        </body>
      </body>
    </body>
    <body name="ob.chain3.y" pos="1.45 -1 0">
      <inertial pos="0 0 0" mass="26567.309147950557" diaginertia="26.567309147950557 26.567309147950557 26.567309147950557"/>
      <joint name="ob.chain3.y" type="slide" stiffness="33475008741.20473" damping="1202458.2147058218" axis="0 1 0"/>
      <body name="ob.chain2.y">
        <inertial pos="0 0 0" mass="440.77001067746903" diaginertia="0.440770010677469 0.440770010677469 0.440770010677469"/>
        <joint name="ob.chain2.y" type="slide" stiffness="253458979.98000717" damping="15996.199438828386" axis="0 1 0"/>
        <body name="ob.chain1.y">
          <inertial pos="0 0 0" mass="170.63316608454753" diaginertia="0.17063316608454754 0.17063316608454754 0.17063316608454754"/>
          <joint name="ob.chain1.y" type="slide" stiffness="4836366657.270038" damping="20597.998650313315" axis="0 1 0"/>
          <geom name="ob.chain1.y.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
          <site name="ob.lever.y" size="0.01 0 0"/>
          <site name="ob.chain1.y" size="0.01 0 0"/>
        </body>
      </body>
    </body>
    <body name="ob.chain3.z" pos="1.45 0 -1">
      <inertial pos="0 0 0" mass="15149737.125928719" diaginertia="15149.73712592872 15149.73712592872 15149.73712592872"/>
      <joint name="ob.chain3.z" type="slide" stiffness="9564472898880.69" damping="511129608.4239525"/>
      <body name="ob.chain2.z">
        <inertial pos="0 0 0" mass="581.0467702359865" diaginertia="0.5810467702359865 0.5810467702359865 0.5810467702359865"/>
        <joint name="ob.chain2.z" type="slide" stiffness="1339583527.0433922" damping="40551.606240299996"/>
        <body name="ob.chain1.z">
          <inertial pos="0 0 0" mass="163.85837152656566" diaginertia="0.16385837152656565 0.16385837152656565 0.16385837152656565"/>
          <joint name="ob.chain1.z" type="slide" stiffness="4977985106.854019" damping="13820.127821889655"/>
          <geom name="ob.chain1.z.geom" size="0.03 0.03 0.03" type="box" contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/>
          <site name="ob.lever.z" size="0.01 0 0"/>
          <site name="ob.chain1.z" size="0.01 0 0"/>
        </body>
      </body>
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
    <framepos objtype="site" objname="ib.chain1.y" name="ib.chain1.y.pos"/>
    <framelinvel objtype="site" objname="ib.chain1.y" name="ib.chain1.y.vel"/>

    <tendonpos tendon="ib.z" name="ib.z.len"/>

    <tendonvel tendon="ib.z" name="ib.z.lenvel"/>
    <framepos objtype="site" objname="ib.chain1.z" name="ib.chain1.z.pos"/>
    <framelinvel objtype="site" objname="ib.chain1.z" name="ib.chain1.z.vel"/>

    <tendonpos tendon="ob.y" name="ob.y.len"/>

    <tendonvel tendon="ob.y" name="ob.y.lenvel"/>
    <framepos objtype="site" objname="ob.chain1.y" name="ob.chain1.y.pos"/>
    <framelinvel objtype="site" objname="ob.chain1.y" name="ob.chain1.y.vel"/>

    <tendonpos tendon="ob.z" name="ob.z.len"/>

    <tendonvel tendon="ob.z" name="ob.z.lenvel"/>
    <framepos objtype="site" objname="ob.chain1.z" name="ob.chain1.z.pos"/>
    <framelinvel objtype="site" objname="ob.chain1.z" name="ob.chain1.z.vel"/>
  </sensor>
</mujoco>
