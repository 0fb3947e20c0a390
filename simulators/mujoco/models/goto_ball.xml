<!-- Ball body of goto_targets (HO2 paper, B.4, Table 9: proprio 16, action 2). A torso
     that slides in x, y, z and yaws ("steer") carries a sphere that spins about
     the torso's y axis ("roll"); friction with the floor turns the spin into
     rolling along the torso's heading (+x). Actions: [steer torque, roll torque].
     Sensors are listed in proprio order (see README "goto_targets observation
     layout"). -->
<mujoco model="goto_ball">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="Euler"/>
  <default>
    <geom contype="1" conaffinity="0" condim="3" friction="1 0.005 0.0001"/>
    <joint limited="false"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <include file="goto_room.xml"/>
    <body name="torso" pos="0 0 0.25">
      <joint name="root_x" type="slide" axis="1 0 0"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_z" type="slide" axis="0 0 1"/>
      <joint name="steer" type="hinge" axis="0 0 1" damping="0.1" armature="0.01"/>
      <!-- a small head marks the heading; it never touches anything -->
      <geom name="head" type="sphere" size="0.06" pos="0.1 0 0.3" mass="0.5" contype="0" conaffinity="0"/>
      <site name="torso_site" pos="0 0 0" size="0.02"/>
      <!-- Egocentric top-down view for image observations (the small pixel task): it
           follows the torso and turns with its heading (image up = +x), looking
           straight down from 4 m with a 90 degree field of view, so it sees about 8.5 m
           square of floor centred on the ball. -->
      <camera name="ego" pos="0 0 4" xyaxes="0 -1 0 1 0 0" fovy="90"/>
      <body name="ball" pos="0 0 0">
        <joint name="roll" type="hinge" axis="0 1 0" damping="0.2" armature="0.01"/>
        <geom name="ball" type="sphere" size="0.25" mass="1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="steer" joint="steer" gear="0.5"/>
    <motor name="roll" joint="roll" gear="2"/>
  </actuator>
  <sensor>
    <framepos name="torso_pos" objtype="site" objname="torso_site"/>
    <jointpos name="roll_pos" joint="roll"/>
    <jointpos name="steer_pos" joint="steer"/>
    <jointvel name="roll_vel" joint="roll"/>
    <jointvel name="steer_vel" joint="steer"/>
    <accelerometer name="accelerometer" site="torso_site"/>
    <gyro name="gyro" site="torso_site"/>
    <velocimeter name="velocimeter" site="torso_site"/>
  </sensor>
</mujoco>
