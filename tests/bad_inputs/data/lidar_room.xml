<!-- A floor and one box: the world the lidar cases of the bad-input corpus cast on. -->
<mujoco model="lidar_room">
  <worldbody>
    <geom name="floor" type="plane" size="10 10 0.1"/>
    <geom name="box" type="box" pos="3 0 1" size="0.5 0.5 1"/>
  </worldbody>
</mujoco>
