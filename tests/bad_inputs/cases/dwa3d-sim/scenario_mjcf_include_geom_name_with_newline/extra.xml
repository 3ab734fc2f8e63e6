<mujoco>
  <worldbody>
    <geom name="two
lines" type="box" size="0.1 0.1 0.1" pos="nan 2 1"/>
  </worldbody>
</mujoco>
