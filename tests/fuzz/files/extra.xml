<mujoco><worldbody><geom name="pillar" type="box" pos="1 1 1" size="0.1 0.1 1"/></worldbody></mujoco>
