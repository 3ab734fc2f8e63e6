#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dwa3d/sim/mujoco_handle.h"

namespace dwa3d::sim {
namespace {

constexpr const char* kBallXml = R"(
<mujoco>
  <worldbody>
    <body name="ball" pos="0 0 1">
      <freejoint/>
      <geom type="sphere" size="0.1" mass="1"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(MujocoHandle, LoadsInlineModelAndSteps) {
  ModelPtr model = LoadModelString(kBallXml, "ball.xml");
  DataPtr data = MakeData(*model);
  for (int i = 0; i < 100; ++i) mj_step(model.get(), data.get());
  EXPECT_LT(data->qpos[2], 1.0);  // it falls
  EXPECT_TRUE(ActiveWarnings(*data).empty());
  EXPECT_TRUE(TakeMujocoWarnings().empty());
}

TEST(MujocoHandle, BadXmlThrowsWithTheFileName) {
  try {
    LoadModelString("<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>", "bad.xml");
    FAIL() << "expected MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos) << e.what();
  }
}

TEST(MujocoHandle, MissingFileThrows) {
  EXPECT_THROW(LoadModelFile("/nonexistent/model.xml"), MujocoError);
}

TEST(MujocoHandle, MjuErrorThrowsInsteadOfWaitingForStdin) {
  InstallMujocoHandlers();
  EXPECT_THROW(mju_error("deliberate"), MujocoError);
}

TEST(MujocoHandle, NanStateIsReportedNotSilentlyReset) {
  ModelPtr model = LoadModelString(kBallXml, "ball.xml");
  DataPtr data = MakeData(*model);
  data->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  mj_step(model.get(), data.get());
  const auto active = ActiveWarnings(*data);
  ASSERT_FALSE(active.empty());
  EXPECT_EQ(active.front(), "mjWARN_BADQVEL");
  EXPECT_FALSE(TakeMujocoWarnings().empty());
}

}  // namespace
}  // namespace dwa3d::sim
