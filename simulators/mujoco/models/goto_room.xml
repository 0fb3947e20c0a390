<!-- The room of goto_targets (HO2 paper, B.4), included into each body's worldbody.
     Walls and targets are mocap bodies: their poses live in mjData, so each
     instance places them for its own room_half_size and layout at reset. The wall
     boxes are 100 m long (the largest allowed room) and only their placement sets
     the room's size. Targets are visual only (no contact). -->
<mujoco>
  <!-- Top-down view for image observations (the small pixel task): at 5.5 m with
       MuJoCo's default 45 degree field of view it sees a square of about 4.5 m,
       a room of room_half_size 2 with its walls. -->
  <camera name="top" pos="0 0 5.5" xyaxes="1 0 0 0 1 0"/>
  <geom name="floor" type="plane" size="50 50 0.1" contype="1" conaffinity="1" rgba="0.8 0.8 0.75 1"/>
  <body name="wall_east" mocap="true" pos="4.1 0 0.25">
    <geom type="box" size="0.1 50 0.25" contype="1" conaffinity="1" rgba="0.5 0.5 0.55 1"/>
  </body>
  <body name="wall_west" mocap="true" pos="-4.1 0 0.25">
    <geom type="box" size="0.1 50 0.25" contype="1" conaffinity="1" rgba="0.5 0.5 0.55 1"/>
  </body>
  <body name="wall_north" mocap="true" pos="0 4.1 0.25">
    <geom type="box" size="50 0.1 0.25" contype="1" conaffinity="1" rgba="0.5 0.5 0.55 1"/>
  </body>
  <body name="wall_south" mocap="true" pos="0 -4.1 0.25">
    <geom type="box" size="50 0.1 0.25" contype="1" conaffinity="1" rgba="0.5 0.5 0.55 1"/>
  </body>
  <body name="target_0" mocap="true" pos="1 0 0.005">
    <geom type="box" size="0.5 0.5 0.005" contype="0" conaffinity="0" rgba="0.9 0.2 0.2 0.5"/>
  </body>
  <body name="target_1" mocap="true" pos="0 1 0.005">
    <geom type="box" size="0.5 0.5 0.005" contype="0" conaffinity="0" rgba="0.2 0.9 0.2 0.5"/>
  </body>
  <body name="target_2" mocap="true" pos="-1 0 0.005">
    <geom type="box" size="0.5 0.5 0.005" contype="0" conaffinity="0" rgba="0.2 0.2 0.9 0.5"/>
  </body>
</mujoco>
