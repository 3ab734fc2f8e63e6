<!--
  DWA-3D hexarotor: custom DJI F550 hexarotor of the paper (section "Setup", Appendix A).

  Frames: world z up. Body `hexarotor` origin = centre of the arm plane; body x forward, y left,
  z up. Units SI (m, kg, s).

  Size (paper: 0.8 m diameter, 0.3 m tall):
    F550 motor-to-motor diagonal 0.550 m -> arm length 0.275 m; 10-inch props (disc radius
    rounded to 0.125 m) -> tip-to-tip 0.275 + 0.125 = 0.400 m radius = 0.8 m diameter.
    Height: landing-skid bottom z = -0.150 m to OS0-32 top z = +0.150 m = 0.3 m.

  Rotors: sites rotor_1..rotor_6 at the prop hubs, azimuth 30 + 60 (i-1) deg counter-clockwise
  from body x (no arm straight ahead, so the FPV camera sees past the props), z = +0.05 m.
  Spin direction alternates, rotor_1 counter-clockwise seen from above (see
  sim/include/dwa3d/sim/vehicle/hexarotor.h); rotor forces and drag torques are applied by the
  simulator through xfrc_applied each step (MuJoCo 2.2 has no plugins).

  Mass 3.65 kg (paper). Every solid geom below carries an explicit mass; MuJoCo computes the
  body inertia from them (inertiafromgeom). Breakdown (typical catalogue masses):
    F550 frame 0.478 kg (DJI spec): centre plates 0.148 + six arms 0.055 each;
    six motors + ESCs + 10" props 0.130 kg each (0.780);
    6S 5200 mAh LiPo 0.800 kg, slung under the hub, 23.75 mm aft to balance camera + rangefinder;
    Ouster OS0-32 0.450 kg (datasheet ~0.45 kg) + mast 0.050 kg;
    Jetson Orin Nano devkit, Pixhawk 4, PDB, wiring, mounts 0.672 kg (the remainder);
    GoPro Hero 7 + mount 0.150 kg at the nose; landing gear 0.250 kg; 1D LiDAR 0.020 kg.
  Result (MuJoCo, checked by tests/sim/vehicle/test_model.cc): mass 3.650 kg, centre of mass
  on the body z axis at z = +0.0056 m; inertia about it in body axes Ixx 0.0517, Iyy 0.0544,
  Izz 0.0803 kg m^2 (Ixz -0.0004, the rest 0). That is the range reported for 3-4 kg
  F550-class hexarotors (roll/pitch ~0.05-0.08, yaw ~0.08-0.12 kg m^2).

  Collision: every geom collides (contype/conaffinity 1) and follows the real part's shape:
  prop discs (massless, they sweep the 0.8 m), arms, hub, battery, LiDAR, camera, skids. A
  contact therefore means the real drone would have touched. The LiDAR emulator excludes the
  whole `hexarotor` subtree from scans.

  Sensors: site lidar_os0 (OS0-32 optical centre, axes = body axes); site rangefinder (downward
  1D LiDAR: its site z axis points DOWN, i.e. the ray is +z of the site); camera fpv looks along
  body +x (MuJoCo cameras look along their -z, y up).
-->
<mujoco model="hexarotor_f550">
  <compiler angle="radian" inertiafromgeom="true"/>
  <!-- 1 kHz physics; no MuJoCo fluid model: body drag is applied by the simulator. -->
  <option timestep="0.001" gravity="0 0 -9.81" density="0" viscosity="0"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <default>
    <geom contype="1" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
          rgba="0.2 0.2 0.2 1"/>
    <default class="prop">
      <!-- Swept disc of a 10" prop: collides, no mass (prop mass is in the motor). -->
      <geom type="cylinder" size="0.125 0.004" mass="0" rgba="0.6 0.6 0.6 0.35"/>
    </default>
    <default class="motor">
      <geom type="cylinder" size="0.022 0.016" mass="0.130" rgba="0.1 0.1 0.1 1"/>
    </default>
    <default class="arm">
      <geom type="capsule" size="0.0125" mass="0.055" rgba="0.9 0.9 0.9 1"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 10" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" size="50 50 0.1" rgba="0.45 0.5 0.45 1"/>

    <body name="hexarotor" pos="0 0 1">
      <freejoint name="hexarotor_root"/>

      <!-- Frame: centre plates and arms (rotor i on the arm at azimuth 30 + 60 (i-1) deg). -->
      <geom name="hub" type="cylinder" size="0.090 0.012" mass="0.148"/>
      <geom name="arm_1" class="arm" fromto="0.051962 0.030000 0 0.220836 0.127500 0"/>
      <geom name="arm_2" class="arm" fromto="0 0.060000 0 0 0.255000 0"/>
      <geom name="arm_3" class="arm" fromto="-0.051962 0.030000 0 -0.220836 0.127500 0"/>
      <geom name="arm_4" class="arm" fromto="-0.051962 -0.030000 0 -0.220836 -0.127500 0"/>
      <geom name="arm_5" class="arm" fromto="0 -0.060000 0 0 -0.255000 0"/>
      <geom name="arm_6" class="arm" fromto="0.051962 -0.030000 0 0.220836 -0.127500 0"/>

      <!-- Motors (with ESC and prop mass) on the arm tips, top at z = 0.032. -->
      <geom name="motor_1" class="motor" pos="0.238157 0.137500 0.016"/>
      <geom name="motor_2" class="motor" pos="0 0.275000 0.016"/>
      <geom name="motor_3" class="motor" pos="-0.238157 0.137500 0.016"/>
      <geom name="motor_4" class="motor" pos="-0.238157 -0.137500 0.016"/>
      <geom name="motor_5" class="motor" pos="0 -0.275000 0.016"/>
      <geom name="motor_6" class="motor" pos="0.238157 -0.137500 0.016"/>

      <!-- Prop discs; rgba tints: red = counter-clockwise, blue = clockwise. -->
      <geom name="prop_1" class="prop" pos="0.238157 0.137500 0.050" rgba="0.8 0.3 0.3 0.35"/>
      <geom name="prop_2" class="prop" pos="0 0.275000 0.050" rgba="0.3 0.3 0.8 0.35"/>
      <geom name="prop_3" class="prop" pos="-0.238157 0.137500 0.050" rgba="0.8 0.3 0.3 0.35"/>
      <geom name="prop_4" class="prop" pos="-0.238157 -0.137500 0.050" rgba="0.3 0.3 0.8 0.35"/>
      <geom name="prop_5" class="prop" pos="0 -0.275000 0.050" rgba="0.8 0.3 0.3 0.35"/>
      <geom name="prop_6" class="prop" pos="0.238157 -0.137500 0.050" rgba="0.3 0.3 0.8 0.35"/>
      <site name="rotor_1" pos="0.238157 0.137500 0.050" size="0.01"/>
      <site name="rotor_2" pos="0 0.275000 0.050" size="0.01"/>
      <site name="rotor_3" pos="-0.238157 0.137500 0.050" size="0.01"/>
      <site name="rotor_4" pos="-0.238157 -0.137500 0.050" size="0.01"/>
      <site name="rotor_5" pos="0 -0.275000 0.050" size="0.01"/>
      <site name="rotor_6" pos="0.238157 -0.137500 0.050" size="0.01"/>

      <!-- Avionics stack on the top plate (Jetson, Pixhawk 4, PDB, wiring). -->
      <geom name="avionics" type="box" size="0.060 0.050 0.020" pos="0 0 0.032" mass="0.672"
            rgba="0.1 0.3 0.1 1"/>

      <!-- Ouster OS0-32 on a mast: base at z = 0.076, top at z = 0.150. -->
      <geom name="lidar_mast" type="cylinder" size="0.015 0.012" pos="0 0 0.064" mass="0.050"/>
      <geom name="lidar" type="cylinder" size="0.0435 0.037" pos="0 0 0.113" mass="0.450"
            rgba="0.15 0.15 0.15 1"/>
      <site name="lidar_os0" pos="0 0 0.113" size="0.01"/>

      <!-- Battery under the hub, 23.75 mm aft: nose camera + rangefinder leave the COM centred. -->
      <geom name="battery" type="box" size="0.080 0.035 0.030" pos="-0.02375 0 -0.042"
            mass="0.800" rgba="0.8 0.7 0.1 1"/>

      <!-- GoPro Hero 7 at the nose, and its FPV camera looking forward. -->
      <geom name="gopro" type="box" size="0.016 0.031 0.022" pos="0.120 0 -0.020" mass="0.150"/>
      <camera name="fpv" pos="0.137 0 -0.020" xyaxes="0 -1 0 0 0 1" fovy="90"/>

      <!-- Downward 1D LiDAR under the battery; site z points down (quat: 180 deg about x). -->
      <geom name="rangefinder_body" type="box" size="0.015 0.012 0.008" pos="0.05 0 -0.080"
            mass="0.020"/>
      <site name="rangefinder" pos="0.05 0 -0.088" quat="0 1 0 0" size="0.01"/>

      <!-- Landing gear: four legs and two skids; skid bottom at z = -0.150. -->
      <geom name="leg_1" type="capsule" size="0.006" fromto="0.06 0.06 -0.010 0.08 0.12 -0.145"
            mass="0.025"/>
      <geom name="leg_2" type="capsule" size="0.006" fromto="-0.06 0.06 -0.010 -0.08 0.12 -0.145"
            mass="0.025"/>
      <geom name="leg_3" type="capsule" size="0.006" fromto="0.06 -0.06 -0.010 0.08 -0.12 -0.145"
            mass="0.025"/>
      <geom name="leg_4" type="capsule" size="0.006" fromto="-0.06 -0.06 -0.010 -0.08 -0.12 -0.145"
            mass="0.025"/>
      <geom name="skid_left" type="capsule" size="0.005" fromto="0.14 0.12 -0.145 -0.14 0.12 -0.145"
            mass="0.075"/>
      <geom name="skid_right" type="capsule" size="0.005"
            fromto="0.14 -0.12 -0.145 -0.14 -0.12 -0.145" mass="0.075"/>
    </body>
  </worldbody>
</mujoco>
