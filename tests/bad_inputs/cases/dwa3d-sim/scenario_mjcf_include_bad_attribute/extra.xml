<mujoco><worldbody><geom type="sphere" size="x"/></worldbody></mujoco>
