// Inline MJCF scenes shared by the sensor tests and tools/bench/bench_lidar.cc (no dependency on
// models/, no test framework).
#pragma once

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace dwa3d::sim::sensors::testing {

// Closed box room, interior x in [-5, 5], y in [-4, 4], z in [0, 3] (walls 0.1 m thick).
inline std::string RoomWalls() {
  return R"(
    <geom name="floor"   type="box" pos="0 0 -0.05"  size="5.1 4.1 0.05"/>
    <geom name="ceiling" type="box" pos="0 0 3.05"   size="5.1 4.1 0.05"/>
    <geom name="wall_px" type="box" pos="5.05 0 1.5"  size="0.05 4.1 1.6"/>
    <geom name="wall_nx" type="box" pos="-5.05 0 1.5" size="0.05 4.1 1.6"/>
    <geom name="wall_py" type="box" pos="0 4.05 1.5"  size="5.1 0.05 1.6"/>
    <geom name="wall_ny" type="box" pos="0 -4.05 1.5" size="5.1 0.05 1.6"/>)";
}

// The room with furniture of every primitive type and one free body.
inline std::string FurnishedRoom() {
  return RoomWalls() + R"(
    <geom name="table" type="box" pos="2 1 0.4" size="0.6 0.4 0.4" euler="0 0 0.3"/>
    <geom name="ball" type="sphere" pos="-2 -1 1" size="0.5"/>
    <geom name="pillar" type="cylinder" pos="-3 2 1.5" size="0.3 1.5"/>
    <geom name="pipe" type="capsule" pos="0 -3 2.5" size="0.1 2" euler="0 1.5707963 0"/>
    <geom name="lamp" type="ellipsoid" pos="1 -1 2.6" size="0.3 0.3 0.15"/>
    <body name="crate" pos="3 -2 0.5"><freejoint/>
      <geom name="crate_box" type="box" size="0.3 0.3 0.3" mass="1"/></body>)";
}

inline std::string Mjcf(const std::string& worldbody, const std::string& asset = "") {
  return "<mujoco><compiler angle=\"radian\"/>" +
         (asset.empty() ? std::string() : "<asset>" + asset + "</asset>") + "<worldbody>" +
         worldbody + "</worldbody></mujoco>";
}

// A closed, thick-walled tube along x (inner radius 3 m, outer 3.5 m, length 40 m, centred on
// the origin) as one mesh of 4 * around * along + 4 * around triangles, on a floor plane at
// z = -2.5: a tunnel-sized scene. Faces point out of the solid.
inline std::string TunnelMjcf(int around = 48, int along = 24) {
  const double r_in = 3.0, r_out = 3.5, half_len = 20.0;
  std::ostringstream v, f;
  auto vid = [&](int ring, int k, bool outer) {
    return 2 * (ring * around + (k % around)) + (outer ? 1 : 0);
  };
  for (int i = 0; i <= along; ++i) {
    const double x = -half_len + 2 * half_len * i / along;
    for (int k = 0; k < around; ++k) {
      const double a = 2 * std::numbers::pi * k / around;
      v << x << ' ' << r_in * std::cos(a) << ' ' << r_in * std::sin(a) << ' ' << x << ' '
        << r_out * std::cos(a) << ' ' << r_out * std::sin(a) << ' ';
    }
  }
  auto tri = [&](int a, int b, int c) { f << a << ' ' << b << ' ' << c << ' '; };
  for (int i = 0; i < along; ++i) {
    for (int k = 0; k < around; ++k) {
      // Outer skin faces away from the axis, inner skin towards it.
      tri(vid(i, k, true), vid(i, k + 1, true), vid(i + 1, k + 1, true));
      tri(vid(i, k, true), vid(i + 1, k + 1, true), vid(i + 1, k, true));
      tri(vid(i, k, false), vid(i + 1, k + 1, false), vid(i, k + 1, false));
      tri(vid(i, k, false), vid(i + 1, k, false), vid(i + 1, k + 1, false));
    }
  }
  for (int k = 0; k < around; ++k) {  // end rings, facing -x and +x
    tri(vid(0, k, false), vid(0, k + 1, false), vid(0, k + 1, true));
    tri(vid(0, k, false), vid(0, k + 1, true), vid(0, k, true));
    tri(vid(along, k, false), vid(along, k + 1, true), vid(along, k + 1, false));
    tri(vid(along, k, false), vid(along, k, true), vid(along, k + 1, true));
  }
  return Mjcf(R"(<geom name="ground" type="plane" pos="0 0 -2.5" size="0 0 1"/>
                 <geom name="tunnel" type="mesh" mesh="tube"/>)",
              "<mesh name=\"tube\" vertex=\"" + v.str() + "\" face=\"" + f.str() + "\"/>");
}

}  // namespace dwa3d::sim::sensors::testing
