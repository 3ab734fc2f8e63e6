<mujoco>
  <asset>
    <mesh name="cube" file="cube.stl" scale="nan 0.5 0.5"/>
    <material name="grey" rgba="0.5 0.5 0.5 1"/>
  </asset>
  <default><default class="post"><geom type="cylinder" size="0. 0.5"/></default></default>
  <worldbody>
    <geom name="c<def
file="type="mesh" mesh="cube" pos="2 2 1" material="grey"/>ody>
    0 2"/>
  </worldbody>
</mujoco>
