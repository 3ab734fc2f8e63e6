<mujoco>
  <asset><mesh name="m" file="2"/></asset>
  <worldbody><geom type="mesh" mesh="m"/></worldbody>
</mujoco>
