// models/hexarotor_f550.xml: the paper's drone (mass, size), rotor layout, sensor mounts, and the
// numbers stated in the file's header comment.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::vehicle {
namespace {

const char* const kModel = DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml";

class ModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModelFile(kModel);
    data_ = MakeData(*model_);
    mj_forward(model_.get(), data_.get());
    body_ = mj_name2id(model_.get(), mjOBJ_BODY, "hexarotor");
    ASSERT_GE(body_, 0);
  }
  void TearDown() override { EXPECT_TRUE(TakeMujocoWarnings().empty()); }

  Eigen::Vector3d BodyPos() const {
    return Eigen::Vector3d(data_->xpos[3 * body_], data_->xpos[3 * body_ + 1],
                           data_->xpos[3 * body_ + 2]);
  }
  // Support function of the drone's collision geoms along unit direction d (world), relative
  // to the body origin: how far the drone reaches along d.
  double Reach(const Eigen::Vector3d& d) const {
    double reach = -INFINITY;
    for (int g = 0; g < model_->ngeom; ++g) {
      if (model_->geom_bodyid[g] != body_) continue;
      if (model_->geom_contype[g] == 0 && model_->geom_conaffinity[g] == 0) continue;
      Eigen::Matrix3d r;
      for (int k = 0; k < 9; ++k) r(k / 3, k % 3) = data_->geom_xmat[9 * g + k];
      const Eigen::Vector3d c(data_->geom_xpos[3 * g], data_->geom_xpos[3 * g + 1],
                              data_->geom_xpos[3 * g + 2]);
      const mjtNum* s = model_->geom_size + 3 * g;
      const double along_axis = std::abs(d.dot(r.col(2)));
      double extent = 0.0;
      switch (model_->geom_type[g]) {
        case mjGEOM_BOX:
          extent = std::abs(d.dot(r.col(0))) * s[0] + std::abs(d.dot(r.col(1))) * s[1] +
                   along_axis * s[2];
          break;
        case mjGEOM_CYLINDER:
          extent =
              along_axis * s[1] + s[0] * std::sqrt(std::max(0.0, 1.0 - along_axis * along_axis));
          break;
        case mjGEOM_CAPSULE:
          extent = along_axis * s[1] + s[0];
          break;
        case mjGEOM_SPHERE:
          extent = s[0];
          break;
        default:
          ADD_FAILURE() << "unexpected geom type in the drone";
      }
      reach = std::max(reach, d.dot(c - BodyPos()) + extent);
    }
    return reach;
  }

  ModelPtr model_;
  DataPtr data_;
  int body_ = -1;
};

TEST_F(ModelTest, MassAndInertiaAsStated) {
  EXPECT_NEAR(model_->body_subtreemass[body_], 3.65, 1e-9);  // paper
  const AirframeInfo a = AirframeFromModel(*model_, body_);
  // The numbers quoted in the model's header comment.
  EXPECT_NEAR(a.inertia_B_kgm2.x(), 0.0517, 0.0005);
  EXPECT_NEAR(a.inertia_B_kgm2.y(), 0.0544, 0.0005);
  EXPECT_NEAR(a.inertia_B_kgm2.z(), 0.0803, 0.0005);
  // Centre of mass on the body z axis (camera balanced by the battery), just above the arms.
  EXPECT_NEAR(model_->body_ipos[3 * body_], 0.0, 1e-6);
  EXPECT_NEAR(model_->body_ipos[3 * body_ + 1], 0.0, 1e-9);
  EXPECT_NEAR(model_->body_ipos[3 * body_ + 2], 0.0056, 0.0005);
  EXPECT_NEAR(model_->opt.timestep, 0.001, 1e-12);  // 1 kHz physics
}

TEST_F(ModelTest, SixRotorsAtSixtyDegreesMatchingTheNominalGeometry) {
  const RotorGeometry nominal = F550Geometry();
  for (int i = 0; i < kNumRotors; ++i) {
    const std::string name = "rotor_" + std::to_string(i + 1);
    const int site = mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
    ASSERT_GE(site, 0) << name;
    ASSERT_EQ(model_->site_bodyid[site], body_);
    const Eigen::Vector3d p(model_->site_pos[3 * site], model_->site_pos[3 * site + 1],
                            model_->site_pos[3 * site + 2]);
    EXPECT_NEAR((p - nominal[static_cast<size_t>(i)].p_B).norm(), 0.0, 1e-5) << name;
  }
}

TEST_F(ModelTest, CollisionGeometryCoversDiameterAndHeight) {
  double max_reach = 0.0;
  for (int k = 0; k < 360; ++k) {
    const double a = k * std::numbers::pi / 180.0;
    max_reach = std::max(max_reach, Reach(Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)));
  }
  EXPECT_NEAR(2.0 * max_reach, 0.80, 0.005);  // tip to tip
  const double top = Reach(Eigen::Vector3d::UnitZ());
  const double bottom = Reach(-Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(top + bottom, 0.30, 0.002);
  EXPECT_NEAR(top, 0.15, 0.002);
  // The OS0-32 is the highest part: its site is the top geom's centre.
  const int lidar = mj_name2id(model_.get(), mjOBJ_SITE, "lidar_os0");
  ASSERT_GE(lidar, 0);
  EXPECT_NEAR(model_->site_pos[3 * lidar + 2], 0.113, 1e-9);
}

TEST_F(ModelTest, SensorMountsPointTheStatedWays) {
  const int range = mj_name2id(model_.get(), mjOBJ_SITE, "rangefinder");
  ASSERT_GE(range, 0);
  EXPECT_EQ(model_->site_bodyid[range], body_);
  EXPECT_NEAR(data_->site_xmat[9 * range + 8], -1.0, 1e-9);  // site z axis points down
  const int cam = mj_name2id(model_.get(), mjOBJ_CAMERA, "fpv");
  ASSERT_GE(cam, 0);
  EXPECT_EQ(model_->cam_bodyid[cam], body_);
  // MuJoCo cameras look along their -z: that must be body +x (forward), with y up.
  const mjtNum* r = data_->cam_xmat + 9 * cam;
  EXPECT_NEAR(-r[2], 1.0, 1e-9);  // -(z axis).x
  EXPECT_NEAR(r[7], 1.0, 1e-9);   // (y axis).z
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
