<!--
  Stacking (HO2 paper, appendix B.2): a two-finger parallel gripper over a 20 x 20 cm basket with
  three 5 cm cubes (red, green, yellow). The Sawyer arm is replaced by a gantry:
  slide joints x/y/z and a wrist hinge about z, each driven by a velocity servo,
  carry the hand. The gantry's slides are aligned with the world axes, so their
  positions are the TCP's position. The task adds gravity compensation for the
  gantry, integrates the finger speed into the fingers' position target and keeps
  the TCP inside the virtual walls (see tasks/stacking.cpp).

  World frame: z up, the table (and basket floor) surface at z = 0, the basket
  centred on the origin.
-->
<mujoco model="stacking">
  <compiler angle="radian" autolimits="true"/>
  <!-- 5 ms physics steps, 10 per 20 Hz control step. The implicit integrator keeps
       the stiff velocity servos stable at this step (kv * timestep / mass is above
       explicit Euler's limit of 2 for the gantry and the wrist);
       elliptic friction cones with a high impratio keep a squeezed cube from
       creeping out of the fingers. -->
  <option timestep="0.005" integrator="implicit" cone="elliptic" impratio="10"/>
  <size nconmax="200" njmax="600"/>

  <default>
    <geom solref="0.01 1" solimp="0.95 0.99 0.001"/>
    <default class="basket">
      <geom type="box" rgba="0.55 0.45 0.35 1" friction="0.6 0.005 0.0001"/>
    </default>
    <!-- Wooden-block-like cubes: 5 cm edge, 80 g. condim 4 adds torsional
         friction so a cube held by two pads does not spin about the grip axis. -->
    <default class="cube">
      <geom type="box" size="0.025 0.025 0.025" mass="0.08" condim="4" friction="1.0 0.01 0.0001"/>
    </default>
    <!-- Rubber finger pads. -->
    <default class="pad">
      <geom type="box" size="0.011 0.004 0.022" condim="4" friction="1.5 0.02 0.0001" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="finger">
      <joint type="slide" range="0 0.0415" damping="10" armature="0.01"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- Three views of the basket for pixel observations (HO2 paper, B.2: three
         64x64 RGB cameras): from the front, from the left and from above. -->
    <camera name="front" pos="0 -0.45 0.35" xyaxes="1 0 0 0 0.6 0.8"/>
    <camera name="left" pos="-0.45 0 0.35" xyaxes="0 -1 0 0.6 0 0.8"/>
    <camera name="top" pos="0 0 0.6" xyaxes="1 0 0 0 1 0"/>
    <!-- A plane, not a box: MuJoCo 2.2's box-box test returns spurious deep contacts
         between a large table box and a yawed cube. -->
    <geom name="table" type="plane" size="0.5 0.5 0.01" rgba="0.8 0.8 0.8 1" friction="0.6 0.005 0.0001"/>
    <!-- Basket: 20 x 20 cm inside, 6 cm walls. -->
    <geom name="basket_wall_px" class="basket" pos="0.105 0 0.03" size="0.005 0.11 0.03"/>
    <geom name="basket_wall_nx" class="basket" pos="-0.105 0 0.03" size="0.005 0.11 0.03"/>
    <geom name="basket_wall_py" class="basket" pos="0 0.105 0.03" size="0.1 0.005 0.03"/>
    <geom name="basket_wall_ny" class="basket" pos="0 -0.105 0.03" size="0.1 0.005 0.03"/>

    <!-- The gantry carriage; its four joints move the hand. At qpos = 0 the TCP is at
         the origin, so the slide positions are the TCP's coordinates. -->
    <body name="carriage" pos="0 0 0">
      <joint name="gantry_x" type="slide" axis="1 0 0" range="-0.12 0.12" damping="1" armature="0.05"/>
      <joint name="gantry_y" type="slide" axis="0 1 0" range="-0.12 0.12" damping="1" armature="0.05"/>
      <joint name="gantry_z" type="slide" axis="0 0 1" range="0.0 0.32" damping="1" armature="0.05"/>
      <joint name="wrist" type="hinge" axis="0 0 1" range="-3.2 3.2" damping="0.05" armature="0.002"/>
      <inertial pos="0 0 0.06" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
      <!-- The hand hangs from the wrist flange; the force/torque sensor sits at the
           flange and reads what the carriage exerts on the hand. -->
      <body name="hand" pos="0 0 0.055">
        <site name="wrist_ft" pos="0 0 0" size="0.005"/>
        <geom name="palm" type="box" pos="0 0 0" size="0.02 0.06 0.01" mass="0.4" rgba="0.3 0.3 0.35 1"/>
        <site name="tcp" pos="0 0 -0.055" size="0.004" rgba="1 0 0 1"/>
        <!-- Fingers close along the hand's y axis. Joint value 0 is fully open (inner
             pad faces 4.25 cm from the centre, 8.5 cm apart like the Robotiq 2F-85),
             0.0415 leaves 2 mm between the pads. -->
        <body name="finger_left" pos="0 0.0465 -0.033">
          <joint name="finger_left" class="finger" axis="0 -1 0"/>
          <geom name="finger_left_link" type="box" pos="0 0.002 0.012" size="0.008 0.002 0.012" mass="0.03"
                rgba="0.3 0.3 0.35 1"/>
          <geom name="pad_left" class="pad" pos="0 0 -0.022" mass="0.02"/>
        </body>
        <body name="finger_right" pos="0 -0.0465 -0.033">
          <joint name="finger_right" class="finger" axis="0 1 0"/>
          <geom name="finger_right_link" type="box" pos="0 -0.002 0.012" size="0.008 0.002 0.012" mass="0.03"
                rgba="0.3 0.3 0.35 1"/>
          <geom name="pad_right" class="pad" pos="0 0 -0.022" mass="0.02"/>
        </body>
      </body>
    </body>

    <body name="cube_red" pos="-0.05 -0.05 0.025">
      <freejoint name="cube_red"/>
      <geom name="cube_red" class="cube" rgba="0.85 0.15 0.15 1"/>
    </body>
    <body name="cube_green" pos="0.05 -0.05 0.025">
      <freejoint name="cube_green"/>
      <geom name="cube_green" class="cube" rgba="0.15 0.75 0.2 1"/>
    </body>
    <body name="cube_yellow" pos="0 0.05 0.025">
      <freejoint name="cube_yellow"/>
      <geom name="cube_yellow" class="cube" rgba="0.95 0.85 0.1 1"/>
    </body>
  </worldbody>

  <contact>
    <!-- The palm and the finger links ride above the pads; only pads touch cubes in a
         grasp, and the fingers never collide with each other or the palm. -->
    <exclude body1="hand" body2="finger_left"/>
    <exclude body1="hand" body2="finger_right"/>
    <exclude body1="finger_left" body2="finger_right"/>
  </contact>

  <equality>
    <!-- The two fingers are linked like the Robotiq's: they close symmetrically and
         centre the object between the pads. -->
    <joint name="fingers_coupled" joint1="finger_left" joint2="finger_right" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <!-- Velocity servos of the gantry (ctrl in m/s and rad/s); the task clamps the
         commanded velocity at the virtual walls. -->
    <velocity name="gantry_x" joint="gantry_x" kv="400" forcerange="-60 60"/>
    <velocity name="gantry_y" joint="gantry_y" kv="400" forcerange="-60 60"/>
    <velocity name="gantry_z" joint="gantry_z" kv="400" forcerange="-60 60"/>
    <velocity name="wrist" joint="wrist" kv="2" forcerange="-5 5"/>
    <!-- Force-limited position servos of the fingers (ctrl: closing travel in m);
         the force limit is the grip force. -->
    <position name="finger_left" joint="finger_left" kp="1500" forcerange="-20 20" ctrlrange="0 0.0415"/>
    <position name="finger_right" joint="finger_right" kp="1500" forcerange="-20 20" ctrlrange="0 0.0415"/>
  </actuator>

  <sensor>
    <force name="wrist_force" site="wrist_ft"/>
    <torque name="wrist_torque" site="wrist_ft"/>
    <framepos name="tcp_pos" objtype="site" objname="tcp"/>
    <framequat name="tcp_quat" objtype="site" objname="tcp"/>
  </sensor>
</mujoco>
