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
    <body name="seg0" pos="0.07625 0 0">
      <inertial pos="0.0014916019052394064 0 0" mass="6.156253183002107" diaginertia="0.005057823438746163 0.014836425598367 0.014836425598367"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_z" type="slide"/>
      <joint name="root_ry" axis="0 1 0"/>
      <joint name="root_rz"/>
      <joint name="spin" axis="1 0 0"/>
      <geom name="seg0.geom" size="0.04 0.07625" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
      <body name="seg1" pos="0.07625 0 0">
        <inertial pos="0.10213685665674185 0 0" mass="10.88494702925893" diaginertia="0.012397166422075931 0.04048279214171879 0.04048279214171879"/>
        <joint name="seg1_ry" stiffness="2997660.861117382" axis="0 1 0"/>
        <joint name="seg1_rz" stiffness="2997660.861117382"/>
        <geom name="seg1.geom" size="0.0475 0.09750000000000002" pos="0.09750000000000002 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
        <site name="ib" size="0.005 0 0" pos="0.0975 0 0"/>
        <body name="seg2" pos="0.19500000000000003 0 0">
          <inertial pos="0.2184696696988786 0 0" mass="29.683397558077935" diaginertia="0.045148322539577526 0.42073893436469434 0.42073893436469434"/>
          <joint name="seg2_ry" stiffness="3071639.8455420923" axis="0 1 0"/>
          <joint name="seg2_rz" stiffness="3071639.8455420923"/>
          <geom name="seg2.geom" size="0.05862 0.20249999999999996" pos="0.20249999999999996 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="seg3" pos="0.4049999999999999 0 0">
            <inertial pos="0.09750000000000003 0 0" mass="16.54621481294163" diaginertia="0.02842891538252825 0.06664527587977295 0.06664527587977295"/>
            <joint name="seg3_ry" stiffness="5935442.632223551" axis="0 1 0"/>
            <joint name="seg3_rz" stiffness="5935442.632223551"/>
            <geom name="seg3.geom" size="0.05862 0.09750000000000003" pos="0.09750000000000003 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
            <site name="impeller" size="0.005 0 0" pos="0.09750000000000003 0 0"/>
            <site name="impeller_unbalance" size="0.005 0 0" pos="0.09750000000000003 0 0"/>
            <body name="seg4" pos="0.19500000000000006 0 0">
              <inertial pos="0.10125000000000006 0 0" mass="17.18260769036245" diaginertia="0.02952233520493316 0.07347735981937695 0.07347735981937695"/>
              <joint name="seg4_ry" stiffness="8959158.69014875" axis="0 1 0"/>
              <joint name="seg4_rz" stiffness="8959158.69014875"/>
              <geom name="seg4.geom" size="0.05862 0.10124999999999995" pos="0.10124999999999995 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
              <body name="seg5" pos="0.2024999999999999 0 0">
                <inertial pos="0.10125000000000006 0 0" mass="12.500789867715495" diaginertia="0.015625987334644372 0.05053053654340628 0.05053053654340628"/>
                <joint name="seg5_ry" stiffness="6086746.0638796715" axis="0 1 0"/>
                <joint name="seg5_rz" stiffness="6086746.0638796715"/>
                <geom name="seg5.geom" size="0.05 0.10125000000000006" pos="0.10125000000000006 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
                <body name="seg6" pos="0.20250000000000012 0 0">
                  <inertial pos="0.090493041038618 0 0" mass="10.52034065811722" diaginertia="0.011698717342357598 0.03823085703611202 0.03823085703611202"/>
                  <joint name="seg6_ry" stiffness="4584434.437759411" axis="0 1 0"/>
                  <joint name="seg6_rz" stiffness="4584434.437759411"/>
                  <geom name="seg6.geom" size="0.0475 0.09749999999999992" pos="0.09749999999999992 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
                  <site name="ob" size="0.005 0 0" pos="0.09749999999999992 0 0"/>
                  <body name="seg7" pos="0.19499999999999984 0 0">
                    <inertial pos="0.006250000000000089 0 0" mass="0.557519795026208" diaginertia="0.0005035100648830441 0.0002590144047725927 0.0002590144047725927"/>
                    <joint name="seg7_ry" stiffness="5291431.278673856" axis="0 1 0"/>
                    <joint name="seg7_rz" stiffness="5291431.278673856"/>
                    <geom name="seg7.geom" size="0.0425 0.006250000000000089" pos="0.006250000000000089 0 0" quat="0.7071067811865476 0 -0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
                  </body>
                </body>
              </body>
            </body>
            <body name="impeller.disk" pos="0.09750000000000003 0 0">
              <inertial pos="0 0 0" mass="53.8461" diaginertia="0.9679906474953618 0.7499953237476809 0.7499953237476809"/>
              <geom name="impeller.geom" size="0.18952141659173713 0.02" quat="0.7071067811865476 0 0.7071067811865475 0" type="cylinder" contype="0" conaffinity="0" rgba="0.2 0.4 0.8 1"/>
            </body>
            <body name="impeller_unbalance.mass" pos="0.09750000000000003 0.013172541743970317 0">
              <inertial pos="0 0 0" mass="0.053899999999999997" diaginertia="5.39e-10 5.39e-10 5.39e-10"/>
              <site name="impeller_unbalance.mass"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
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
    <general name="spin_servo" joint="spin" ctrllimited="false" forcelimited="false" biastype="affine" gainprm="2232.765555459492" biasprm="0 0 -2232.765555459492"/>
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
