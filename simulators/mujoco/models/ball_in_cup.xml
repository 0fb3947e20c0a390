<!-- Ball-in-cup, written for HO2 after the HO2 paper's Sawyer setup (appendix B.2, Tables 7-8): a
     7-joint arm on a pedestal with a cup on its wrist flange and a ball on a string
     tied to a bearing between flange and cup.

     Arm: the Sawyer joint order (1 base yaw, 2 shoulder pitch, 3 upper-arm roll,
     4 elbow pitch, 5 forearm roll, 6 wrist pitch, 7 flange roll) with Sawyer-like link
     lengths and masses. Only joints 1, 2, 6 and 7 are actuated in the paper; joints 3, 4
     and 5 are held fixed at zero, so here they are rigid connections (the task reports
     0 for them). Zero pose: upper arm and forearm straight along +x; the home pose
     (set by the task) turns the wrist by -pi/2 so the cup opens upwards.
     Actuation: joint velocity servos (force = kv (command - qvel)) with Sawyer's
     torque limits (80 Nm shoulder, 9 Nm wrist), commands in [-2, 2] rad/s (Table 7).
     The task adds the arm's gravity and Coriolis torques, as the robot's internal
     controller does, so a zero command holds the arm still. The implicit integrator
     keeps the stiff servos stable at the 2 ms timestep; 25 steps make one 20 Hz
     control step.

     Cup (paper: radius 11 cm, height 17 cm): a floor disc and 16 wall boxes around an
     inner radius of 0.11 m, 0.17 m high. Frame "cup_frame": origin at the centre of the
     cup's inner bottom, z along the cup's axis, out of the opening.
     Ball: 4.9 cm diameter (radius 0.0245 m), 50 g (the paper gives no mass), on a free
     joint. String: a spatial tendon from the bearing to the ball's centre, limited to
     the paper's 46.5 cm; it is slack below that length and passes through geoms (it
     does not wrap around the rim).

     Collision groups: arm and cup (contype 1, conaffinity 0) never touch each other,
     floor and pedestal (contype 0, conaffinity 2) touch only the ball, the ball
     (contype 3, conaffinity 1) touches everything. -->
<mujoco model="ball_in_cup">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicit" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" limited="true" armature="0.1" damping="0.5"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" rgba="0.6 0.6 0.65 1"/>
    <velocity ctrllimited="true" ctrlrange="-2 2" forcelimited="true"/>
    <default class="cup">
      <geom rgba="0.9 0.9 0.95 0.5" mass="0.0125"/>
    </default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" contype="0" conaffinity="2" rgba="0.8 0.9 0.8 1"/>
    <!-- Two views of the arm, cup and ball for pixel observations (HO2 paper, B.2: two
         64x64 RGB cameras): from the front and from the side. -->
    <camera name="front" pos="0.9 -1.6 1.1" xyaxes="1 0 0 0 0 1"/>
    <camera name="side" pos="2.5 0 1.1" xyaxes="0 1 0 0 0 1"/>
    <geom name="pedestal" type="cylinder" fromto="0 0 0 0 0 0.9" size="0.12" contype="0" conaffinity="2"/>
    <geom name="arm_base" type="cylinder" fromto="0 0 0.9 0 0 1.0" size="0.09" contype="0" conaffinity="2"/>
    <body name="link1" pos="0 0 1.0">
      <joint name="j1" axis="0 0 1" range="-3.05 3.05"/>
      <geom name="link1_geom" type="capsule" fromto="0 0 0 0 0 0.2" size="0.07" mass="4"/>
      <body name="link2" pos="0.08 0 0.2">
        <joint name="j2" axis="0 1 0" range="-1.57 1.0"/>
        <geom name="upper_arm_geom" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06" mass="3"/>
        <body name="link4" pos="0.4 0 0">
          <geom name="forearm_geom" type="capsule" fromto="0 0 0 0.4 0 0" size="0.05" mass="2"/>
          <body name="link6" pos="0.4 0 0">
            <joint name="j6" axis="0 1 0" range="-2.9 2.9"/>
            <geom name="wrist_geom" type="capsule" fromto="0 0 0 0.1 0 0" size="0.04" mass="0.8"/>
            <body name="link7" pos="0.1 0 0">
              <joint name="j7" axis="1 0 0" range="-4.7 4.7"/>
              <geom name="flange_geom" type="cylinder" fromto="0 0 0 0.02 0 0" size="0.04" mass="0.2"/>
              <site name="bearing" pos="0.01 0 0" size="0.005"/>
              <body name="cup" pos="0.03 0 0" zaxis="1 0 0">
                <site name="cup_frame" pos="0 0 0" size="0.005"/>
                <geom name="cup_bottom" class="cup" type="cylinder" fromto="0 0 -0.01 0 0 0" size="0.122" mass="0.1"/>
                <geom name="cup_wall_00" class="cup" type="box" pos="0.116000 0.000000 0.085" euler="0 0 0.000000" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_01" class="cup" type="box" pos="0.107170 0.044391 0.085" euler="0 0 0.392699" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_02" class="cup" type="box" pos="0.082024 0.082024 0.085" euler="0 0 0.785398" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_03" class="cup" type="box" pos="0.044391 0.107170 0.085" euler="0 0 1.178097" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_04" class="cup" type="box" pos="0.000000 0.116000 0.085" euler="0 0 1.570796" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_05" class="cup" type="box" pos="-0.044391 0.107170 0.085" euler="0 0 1.963495" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_06" class="cup" type="box" pos="-0.082024 0.082024 0.085" euler="0 0 2.356194" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_07" class="cup" type="box" pos="-0.107170 0.044391 0.085" euler="0 0 2.748894" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_08" class="cup" type="box" pos="-0.116000 0.000000 0.085" euler="0 0 3.141593" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_09" class="cup" type="box" pos="-0.107170 -0.044391 0.085" euler="0 0 3.534292" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_10" class="cup" type="box" pos="-0.082024 -0.082024 0.085" euler="0 0 3.926991" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_11" class="cup" type="box" pos="-0.044391 -0.107170 0.085" euler="0 0 4.319690" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_12" class="cup" type="box" pos="0.000000 -0.116000 0.085" euler="0 0 4.712389" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_13" class="cup" type="box" pos="0.044391 -0.107170 0.085" euler="0 0 5.105088" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_14" class="cup" type="box" pos="0.082024 -0.082024 0.085" euler="0 0 5.497787" size="0.006 0.024228 0.085"/>
                <geom name="cup_wall_15" class="cup" type="box" pos="0.107170 -0.044391 0.085" euler="0 0 5.890486" size="0.006 0.024228 0.085"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- Placed by the task, hanging below the bearing. -->
    <body name="ball" pos="0.88 0 0.845">
      <freejoint name="ball_free"/>
      <geom name="ball_geom" type="sphere" size="0.0245" mass="0.05" contype="3" conaffinity="1"
            rgba="0.95 0.85 0.1 1"/>
      <site name="ball_center" pos="0 0 0" size="0.005"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="string" limited="true" range="0 0.465" width="0.002" solreflimit="0.004 1"
             solimplimit="0.95 0.99 0.001">
      <site site="bearing"/>
      <site site="ball_center"/>
    </spatial>
  </tendon>
  <actuator>
    <velocity name="j1_velocity" joint="j1" kv="300" forcerange="-80 80"/>
    <velocity name="j2_velocity" joint="j2" kv="300" forcerange="-80 80"/>
    <velocity name="j6_velocity" joint="j6" kv="30" forcerange="-9 9"/>
    <velocity name="j7_velocity" joint="j7" kv="30" forcerange="-9 9"/>
  </actuator>
</mujoco>
