<mujoco model="rotormj_16x14_16_double_suction_pump">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="1e-05" gravity="0 0 0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <worldbody>
    <site name="ib.lever.y" size="0.01 0 0" pos="0.25 -1 0"/>
    <site name="ib.lever.z" size="0.01 0 0" pos="0.25 0 -1"/>
    <site name="ob.lever.y" size="0.01 0 0" pos="1.45 -1 0"/>
    <site name="ob.lever.z" size="0.01 0 0" pos="1.45 0 -1"/>
    <body name="seg6" pos="0.73 0 0">
      <inertial pos="0 0 0" mass="10.182286038733308" diaginertia="0.017494717158478917 0.020966101825719424 0.020966101825719424"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_z" type="slide"/>
      <joint name="root_ry" axis="0 1 0"/>
      <joint name="root_rz"/>
      <joint name="spin" axis="1 0 0"/>
      <geom name="seg6.geom" size="0.05862 0.06" pos="-5.551115123125783e-17 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
      <body name="seg7" pos="0.05999999999999994 0 0">
        <inertial pos="0.05999999999999994 0 0" mass="10.182286038733317" diaginertia="0.01749471715847893 0.020966101825719466 0.020966101825719466"/>
        <joint name="seg7_ry" armature="0.002610182608238207" axis="0 1 0"/>
        <joint name="seg7_rz" armature="0.002610182608238207"/>
        <geom name="seg7.geom" size="0.05862 0.06000000000000005" pos="0.06000000000000005 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
        <site name="impeller" size="0.005 0 0" pos="0.06000000000000005 0 0"/>
        <site name="impeller_unbalance" size="0.005 0 0" pos="0.06000000000000005 0 0"/>
        <body name="seg8" pos="0.1200000000000001 0 0">
          <inertial pos="0.07999999999999996 0 0" mass="13.576381384977747" diaginertia="0.023326289544638563 0.040626091726938485 0.040626091726938485"/>
          <joint name="seg8_ry" axis="0 1 0"/>
          <joint name="seg8_rz"/>
          <geom name="seg8.geom" size="0.05862 0.08000000000000002" pos="0.08000000000000002 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="seg9" pos="0.16000000000000003 0 0">
            <inertial pos="0.07369099468686269 0 0" mass="11.726774343932018" diaginertia="0.017836374336623207 0.033468538542733 0.033468538542733"/>
            <joint name="seg9_ry" axis="0 1 0"/>
            <joint name="seg9_rz"/>
            <geom name="seg9.geom" size="0.05862 0.07999999999999996" pos="0.07999999999999996 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
            <body name="seg10" pos="0.15999999999999992 0 0">
              <inertial pos="0.08000000000000007 0 0" mass="9.877167302886306" diaginertia="0.012346459128607885 0.027244519810461373 0.027244519810461373"/>
              <joint name="seg10_ry" axis="0 1 0"/>
              <joint name="seg10_rz"/>
              <geom name="seg10.geom" size="0.05 0.07999999999999996" pos="0.07999999999999996 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
              <body name="seg11" pos="0.15999999999999992 0 0">
                <inertial pos="0.05645995747696664 0 0" mass="6.5328201864246545" diaginertia="0.007294485789441028 0.011267249773634323 0.011267249773634323"/>
                <joint name="seg11_ry" axis="0 1 0"/>
                <joint name="seg11_rz"/>
                <geom name="seg11.geom" size="0.0475 0.06000000000000005" pos="0.06000000000000005 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
                <site name="ob" size="0.005 0 0" pos="0.06000000000000005 0 0"/>
                <body name="seg12" pos="0.1200000000000001 0 0">
                  <inertial pos="0.025000000000000133 0 0" mass="2.230079180104802" diaginertia="0.0020140402595321496 0.001471619958954576 0.001471619958954576"/>
                  <joint name="seg12_ry" axis="0 1 0"/>
                  <joint name="seg12_rz"/>
                  <geom name="seg12.geom" size="0.0425 0.025000000000000022" pos="0.025000000000000022 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
        <body name="impeller.disk" pos="0.06000000000000005 0 0">
          <inertial pos="0 0 0" mass="53.8461" diaginertia="0.9679906474953618 0.7499953237476809 0.7499953237476809"/>
          <joint name="impeller.disk_ry" axis="0 1 0"/>
          <joint name="impeller.disk_rz"/>
          <geom name="impeller.geom" size="0.18952141659173713 0.02" quat="0.7071067811865476 0 0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.2 0.4 0.8 1"/>
        </body>
        <body name="impeller_unbalance.mass" pos="0.06000000000000005 0.013172541743970317 0">
          <inertial pos="0 0 0" mass="0.053899999999999997" diaginertia="5.39e-10 5.39e-10 5.39e-10"/>
          <site name="impeller_unbalance.mass"/>
        </body>
      </body>
      <body name="seg5" pos="-0.06000000000000005 0 0">
        <inertial pos="-0.05999999999999994 0 0" mass="10.182286038733299" diaginertia="0.017494717158478904 0.02096610182571939 0.02096610182571939"/>
        <joint name="seg6_ry" armature="0.002610182608238207" axis="0 1 0"/>
        <joint name="seg6_rz" armature="0.002610182608238207"/>
        <geom name="seg5.geom" size="0.05862 0.06" pos="-0.06 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
        <body name="seg4" pos="-0.12 0 0">
          <inertial pos="-0.05999999999999994 0 0" mass="7.40787547716473" diaginertia="0.009259844346455914 0.013519372745825625 0.013519372745825625"/>
          <joint name="seg5_ry" axis="0 1 0"/>
          <joint name="seg5_rz"/>
          <geom name="seg4.geom" size="0.05 0.05999999999999997" pos="-0.05999999999999997 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="seg3" pos="-0.11999999999999994 0 0">
            <inertial pos="-0.06 0 0" mass="7.407875477164733" diaginertia="0.00925984434645592 0.013519372745825639 0.013519372745825639"/>
            <joint name="seg4_ry" axis="0 1 0"/>
            <joint name="seg4_rz"/>
            <geom name="seg3.geom" size="0.05 0.06" pos="-0.06 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
            <body name="seg2" pos="-0.12 0 0">
              <inertial pos="-0.057634854771784205 0 0" mass="6.694867462487626" diaginertia="0.007604907602649164 0.011807178117115777 0.011807178117115777"/>
              <joint name="seg3_ry" axis="0 1 0"/>
              <joint name="seg3_rz"/>
              <geom name="seg2.geom" size="0.0475 0.06" pos="-0.06 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
              <site name="ib" size="0.005 0 0" pos="-0.06 0 0"/>
              <body name="seg1" pos="-0.12 0 0">
                <inertial pos="-0.04474025974025972 0 0" mass="4.278048088062633" diaginertia="0.003953722039828014 0.0051420501912248775 0.0051420501912248775"/>
                <joint name="seg2_ry" axis="0 1 0"/>
                <joint name="seg2_rz"/>
                <geom name="seg1.geom" size="0.045 0.0475" pos="-0.0475 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
                <body name="seg0" pos="-0.095 0 0">
                  <inertial pos="-0.0475 0 0" mass="3.7533235750967977" diaginertia="0.003002658860077438 0.004324141535476103 0.004324141535476103"/>
                  <joint name="seg1_ry" axis="0 1 0"/>
                  <joint name="seg1_rz"/>
                  <geom name="seg0.geom" size="0.04 0.0475" pos="-0.0475 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="bend1.ry" stiffness="1798434.588434123" springlength="0">
      <joint joint="seg1_ry" coef="1"/>
      <joint joint="seg2_ry" coef="0.46851140138610675"/>
      <joint joint="seg3_ry" coef="0.060504788742166915"/>
      <joint joint="seg4_ry" coef="0.023220862878356917"/>
      <joint joint="seg5_ry" coef="-0.004430098919185628"/>
      <joint joint="seg6_ry" coef="0.0007419568355872799"/>
      <joint joint="seg7_ry" coef="6.01612782616466e-05"/>
      <joint joint="impeller.disk_ry" coef="-2.578488651745093e-05"/>
    </fixed>
    <fixed name="bend2.ry" stiffness="4833712.633932737" springlength="0">
      <joint joint="seg2_ry" coef="1"/>
      <joint joint="seg3_ry" coef="-0.03305498429443906"/>
      <joint joint="seg4_ry" coef="0.027856703330834672"/>
      <joint joint="seg5_ry" coef="0.011735018242283993"/>
      <joint joint="seg6_ry" coef="-0.0019653911028705865"/>
      <joint joint="seg7_ry" coef="-0.0001593629647460168"/>
      <joint joint="impeller.disk_ry" coef="6.830233797874941e-05"/>
    </fixed>
    <fixed name="bend3.ry" stiffness="7101213.6597977085" springlength="0">
      <joint joint="seg3_ry" coef="1"/>
      <joint joint="seg4_ry" coef="-0.010306274180433866"/>
      <joint joint="seg5_ry" coef="0.02793140664961243"/>
      <joint joint="seg6_ry" coef="0.00820001285540943"/>
      <joint joint="seg7_ry" coef="0.000664894817975343"/>
      <joint joint="impeller.disk_ry" coef="-0.00028497129587196676"/>
    </fixed>
    <fixed name="bend4.ry" stiffness="7684828.977965568" springlength="0">
      <joint joint="seg4_ry" coef="1"/>
      <joint joint="seg5_ry" coef="-0.012586379975097177"/>
      <joint joint="seg6_ry" coef="0.041092943458448467"/>
      <joint joint="seg7_ry" coef="-0.003787105212195428"/>
      <joint joint="impeller.disk_ry" coef="0.0016231383532347402"/>
    </fixed>
    <fixed name="bend5.ry" stiffness="9771117.853845118" springlength="0">
      <joint joint="seg5_ry" coef="1"/>
      <joint joint="seg6_ry" coef="-0.002691400189726042"/>
      <joint joint="seg7_ry" coef="-0.053643814195656184"/>
      <joint joint="impeller.disk_ry" coef="-0.01085350865831007"/>
    </fixed>
    <fixed name="bend6.ry" stiffness="13159412.839450425" springlength="0">
      <joint joint="seg6_ry" coef="1"/>
      <joint joint="seg7_ry" coef="0.024004101210313353"/>
      <joint joint="impeller.disk_ry" coef="0.11046595710331805"/>
      <joint joint="seg8_ry" coef="-0.06524740309705368"/>
    </fixed>
    <fixed name="bend7.ry" stiffness="17284843.531573106" springlength="0">
      <joint joint="seg7_ry" coef="1"/>
      <joint joint="impeller.disk_ry" coef="0.9325619959771858"/>
      <joint joint="seg8_ry" coef="-0.19750596574857246"/>
      <joint joint="seg9_ry" coef="0.04646632406613037"/>
    </fixed>
    <fixed name="impeller.disk.shear.ry" stiffness="49503296.94100889" springlength="0">
      <joint joint="impeller.disk_ry" coef="1"/>
      <joint joint="seg8_ry" coef="-0.22781615729197618"/>
      <joint joint="seg9_ry" coef="0.026351180870220828"/>
      <joint joint="seg10_ry" coef="-0.006083311111853625"/>
      <joint joint="seg11_ry" coef="0.0017965101703363846"/>
      <joint joint="seg12_ry" coef="-0.00039002832240083975"/>
    </fixed>
    <fixed name="bend8.ry" stiffness="12158188.003357382" springlength="0">
      <joint joint="seg8_ry" coef="1"/>
      <joint joint="seg9_ry" coef="-0.020478979913782155"/>
      <joint joint="seg10_ry" coef="0.011477059112769613"/>
      <joint joint="seg11_ry" coef="0.00975074663864683"/>
      <joint joint="seg12_ry" coef="-0.002116919467767306"/>
    </fixed>
    <fixed name="bend9.ry" stiffness="10684692.80234948" springlength="0">
      <joint joint="seg9_ry" coef="1"/>
      <joint joint="seg10_ry" coef="-0.026904056349672533"/>
      <joint joint="seg11_ry" coef="0.0017443383503936154"/>
      <joint joint="seg12_ry" coef="0.010354681890444606"/>
    </fixed>
    <fixed name="bend10.ry" stiffness="6465888.997980528" springlength="0">
      <joint joint="seg10_ry" coef="1"/>
      <joint joint="seg11_ry" coef="-0.055688576682395914"/>
      <joint joint="seg12_ry" coef="0.021349797933352732"/>
    </fixed>
    <fixed name="bend11.ry" stiffness="6141573.834949521" springlength="0">
      <joint joint="seg11_ry" coef="1"/>
      <joint joint="seg12_ry" coef="0.08321417002318843"/>
    </fixed>
    <fixed name="bend12.ry" stiffness="1224526.841498676" springlength="0">
      <joint joint="seg12_ry" coef="1"/>
    </fixed>
    <fixed name="bend1.rz" stiffness="1798434.588434123" springlength="0">
      <joint joint="seg1_rz" coef="1"/>
      <joint joint="seg2_rz" coef="0.46851140138610675"/>
      <joint joint="seg3_rz" coef="0.060504788742166915"/>
      <joint joint="seg4_rz" coef="0.023220862878356917"/>
      <joint joint="seg5_rz" coef="-0.004430098919185628"/>
      <joint joint="seg6_rz" coef="0.0007419568355872799"/>
      <joint joint="seg7_rz" coef="6.01612782616466e-05"/>
      <joint joint="impeller.disk_rz" coef="-2.578488651745093e-05"/>
    </fixed>
    <fixed name="bend2.rz" stiffness="4833712.633932737" springlength="0">
      <joint joint="seg2_rz" coef="1"/>
      <joint joint="seg3_rz" coef="-0.03305498429443906"/>
      <joint joint="seg4_rz" coef="0.027856703330834672"/>
      <joint joint="seg5_rz" coef="0.011735018242283993"/>
      <joint joint="seg6_rz" coef="-0.0019653911028705865"/>
      <joint joint="seg7_rz" coef="-0.0001593629647460168"/>
      <joint joint="impeller.disk_rz" coef="6.830233797874941e-05"/>
    </fixed>
    <fixed name="bend3.rz" stiffness="7101213.6597977085" springlength="0">
      <joint joint="seg3_rz" coef="1"/>
      <joint joint="seg4_rz" coef="-0.010306274180433866"/>
      <joint joint="seg5_rz" coef="0.02793140664961243"/>
      <joint joint="seg6_rz" coef="0.00820001285540943"/>
      <joint joint="seg7_rz" coef="0.000664894817975343"/>
      <joint joint="impeller.disk_rz" coef="-0.00028497129587196676"/>
    </fixed>
    <fixed name="bend4.rz" stiffness="7684828.977965568" springlength="0">
      <joint joint="seg4_rz" coef="1"/>
      <joint joint="seg5_rz" coef="-0.012586379975097177"/>
      <joint joint="seg6_rz" coef="0.041092943458448467"/>
      <joint joint="seg7_rz" coef="-0.003787105212195428"/>
      <joint joint="impeller.disk_rz" coef="0.0016231383532347402"/>
    </fixed>
    <fixed name="bend5.rz" stiffness="9771117.853845118" springlength="0">
      <joint joint="seg5_rz" coef="1"/>
      <joint joint="seg6_rz" coef="-0.002691400189726042"/>
      <joint joint="seg7_rz" coef="-0.053643814195656184"/>
      <joint joint="impeller.disk_rz" coef="-0.01085350865831007"/>
    </fixed>
    <fixed name="bend6.rz" stiffness="13159412.839450425" springlength="0">
      <joint joint="seg6_rz" coef="1"/>
      <joint joint="seg7_rz" coef="0.024004101210313353"/>
      <joint joint="impeller.disk_rz" coef="0.11046595710331805"/>
      <joint joint="seg8_rz" coef="-0.06524740309705368"/>
    </fixed>
    <fixed name="bend7.rz" stiffness="17284843.531573106" springlength="0">
      <joint joint="seg7_rz" coef="1"/>
      <joint joint="impeller.disk_rz" coef="0.9325619959771858"/>
      <joint joint="seg8_rz" coef="-0.19750596574857246"/>
      <joint joint="seg9_rz" coef="0.04646632406613037"/>
    </fixed>
    <fixed name="impeller.disk.shear.rz" stiffness="49503296.94100889" springlength="0">
      <joint joint="impeller.disk_rz" coef="1"/>
      <joint joint="seg8_rz" coef="-0.22781615729197618"/>
      <joint joint="seg9_rz" coef="0.026351180870220828"/>
      <joint joint="seg10_rz" coef="-0.006083311111853625"/>
      <joint joint="seg11_rz" coef="0.0017965101703363846"/>
      <joint joint="seg12_rz" coef="-0.00039002832240083975"/>
    </fixed>
    <fixed name="bend8.rz" stiffness="12158188.003357382" springlength="0">
      <joint joint="seg8_rz" coef="1"/>
      <joint joint="seg9_rz" coef="-0.020478979913782155"/>
      <joint joint="seg10_rz" coef="0.011477059112769613"/>
      <joint joint="seg11_rz" coef="0.00975074663864683"/>
      <joint joint="seg12_rz" coef="-0.002116919467767306"/>
    </fixed>
    <fixed name="bend9.rz" stiffness="10684692.80234948" springlength="0">
      <joint joint="seg9_rz" coef="1"/>
      <joint joint="seg10_rz" coef="-0.026904056349672533"/>
      <joint joint="seg11_rz" coef="0.0017443383503936154"/>
      <joint joint="seg12_rz" coef="0.010354681890444606"/>
    </fixed>
    <fixed name="bend10.rz" stiffness="6465888.997980528" springlength="0">
      <joint joint="seg10_rz" coef="1"/>
      <joint joint="seg11_rz" coef="-0.055688576682395914"/>
      <joint joint="seg12_rz" coef="0.021349797933352732"/>
    </fixed>
    <fixed name="bend11.rz" stiffness="6141573.834949521" springlength="0">
      <joint joint="seg11_rz" coef="1"/>
      <joint joint="seg12_rz" coef="0.08321417002318843"/>
    </fixed>
    <fixed name="bend12.rz" stiffness="1224526.841498676" springlength="0">
      <joint joint="seg12_rz" coef="1"/>
    </fixed>
    <fixed name="zz1.ry" armature="0.0035836871868274852">
      <joint joint="seg1_ry" coef="-0.5"/>
      <joint joint="seg2_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz2.ry" armature="0.00475407431173812">
      <joint joint="seg2_ry" coef="-0.5"/>
      <joint joint="seg3_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz3.ry" armature="0.005377371651288023">
      <joint joint="seg3_ry" coef="-0.5"/>
      <joint joint="seg4_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz4.ry" armature="0.006376678813338242">
      <joint joint="seg4_ry" coef="-0.5"/>
      <joint joint="seg5_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz5.ry" armature="0.00883393737891369">
      <joint joint="seg5_ry" coef="-0.5"/>
      <joint joint="seg6_ry" coef="0.5"/>
    </fixed>
    <fixed name="zz7.ry" armature="0.0096949639734562">
      <joint joint="seg7_ry" coef="0.5"/>
      <joint joint="seg8_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz8.ry" armature="0.0083898726693371">
      <joint joint="seg8_ry" coef="0.5"/>
      <joint joint="seg9_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz9.ry" armature="0.005987603900533033">
      <joint joint="seg9_ry" coef="0.5"/>
      <joint joint="seg10_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz10.ry" armature="0.0043305060314301905">
      <joint joint="seg10_ry" coef="0.5"/>
      <joint joint="seg11_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz11.ry" armature="0.004589996014332512">
      <joint joint="seg11_ry" coef="0.5"/>
      <joint joint="seg12_ry" coef="-0.5"/>
    </fixed>
    <fixed name="zz1.rz" armature="0.0035836871868274852">
      <joint joint="seg1_rz" coef="-0.5"/>
      <joint joint="seg2_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz2.rz" armature="0.00475407431173812">
      <joint joint="seg2_rz" coef="-0.5"/>
      <joint joint="seg3_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz3.rz" armature="0.005377371651288023">
      <joint joint="seg3_rz" coef="-0.5"/>
      <joint joint="seg4_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz4.rz" armature="0.006376678813338242">
      <joint joint="seg4_rz" coef="-0.5"/>
      <joint joint="seg5_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz5.rz" armature="0.00883393737891369">
      <joint joint="seg5_rz" coef="-0.5"/>
      <joint joint="seg6_rz" coef="0.5"/>
    </fixed>
    <fixed name="zz7.rz" armature="0.0096949639734562">
      <joint joint="seg7_rz" coef="0.5"/>
      <joint joint="seg8_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz8.rz" armature="0.0083898726693371">
      <joint joint="seg8_rz" coef="0.5"/>
      <joint joint="seg9_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz9.rz" armature="0.005987603900533033">
      <joint joint="seg9_rz" coef="0.5"/>
      <joint joint="seg10_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz10.rz" armature="0.0043305060314301905">
      <joint joint="seg10_rz" coef="0.5"/>
      <joint joint="seg11_rz" coef="-0.5"/>
    </fixed>
    <fixed name="zz11.rz" armature="0.004589996014332512">
      <joint joint="seg11_rz" coef="0.5"/>
      <joint joint="seg12_rz" coef="-0.5"/>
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

    <tendonpos tendon="ib.z" name="ib.z.len"/>

    <tendonvel tendon="ib.z" name="ib.z.lenvel"/>

    <tendonpos tendon="ob.y" name="ob.y.len"/>

    <tendonvel tendon="ob.y" name="ob.y.lenvel"/>

    <tendonpos tendon="ob.z" name="ob.z.len"/>

    <tendonvel tendon="ob.z" name="ob.z.lenvel"/>
  </sensor>
</mujoco>
