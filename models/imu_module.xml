<!-- The IMU module on a desk, for imubench's truth simulation (sim/simulate.hpp).
     Module: rigid box 39 x 39 x 8 mm, 20 g, free joint, IMU site "imu" at its centre (the body
     origin and centre of mass), sensors on the site. The module's geom has contype = conaffinity = 0:
     it never touches the table; the simulation's pose controller holds it on the table top
     (a sliding box with friction hops at ~60 Hz). The module starts resting flat on the table,
     and that starting pose is the desk pose of the motion script.
     Gravity, magnetic field and time step are overwritten from the scenario. -->
<mujoco model="imu_module">
  <compiler angle="radian"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81" magnetic="0 0 0"/>

  <worldbody>
    <!-- table top at z = 0.75 m -->
    <geom name="table" type="box" pos="0 0 0.725" size="0.6 0.4 0.025" rgba="0.55 0.4 0.25 1"/>
    <body name="module" pos="0 0 0.754">
      <freejoint name="module_free"/>
      <geom name="module_case" type="box" size="0.0195 0.0195 0.004" mass="0.02"
            contype="0" conaffinity="0" rgba="0.2 0.3 0.8 1"/>
      <site name="imu" pos="0 0 0" size="0.002"/>
    </body>
  </worldbody>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <magnetometer name="imu_mag" site="imu"/>
    <framepos name="imu_pos" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
