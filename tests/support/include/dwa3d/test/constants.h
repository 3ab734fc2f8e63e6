// Constants the test programs share: defined once, so that test sources can share a unity unit.
#pragma once

#include <limits>
#include <numbers>

namespace dwa3d::testing {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;  // radians per degree
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace dwa3d::testing
