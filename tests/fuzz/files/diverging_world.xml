<!-- A 1 g body on a horizontal spring slightly too stiff for MuJoCo's semi-implicit Euler at
     1 kHz (omega dt = 2.02 > 2): displaced by 1e-300 m, the oscillation grows about 1.3x per
     step, and MuJoCo flags bad accelerations a few seconds into the run (mid-flight). -->
<mujoco model="diverging">
  <worldbody>
    <body name="bad_spring" pos="2.5 2.5 3">
      <joint name="bad" type="slide" axis="1 0 0" stiffness="4100" springref="1e-300"/>
      <geom type="sphere" size="0.01" mass="0.001" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
