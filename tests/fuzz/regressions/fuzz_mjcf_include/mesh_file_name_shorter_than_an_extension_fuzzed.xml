<mujoco>
  <asset>
    <mesh name="cube" file="2"/>
cube.stl" scale="0.5 0.5 0.5"/>
    <material name="grey" rgba="0.5 0.5 0.5 1"/>
  </asset>
  <default><default class="post"><geom type="cylinder" size="0.05 0.5"/></default></default>
  <worldbody>
    <geom name="cÞß‹†šÂÞmesh" mesh="cube" pos="2 2 1" material="grey"/>
    <body name="door" pos="1 -1 1">)joint type="hinge" axis="0 0 1"/><geom class="post"/></body>
    <site name="s" pos="0 0 2"/>
  </worldbody>
</mujoco>
