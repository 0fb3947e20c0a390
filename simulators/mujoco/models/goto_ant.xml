<!-- Ant body of goto_targets (HO2 paper, B.4, Table 9: proprio 41, action 8): the
     Gym ant's geometry (sphere torso, four capsule legs at 45 degrees, a hip yaw
     and an ankle pitch joint per leg, motors with gear 150). Legs are fl (+x +y),
     fr (+x -y), bl (-x +y), br (-x -y); each pitch axis is z x (leg direction), so
     a positive angle lowers the link. Sensors are listed in proprio order (see
     README "goto_targets observation layout"). -->
<mujoco model="goto_ant">
  <compiler angle="degree"/>
  <option timestep="0.01" integrator="Euler"/>
  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom type="capsule" size="0.08" contype="1" conaffinity="0" condim="3" density="5" friction="1 0.5 0.5" margin="0.01"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="150"/>
  </default>
  <worldbody>
    <include file="goto_room.xml"/>
    <body name="torso" pos="0 0 0.75">
      <freejoint name="root"/>
      <geom name="torso" type="sphere" size="0.25"/>
      <site name="torso_site" pos="0 0 0" size="0.02"/>
      <body name="fl_leg" pos="0 0 0">
        <geom name="fl_aux" fromto="0 0 0 0.2 0.2 0"/>
        <body name="fl_thigh" pos="0.2 0.2 0">
          <joint name="fl_hip" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="fl_thigh" fromto="0 0 0 0.2 0.2 0"/>
          <body name="fl_shin" pos="0.2 0.2 0">
            <joint name="fl_ankle" type="hinge" axis="-1 1 0" range="30 70"/>
            <geom name="fl_shin" fromto="0 0 0 0.4 0.4 0"/>
            <site name="fl_foot" pos="0.4 0.4 0" size="0.1"/>
          </body>
        </body>
      </body>
      <body name="fr_leg" pos="0 0 0">
        <geom name="fr_aux" fromto="0 0 0 0.2 -0.2 0"/>
        <body name="fr_thigh" pos="0.2 -0.2 0">
          <joint name="fr_hip" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="fr_thigh" fromto="0 0 0 0.2 -0.2 0"/>
          <body name="fr_shin" pos="0.2 -0.2 0">
            <joint name="fr_ankle" type="hinge" axis="1 1 0" range="30 70"/>
            <geom name="fr_shin" fromto="0 0 0 0.4 -0.4 0"/>
            <site name="fr_foot" pos="0.4 -0.4 0" size="0.1"/>
          </body>
        </body>
      </body>
      <body name="bl_leg" pos="0 0 0">
        <geom name="bl_aux" fromto="0 0 0 -0.2 0.2 0"/>
        <body name="bl_thigh" pos="-0.2 0.2 0">
          <joint name="bl_hip" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="bl_thigh" fromto="0 0 0 -0.2 0.2 0"/>
          <body name="bl_shin" pos="-0.2 0.2 0">
            <joint name="bl_ankle" type="hinge" axis="-1 -1 0" range="30 70"/>
            <geom name="bl_shin" fromto="0 0 0 -0.4 0.4 0"/>
            <site name="bl_foot" pos="-0.4 0.4 0" size="0.1"/>
          </body>
        </body>
      </body>
      <body name="br_leg" pos="0 0 0">
        <geom name="br_aux" fromto="0 0 0 -0.2 -0.2 0"/>
        <body name="br_thigh" pos="-0.2 -0.2 0">
          <joint name="br_hip" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="br_thigh" fromto="0 0 0 -0.2 -0.2 0"/>
          <body name="br_shin" pos="-0.2 -0.2 0">
            <joint name="br_ankle" type="hinge" axis="1 -1 0" range="30 70"/>
            <geom name="br_shin" fromto="0 0 0 -0.4 -0.4 0"/>
            <site name="br_foot" pos="-0.4 -0.4 0" size="0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="fl_hip" joint="fl_hip"/>
    <motor name="fl_ankle" joint="fl_ankle"/>
    <motor name="fr_hip" joint="fr_hip"/>
    <motor name="fr_ankle" joint="fr_ankle"/>
    <motor name="bl_hip" joint="bl_hip"/>
    <motor name="bl_ankle" joint="bl_ankle"/>
    <motor name="br_hip" joint="br_hip"/>
    <motor name="br_ankle" joint="br_ankle"/>
  </actuator>
  <sensor>
    <framepos name="torso_pos" objtype="site" objname="torso_site"/>
    <framezaxis name="torso_zaxis" objtype="site" objname="torso_site"/>
    <framepos name="fl_foot_pos" objtype="site" objname="fl_foot" reftype="site" refname="torso_site"/>
    <framepos name="fr_foot_pos" objtype="site" objname="fr_foot" reftype="site" refname="torso_site"/>
    <framepos name="bl_foot_pos" objtype="site" objname="bl_foot" reftype="site" refname="torso_site"/>
    <framepos name="br_foot_pos" objtype="site" objname="br_foot" reftype="site" refname="torso_site"/>
    <jointpos name="fl_hip_pos" joint="fl_hip"/>
    <jointpos name="fl_ankle_pos" joint="fl_ankle"/>
    <jointpos name="fr_hip_pos" joint="fr_hip"/>
    <jointpos name="fr_ankle_pos" joint="fr_ankle"/>
    <jointpos name="bl_hip_pos" joint="bl_hip"/>
    <jointpos name="bl_ankle_pos" joint="bl_ankle"/>
    <jointpos name="br_hip_pos" joint="br_hip"/>
    <jointpos name="br_ankle_pos" joint="br_ankle"/>
    <jointvel name="fl_hip_vel" joint="fl_hip"/>
    <jointvel name="fl_ankle_vel" joint="fl_ankle"/>
    <jointvel name="fr_hip_vel" joint="fr_hip"/>
    <jointvel name="fr_ankle_vel" joint="fr_ankle"/>
    <jointvel name="bl_hip_vel" joint="bl_hip"/>
    <jointvel name="bl_ankle_vel" joint="bl_ankle"/>
    <jointvel name="br_hip_vel" joint="br_hip"/>
    <jointvel name="br_ankle_vel" joint="br_ankle"/>
    <accelerometer name="accelerometer" site="torso_site"/>
    <gyro name="gyro" site="torso_site"/>
    <velocimeter name="velocimeter" site="torso_site"/>
  </sensor>
</mujoco>
