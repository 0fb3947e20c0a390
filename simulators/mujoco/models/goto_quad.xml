<!-- Quadruped body of goto_targets (HO2 paper, B.4, Table 9: proprio 57, action 12):
     the ant's torso and leg layout with three joints per leg (hip yaw, hip pitch,
     knee pitch), motors with gear 150. Legs are fl (+x +y), fr (+x -y), bl (-x +y),
     br (-x -y); each pitch axis is z x (leg direction), so a positive angle lowers
     the link. Sensors are listed in proprio order (see README "goto_targets
     observation layout"). -->
<mujoco model="goto_quad">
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
        <body name="fl_hip" pos="0.2 0.2 0">
          <joint name="fl_hip_yaw" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="fl_hip" fromto="0 0 0 0.1 0.1 0"/>
          <body name="fl_thigh" pos="0.1 0.1 0">
            <joint name="fl_hip_pitch" type="hinge" axis="-1 1 0" range="0 40"/>
            <geom name="fl_thigh" fromto="0 0 0 0.2 0.2 0"/>
            <body name="fl_shin" pos="0.2 0.2 0">
              <joint name="fl_knee" type="hinge" axis="-1 1 0" range="30 70"/>
              <geom name="fl_shin" fromto="0 0 0 0.4 0.4 0"/>
              <site name="fl_foot" pos="0.4 0.4 0" size="0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="fr_leg" pos="0 0 0">
        <geom name="fr_aux" fromto="0 0 0 0.2 -0.2 0"/>
        <body name="fr_hip" pos="0.2 -0.2 0">
          <joint name="fr_hip_yaw" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="fr_hip" fromto="0 0 0 0.1 -0.1 0"/>
          <body name="fr_thigh" pos="0.1 -0.1 0">
            <joint name="fr_hip_pitch" type="hinge" axis="1 1 0" range="0 40"/>
            <geom name="fr_thigh" fromto="0 0 0 0.2 -0.2 0"/>
            <body name="fr_shin" pos="0.2 -0.2 0">
              <joint name="fr_knee" type="hinge" axis="1 1 0" range="30 70"/>
              <geom name="fr_shin" fromto="0 0 0 0.4 -0.4 0"/>
              <site name="fr_foot" pos="0.4 -0.4 0" size="0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="bl_leg" pos="0 0 0">
        <geom name="bl_aux" fromto="0 0 0 -0.2 0.2 0"/>
        <body name="bl_hip" pos="-0.2 0.2 0">
          <joint name="bl_hip_yaw" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="bl_hip" fromto="0 0 0 -0.1 0.1 0"/>
          <body name="bl_thigh" pos="-0.1 0.1 0">
            <joint name="bl_hip_pitch" type="hinge" axis="-1 -1 0" range="0 40"/>
            <geom name="bl_thigh" fromto="0 0 0 -0.2 0.2 0"/>
            <body name="bl_shin" pos="-0.2 0.2 0">
              <joint name="bl_knee" type="hinge" axis="-1 -1 0" range="30 70"/>
              <geom name="bl_shin" fromto="0 0 0 -0.4 0.4 0"/>
              <site name="bl_foot" pos="-0.4 0.4 0" size="0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="br_leg" pos="0 0 0">
        <geom name="br_aux" fromto="0 0 0 -0.2 -0.2 0"/>
        <body name="br_hip" pos="-0.2 -0.2 0">
          <joint name="br_hip_yaw" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="br_hip" fromto="0 0 0 -0.1 -0.1 0"/>
          <body name="br_thigh" pos="-0.1 -0.1 0">
            <joint name="br_hip_pitch" type="hinge" axis="1 -1 0" range="0 40"/>
            <geom name="br_thigh" fromto="0 0 0 -0.2 -0.2 0"/>
            <body name="br_shin" pos="-0.2 -0.2 0">
              <joint name="br_knee" type="hinge" axis="1 -1 0" range="30 70"/>
              <geom name="br_shin" fromto="0 0 0 -0.4 -0.4 0"/>
              <site name="br_foot" pos="-0.4 -0.4 0" size="0.1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="fl_hip_yaw" joint="fl_hip_yaw"/>
    <motor name="fl_hip_pitch" joint="fl_hip_pitch"/>
    <motor name="fl_knee" joint="fl_knee"/>
    <motor name="fr_hip_yaw" joint="fr_hip_yaw"/>
    <motor name="fr_hip_pitch" joint="fr_hip_pitch"/>
    <motor name="fr_knee" joint="fr_knee"/>
    <motor name="bl_hip_yaw" joint="bl_hip_yaw"/>
    <motor name="bl_hip_pitch" joint="bl_hip_pitch"/>
    <motor name="bl_knee" joint="bl_knee"/>
    <motor name="br_hip_yaw" joint="br_hip_yaw"/>
    <motor name="br_hip_pitch" joint="br_hip_pitch"/>
    <motor name="br_knee" joint="br_knee"/>
  </actuator>
  <sensor>
    <framepos name="torso_pos" objtype="site" objname="torso_site"/>
    <framezaxis name="torso_zaxis" objtype="site" objname="torso_site"/>
    <framepos name="fl_foot_pos" objtype="site" objname="fl_foot" reftype="site" refname="torso_site"/>
    <framepos name="fr_foot_pos" objtype="site" objname="fr_foot" reftype="site" refname="torso_site"/>
    <framepos name="bl_foot_pos" objtype="site" objname="bl_foot" reftype="site" refname="torso_site"/>
    <framepos name="br_foot_pos" objtype="site" objname="br_foot" reftype="site" refname="torso_site"/>
    <jointpos name="fl_hip_yaw_pos" joint="fl_hip_yaw"/>
    <jointpos name="fl_hip_pitch_pos" joint="fl_hip_pitch"/>
    <jointpos name="fl_knee_pos" joint="fl_knee"/>
    <jointpos name="fr_hip_yaw_pos" joint="fr_hip_yaw"/>
    <jointpos name="fr_hip_pitch_pos" joint="fr_hip_pitch"/>
    <jointpos name="fr_knee_pos" joint="fr_knee"/>
    <jointpos name="bl_hip_yaw_pos" joint="bl_hip_yaw"/>
    <jointpos name="bl_hip_pitch_pos" joint="bl_hip_pitch"/>
    <jointpos name="bl_knee_pos" joint="bl_knee"/>
    <jointpos name="br_hip_yaw_pos" joint="br_hip_yaw"/>
    <jointpos name="br_hip_pitch_pos" joint="br_hip_pitch"/>
    <jointpos name="br_knee_pos" joint="br_knee"/>
    <jointvel name="fl_hip_yaw_vel" joint="fl_hip_yaw"/>
    <jointvel name="fl_hip_pitch_vel" joint="fl_hip_pitch"/>
    <jointvel name="fl_knee_vel" joint="fl_knee"/>
    <jointvel name="fr_hip_yaw_vel" joint="fr_hip_yaw"/>
    <jointvel name="fr_hip_pitch_vel" joint="fr_hip_pitch"/>
    <jointvel name="fr_knee_vel" joint="fr_knee"/>
    <jointvel name="bl_hip_yaw_vel" joint="bl_hip_yaw"/>
    <jointvel name="bl_hip_pitch_vel" joint="bl_hip_pitch"/>
    <jointvel name="bl_knee_vel" joint="bl_knee"/>
    <jointvel name="br_hip_yaw_vel" joint="br_hip_yaw"/>
    <jointvel name="br_hip_pitch_vel" joint="br_hip_pitch"/>
    <jointvel name="br_knee_vel" joint="br_knee"/>
    <accelerometer name="accelerometer" site="torso_site"/>
    <gyro name="gyro" site="torso_site"/>
    <velocimeter name="velocimeter" site="torso_site"/>
    <touch name="fl_foot_touch" site="fl_foot"/>
    <touch name="fr_foot_touch" site="fr_foot"/>
    <touch name="bl_foot_touch" site="bl_foot"/>
    <touch name="br_foot_touch" site="br_foot"/>
    <framepos name="fl_foot_world" objtype="site" objname="fl_foot"/>
    <framepos name="fr_foot_world" objtype="site" objname="fr_foot"/>
    <framepos name="bl_foot_world" objtype="site" objname="bl_foot"/>
    <framepos name="br_foot_world" objtype="site" objname="br_foot"/>
  </sensor>
</mujoco>
