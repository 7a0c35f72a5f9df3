<!-- Windows world: a 40 m x 6 m corridor (x from 0 to 40, y from -3 to 3) closed by walls 4 m high,
     crossed by three walls with openings at different heights and a low ceiling section, so that
     flying over or under is a real choice (made for 3-D planning, loop.planning_dim: 3):
     - w1 at x = 8: a low window (y -2.0..-0.4, z 0.3..1.5) and a high one (y 0.6..2.2, z 2.0..3.2);
       at the 1.5 m flight altitude of 2-D planning the wall is closed.
     - x = 14..20: a ceiling slab (z 1.9..2.2) across the corridor, a sill (z 0..0.7) under it at
       x = 16..18: under the slab (z 0.7..1.9) or over it (z > 2.2).
     - w2 at x = 26: a high window (y -2.4..-1.0, z 2.3..3.3) and a floor gap (y -0.5..1.1,
       z 0..1.2).
     - w3 at x = 33: open over the top at one side (y -2.6..-1.0, z > 2.2) and a side window
       (y 1.2..2.6, z 0.6..1.8).
     Generated once from these figures by a short script (wall strips around each opening); edit by
     hand freely. Opens on its own in MuJoCo's viewer. -->
<mujoco model="windows">
  <custom>
    <numeric name="quadloop_start" data="1 0 1.5"/>
    <numeric name="quadloop_goal" data="39 0 1.5"/>
    <numeric name="quadloop_bounds" data="-1.5 -3.5 -0.5 41.5 3.5 4"/>
  </custom>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.33 0.36" rgb2="0.22 0.25 0.28"
             width="512" height="512"/>
    <material name="ground" texture="grid" texrepeat="40 40" reflectance="0"/>
    <material name="side" rgba="0.55 0.58 0.62 0.35"/>
    <material name="wall" rgba="0.75 0.3 0.25 1"/>
    <material name="ceiling" rgba="0.35 0.45 0.7 1"/>
    <material name="obstacle" rgba="0.85 0.6 0.2 1"/>
  </asset>
  <worldbody>
    <light pos="20 0 25" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" pos="20 0 0" size="30 10 0.1" material="ground"/>
    <geom name="wall_left" type="box" pos="20.000 3.100 2.0" size="21.200 0.100 2.0" material="side"/>
    <geom name="wall_right" type="box" pos="20.000 -3.100 2.0" size="21.200 0.100 2.0" material="side"/>
    <geom name="wall_start" type="box" pos="-1.100 0.000 2.0" size="0.100 3.200 2.0" material="side"/>
    <geom name="wall_end" type="box" pos="41.100 0.000 2.0" size="0.100 3.200 2.0" material="side"/>
    <geom name="w1_s0" type="box" pos="8.000 -2.500 2.000" size="0.150 0.500 2.000" material="wall"/>
    <geom name="w1_s1" type="box" pos="8.000 -1.200 0.150" size="0.150 0.800 0.150" material="wall"/>
    <geom name="w1_s2" type="box" pos="8.000 -1.200 2.750" size="0.150 0.800 1.250" material="wall"/>
    <geom name="w1_s3" type="box" pos="8.000 0.100 2.000" size="0.150 0.500 2.000" material="wall"/>
    <geom name="w1_s4" type="box" pos="8.000 1.400 1.000" size="0.150 0.800 1.000" material="wall"/>
    <geom name="w1_s5" type="box" pos="8.000 1.400 3.600" size="0.150 0.800 0.400" material="wall"/>
    <geom name="w1_s6" type="box" pos="8.000 2.600 2.000" size="0.150 0.400 2.000" material="wall"/>
    <geom name="ceiling" type="box" pos="17.000 0.000 2.050" size="3.000 3.000 0.150" material="ceiling"/>
    <geom name="sill" type="box" pos="17.000 0.000 0.350" size="1.000 3.000 0.350" material="obstacle"/>
    <geom name="w2_s0" type="box" pos="26.000 -2.700 2.000" size="0.150 0.300 2.000" material="wall"/>
    <geom name="w2_s1" type="box" pos="26.000 -1.700 1.150" size="0.150 0.700 1.150" material="wall"/>
    <geom name="w2_s2" type="box" pos="26.000 -1.700 3.650" size="0.150 0.700 0.350" material="wall"/>
    <geom name="w2_s3" type="box" pos="26.000 -0.750 2.000" size="0.150 0.250 2.000" material="wall"/>
    <geom name="w2_s4" type="box" pos="26.000 0.300 2.600" size="0.150 0.800 1.400" material="wall"/>
    <geom name="w2_s5" type="box" pos="26.000 2.050 2.000" size="0.150 0.950 2.000" material="wall"/>
    <geom name="w3_s0" type="box" pos="33.000 -2.800 2.000" size="0.150 0.200 2.000" material="wall"/>
    <geom name="w3_s1" type="box" pos="33.000 -1.800 1.100" size="0.150 0.800 1.100" material="wall"/>
    <geom name="w3_s2" type="box" pos="33.000 0.100 2.000" size="0.150 1.100 2.000" material="wall"/>
    <geom name="w3_s3" type="box" pos="33.000 1.900 0.300" size="0.150 0.700 0.300" material="wall"/>
    <geom name="w3_s4" type="box" pos="33.000 1.900 2.900" size="0.150 0.700 1.100" material="wall"/>
    <geom name="w3_s5" type="box" pos="33.000 2.800 2.000" size="0.150 0.200 2.000" material="wall"/>
  </worldbody>
</mujoco>
