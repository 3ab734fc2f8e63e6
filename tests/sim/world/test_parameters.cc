// The simulator's parameter structs (their Serialize, param_info.h): each field visited once,
// under a name that carries the unit its ParamInfo states.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dwa3d/param_info.h"
#include "dwa3d/sim/render/render_config.h"
#include "dwa3d/sim/world/scenario.h"
#include "dwa3d/test/field_names.h"

namespace dwa3d::sim::world {
namespace {

template <class T>
void ExpectEachFieldOnceWithItsUnit(T value, std::size_t fields, const char* what) {
  test::FieldNames visitor;
  value.Serialize(&visitor);
  EXPECT_EQ(visitor.names.size(), fields) << what;
  EXPECT_EQ(visitor.fields.size(), visitor.names.size()) << what << ": a field visited twice";
  EXPECT_EQ(std::set<std::string>(visitor.names.begin(), visitor.names.end()).size(),
            visitor.names.size())
      << what << ": a name used twice";
  EXPECT_TRUE(visitor.wrong_units.empty())
      << what << ": " << ::testing::PrintToString(visitor.wrong_units);
}

TEST(SimParameters, EachFieldOnceUnderANameThatCarriesItsUnit) {
  ExpectEachFieldOnceWithItsUnit(Scenario{}, 4, "Scenario");
  ExpectEachFieldOnceWithItsUnit(Arena{}, 5, "Arena");
  ExpectEachFieldOnceWithItsUnit(StartPose{}, 3, "StartPose");
  ExpectEachFieldOnceWithItsUnit(Criteria{}, 5, "Criteria");
  ExpectEachFieldOnceWithItsUnit(sensors::Os0Config{}, 5, "Os0Config");
  ExpectEachFieldOnceWithItsUnit(sensors::LidarFaults{}, 5, "LidarFaults");
  ExpectEachFieldOnceWithItsUnit(sensors::DustVolume{}, 3, "DustVolume");
  ExpectEachFieldOnceWithItsUnit(sensors::TimeInterval{}, 2, "TimeInterval");
  ExpectEachFieldOnceWithItsUnit(sensors::ReducedRate{}, 3, "ReducedRate");
  ExpectEachFieldOnceWithItsUnit(sensors::RangefinderConfig{}, 6, "RangefinderConfig");
  ExpectEachFieldOnceWithItsUnit(sensors::LocalizationConfig{}, 6, "LocalizationConfig");
  ExpectEachFieldOnceWithItsUnit(sensors::LidarFrozen{}, 3, "LidarFrozen");
  ExpectEachFieldOnceWithItsUnit(sensors::PoseFault{}, 4, "PoseFault");
  ExpectEachFieldOnceWithItsUnit(sensors::OdometryZDrift{}, 3, "OdometryZDrift");
  ExpectEachFieldOnceWithItsUnit(sensors::PlannerOverrun{}, 3, "PlannerOverrun");
  ExpectEachFieldOnceWithItsUnit(vehicle::WindConfig{}, 1, "WindConfig");
  ExpectEachFieldOnceWithItsUnit(vehicle::DiscreteGust{}, 4, "DiscreteGust");
  ExpectEachFieldOnceWithItsUnit(vehicle::RandomGustConfig{}, 8, "RandomGustConfig");
  ExpectEachFieldOnceWithItsUnit(vehicle::WindRegion{}, 3, "WindRegion");
  ExpectEachFieldOnceWithItsUnit(VehicleOptions{}, 1, "VehicleOptions");
  ExpectEachFieldOnceWithItsUnit(NamedCamera{}, 4, "NamedCamera");
  ExpectEachFieldOnceWithItsUnit(ExpectedAvoidance{}, 2, "ExpectedAvoidance");
  ExpectEachFieldOnceWithItsUnit(render::OverlayToggles{}, 7, "OverlayToggles");
  ExpectEachFieldOnceWithItsUnit(render::SnapshotConfig{}, 10, "SnapshotConfig");
  ExpectEachFieldOnceWithItsUnit(render::VideoConfig{}, 5, "VideoConfig");
}

// The obstacles visit the keys of their type only: each type's fields once, with their units.
TEST(SimParameters, EachObstacleTypeVisitsItsOwnFields) {
  using T = ObstacleType;
  const std::vector<std::pair<T, std::size_t>> counts = {
      {T::kBox, 5},  {T::kCylinder, 6}, {T::kSphere, 4}, {T::kWall, 7}, {T::kRing, 7},
      {T::kPipe, 5}, {T::kSlope, 6},    {T::kRoom, 12},  {T::kMesh, 6}};
  for (const auto& [type, fields] : counts) {
    Obstacle o;
    o.type = type;
    ExpectEachFieldOnceWithItsUnit(o, fields, ToString(type));
  }
  Obstacle closed_room;
  closed_room.type = T::kRoom;
  closed_room.door = false;  // no door: none of its four keys
  ExpectEachFieldOnceWithItsUnit(closed_room, 8, "room without a door");
  for (const auto& [shape, fields] : std::vector<std::pair<T, std::size_t>>{
           {T::kBox, 10}, {T::kCylinder, 11}, {T::kSphere, 10}}) {
    MovingObstacle m;
    m.shape = shape;
    ExpectEachFieldOnceWithItsUnit(m, fields, ToString(shape));
  }
}

// A default-constructed struct is valid: the defaults lie in the ranges Serialize states.
TEST(SimParameters, DefaultsPassTheirOwnValidate) {
  EXPECT_TRUE(RangeReport(Scenario{}).ok());
  EXPECT_TRUE(RangeReport(Arena{}).ok());
  EXPECT_TRUE(RangeReport(StartPose{}).ok());
  EXPECT_TRUE(RangeReport(Criteria{}).ok());
  EXPECT_TRUE(RangeReport(VehicleOptions{}).ok());
  EXPECT_TRUE(RangeReport(NamedCamera{}).ok());
  EXPECT_TRUE(RangeReport(render::SnapshotConfig{}).ok());
  EXPECT_TRUE(RangeReport(render::VideoConfig{}).ok());
  for (ObstacleType type : EnumValues<ObstacleType>::kAll) {
    Obstacle o;
    o.type = type;
    EXPECT_TRUE(RangeReport(o).ok()) << ToString(type);
  }
  EXPECT_TRUE(sensors::Os0Config{}.Validate().ok());
  EXPECT_TRUE(sensors::RangefinderConfig{}.Validate().ok());
  EXPECT_TRUE(sensors::LocalizationConfig{}.Validate().ok());
  EXPECT_TRUE(sensors::LoopFaults{}.Validate().ok());
  EXPECT_TRUE(vehicle::WindConfig{}.Validate().ok());
}

}  // namespace
}  // namespace dwa3d::sim::world
