<!-- Gaps: a 40 m x 8 m hall (x from 0 to 40, y from -4 to 4) where clearance is a choice. Three
     gates 2.0 / 2.5 / 2.2 m wide (walls across the hall, 0.3 m thick, floor to 3 m):
       gate1 at x = 7,  gap y in [0, 2]        (centre y = 1, 1.0 m to each edge)
       gate2 at x = 21, gap y in [-2.5, 0]     (centre y = -1.25, 1.25 m)
       gate3 at x = 35, gap y in [-0.6, 1.6]   (centre y = 0.5, 1.1 m)
     each off the straight start-goal line (y = 0), so a planner can cut close to a gate edge or
     take the middle; and two pillar fields (radius 0.3 m, 2.4 to 3.4 m between pillars) between
     them, with room to pass a pillar at 0.5 m or at more than 1 m. Obstacles from the floor to
     3 m. Hand-placed; opens on its own in MuJoCo's viewer.
     `quadloop run` with world=worlds/gaps.xml set. -->
<mujoco model="gaps">
  <custom>
    <numeric name="quadloop_start" data="1 0 1.5"/>
    <numeric name="quadloop_goal" data="39 0 1.5"/>
    <numeric name="quadloop_bounds" data="-1.5 -4.5 -0.5 41.5 4.5 6"/>
  </custom>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.33 0.36" rgb2="0.22 0.25 0.28"
             width="512" height="512"/>
    <material name="ground" texture="grid" texrepeat="40 40" reflectance="0"/>
    <material name="wall" rgba="0.55 0.58 0.62 0.35"/>
    <material name="gate" rgba="0.75 0.3 0.25 1"/>
    <material name="pillar" rgba="0.85 0.6 0.2 1"/>
  </asset>
  <worldbody>
    <light pos="20 0 25" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" pos="20 0 0" size="30 10 0.1" material="ground"/>
    <geom name="wall_left" type="box" pos="20.000 4.100 1.5" size="21.200 0.100 1.5" material="wall"/>
    <geom name="wall_right" type="box" pos="20.000 -4.100 1.5" size="21.200 0.100 1.5" material="wall"/>
    <geom name="wall_start" type="box" pos="-1.100 0.000 1.5" size="0.100 4.200 1.5" material="wall"/>
    <geom name="wall_end" type="box" pos="41.100 0.000 1.5" size="0.100 4.200 1.5" material="wall"/>
    <!-- gate1: 2.0 m, y in [0, 2] -->
    <geom name="gate1_low" type="box" pos="7.000 -2.000 1.5" size="0.150 2.000 1.5" material="gate"/>
    <geom name="gate1_high" type="box" pos="7.000 3.000 1.5" size="0.150 1.000 1.5" material="gate"/>
    <!-- pillar field 1 -->
    <geom name="p1_0" type="cylinder" pos="11.000 -1.500 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p1_1" type="cylinder" pos="12.000 1.800 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p1_2" type="cylinder" pos="14.000 0.000 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p1_3" type="cylinder" pos="15.500 -2.600 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p1_4" type="cylinder" pos="16.000 2.400 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p1_5" type="cylinder" pos="17.500 -0.400 1.5" size="0.300 1.5" material="pillar"/>
    <!-- gate2: 2.5 m, y in [-2.5, 0] -->
    <geom name="gate2_low" type="box" pos="21.000 -3.250 1.5" size="0.150 0.750 1.5" material="gate"/>
    <geom name="gate2_high" type="box" pos="21.000 2.000 1.5" size="0.150 2.000 1.5" material="gate"/>
    <!-- pillar field 2 -->
    <geom name="p2_0" type="cylinder" pos="25.000 0.800 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p2_1" type="cylinder" pos="26.000 -2.000 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p2_2" type="cylinder" pos="28.000 1.800 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p2_3" type="cylinder" pos="28.500 -0.600 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p2_4" type="cylinder" pos="30.500 -2.800 1.5" size="0.300 1.5" material="pillar"/>
    <geom name="p2_5" type="cylinder" pos="31.000 0.900 1.5" size="0.300 1.5" material="pillar"/>
    <!-- gate3: 2.2 m, y in [-0.6, 1.6] -->
    <geom name="gate3_low" type="box" pos="35.000 -2.300 1.5" size="0.150 1.700 1.5" material="gate"/>
    <geom name="gate3_high" type="box" pos="35.000 2.800 1.5" size="0.150 1.200 1.5" material="gate"/>
  </worldbody>
</mujoco>
