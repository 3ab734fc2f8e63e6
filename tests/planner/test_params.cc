// Dwa3dParams::Validate: every hard error and every warning; Serialize, the one list of fields.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "dwa3d/local/dwa3d_params.h"
#include "dwa3d/test/constants.h"
#include "dwa3d/test/field_names.h"

namespace dwa3d {
namespace {

using ::testing::HasSubstr;

bool HasError(const ValidationReport& r, const std::string& field) {
  for (const Problem& e : r.errors)
    if (e.key == field) return true;
  return false;
}

bool HasWarning(const ValidationReport& r, const std::string& inequality) {
  for (const auto& w : r.warnings)
    if (w.find(inequality) != std::string::npos) return true;
  return false;
}

TEST(Dwa3dParams, TableDefaults) {
  const Dwa3dParams p;
  EXPECT_DOUBLE_EQ(p.alpha, 0.3);
  EXPECT_DOUBLE_EQ(p.beta, 0.6);
  EXPECT_DOUBLE_EQ(p.gamma, 0.1);
  EXPECT_DOUBLE_EQ(p.control_period_s, 0.1);
  EXPECT_DOUBLE_EQ(p.prediction_dt_s, 1.0);
  EXPECT_DOUBLE_EQ(p.window_horizon_s, 0.1);
  EXPECT_DOUBLE_EQ(p.k_psi, 0.2);
  EXPECT_DOUBLE_EQ(p.k_z, 0.8);
  EXPECT_DOUBLE_EQ(p.r_search_m, 1.5);
  EXPECT_DOUBLE_EQ(p.lambda_psi, 0.5);
  EXPECT_DOUBLE_EQ(p.lambda_theta, 0.75);
  EXPECT_NEAR(p.psi_max_beam_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(p.theta_max_beam_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(p.delta_psi_rad, std::numbers::pi / 18, 1e-15);
  EXPECT_DOUBLE_EQ(p.v_step_x_mps, 0.05);
  EXPECT_DOUBLE_EQ(p.v_step_z_mps, 0.05);
  EXPECT_NEAR(p.w_step_z_radps, 2.5 * std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(p.v_max_x_mps, 0.3);
  EXPECT_DOUBLE_EQ(p.v_max_z_mps, 0.3);
  EXPECT_NEAR(p.w_max_z_radps, std::numbers::pi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(p.a_max_x_mps2, 1.0);
  EXPECT_DOUBLE_EQ(p.a_max_z_mps2, 1.0);
  EXPECT_NEAR(p.w_acc_max_z_radps2, 100 * std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(p.r_drone_m, 0.4);
  EXPECT_DOUBLE_EQ(p.h_drone_m, 0.3);
  EXPECT_TRUE(p.unknown_is_obstacle);
  const auto r = Validate(p);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(Dwa3dParams, Presets) {
  EXPECT_DOUBLE_EQ(Dwa3dParams::Vertical().k_psi, 0.8);
  EXPECT_DOUBLE_EQ(Dwa3dParams::Vertical().k_z, 0.2);
  EXPECT_DOUBLE_EQ(Dwa3dParams::Lateral().k_psi, 0.2);
  const auto r = Validate(Dwa3dParams::Vertical());
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty());
}

struct BadCase {
  const char* field;
  void (*mutate)(Dwa3dParams&);
};

class HardErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(HardErrors, NamedInTheReport) {
  Dwa3dParams p;
  GetParam().mutate(p);
  const ValidationReport r = Validate(p);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(HasError(r, GetParam().field))
      << GetParam().field << " not among: " << r.Summary("errors");
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using dwa3d::testing::kInf;

INSTANTIATE_TEST_SUITE_P(
    Validate, HardErrors,
    ::testing::Values(
        BadCase{"alpha", [](Dwa3dParams& p) { p.alpha = kNaN; }},
        BadCase{"r_search_m", [](Dwa3dParams& p) { p.r_search_m = kInf; }},
        BadCase{"alpha", [](Dwa3dParams& p) { p.alpha = -0.1, p.beta = 1.0; }},
        BadCase{"beta", [](Dwa3dParams& p) { p.beta = 1.2, p.alpha = -0.3; }},
        BadCase{"gamma", [](Dwa3dParams& p) { p.gamma = 1.5; }},
        BadCase{"alpha+beta+gamma", [](Dwa3dParams& p) { p.gamma = 0.2; }},
        BadCase{"k_psi", [](Dwa3dParams& p) { p.k_psi = -0.2, p.k_z = 1.2; }},
        BadCase{"k_z", [](Dwa3dParams& p) { p.k_z = 1.2, p.k_psi = -0.2; }},
        BadCase{"k_psi+k_z", [](Dwa3dParams& p) { p.k_z = 0.7; }},
        BadCase{"lambda_psi", [](Dwa3dParams& p) { p.lambda_psi = 1.1; }},
        BadCase{"lambda_theta", [](Dwa3dParams& p) { p.lambda_theta = -0.1; }},
        BadCase{"control_period_s", [](Dwa3dParams& p) { p.control_period_s = 0.0; }},
        BadCase{"prediction_dt_s", [](Dwa3dParams& p) { p.prediction_dt_s = 0.1; }},
        BadCase{"window_horizon_s", [](Dwa3dParams& p) { p.window_horizon_s = -1.0; }},
        BadCase{"r_search_m", [](Dwa3dParams& p) { p.r_search_m = 0.4; }},
        BadCase{"r_drone_m", [](Dwa3dParams& p) { p.r_drone_m = 0.0; }},
        BadCase{"h_drone_m", [](Dwa3dParams& p) { p.h_drone_m = -0.3; }},
        BadCase{"psi_max_beam_rad", [](Dwa3dParams& p) { p.psi_max_beam_rad = 4.0; }},
        BadCase{"theta_max_beam_rad", [](Dwa3dParams& p) { p.theta_max_beam_rad = -0.1; }},
        BadCase{"delta_psi_rad", [](Dwa3dParams& p) { p.delta_psi_rad = 0.0; }},
        BadCase{"delta_theta_rad", [](Dwa3dParams& p) { p.delta_theta_rad = -0.1; }},
        BadCase{"v_step_x_mps", [](Dwa3dParams& p) { p.v_step_x_mps = 0.0; }},
        BadCase{"v_step_z_mps", [](Dwa3dParams& p) { p.v_step_z_mps = 0.0; }},
        BadCase{"w_step_z_radps", [](Dwa3dParams& p) { p.w_step_z_radps = 0.0; }},
        BadCase{"v_max_x_mps", [](Dwa3dParams& p) { p.v_max_x_mps = 0.0; }},
        BadCase{"v_max_z_mps", [](Dwa3dParams& p) { p.v_max_z_mps = -1.0; }},
        BadCase{"w_max_z_radps", [](Dwa3dParams& p) { p.w_max_z_radps = 0.0; }},
        BadCase{"a_max_x_mps2", [](Dwa3dParams& p) { p.a_max_x_mps2 = 0.0; }},
        BadCase{"a_max_z_mps2", [](Dwa3dParams& p) { p.a_max_z_mps2 = 0.0; }},
        BadCase{"w_acc_max_z_radps2", [](Dwa3dParams& p) { p.w_acc_max_z_radps2 = 0.0; }}));

TEST(Dwa3dParams, WeightSumToleranceIs1e6) {
  Dwa3dParams p;
  p.gamma += 5e-7;
  EXPECT_TRUE(Validate(p).ok());
  p.gamma += 1e-6;
  EXPECT_FALSE(Validate(p).ok());
}

TEST(Dwa3dParams, WarningBetaGreaterThanAlpha) {
  Dwa3dParams p;
  p.alpha = 0.5, p.beta = 0.4;
  const auto r = Validate(p);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(HasWarning(r, "beta > alpha"));
}

TEST(Dwa3dParams, WarningBetaLambdaPsi) {
  Dwa3dParams p;
  p.lambda_psi = 0.05;  // 0.6 * 0.05 = 0.03 < 0.3 * (pi/4) * 1 / pi = 0.075
  const auto r = Validate(p);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(HasWarning(r, "beta*lambda_psi > alpha*w_max_z_radps*prediction_dt/pi"));
}

TEST(Dwa3dParams, WarningBetaGreaterThanGamma) {
  Dwa3dParams p;
  p.alpha = 0.3, p.beta = 0.3, p.gamma = 0.4;
  const auto r = Validate(p);
  EXPECT_TRUE(HasWarning(r, "beta > gamma"));
}

TEST(Dwa3dParams, WarningAlphaMaxKGreaterThanGamma) {
  Dwa3dParams p;
  p.alpha = 0.2, p.beta = 0.6, p.gamma = 0.2;  // 0.2 * 0.8 = 0.16 < 0.2
  const auto r = Validate(p);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(HasWarning(r, "alpha*max(k_z, k_psi) > gamma"));
  EXPECT_FALSE(HasWarning(r, "beta > gamma"));
}

TEST(Dwa3dParams, WarningLateralReach) {
  Dwa3dParams p;
  p.r_search_m = 0.7;  // 0.7 * 0.5 = 0.35 < 0.4
  const auto r = Validate(p);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(HasWarning(r, "r_search*(1 - lambda_psi) > r_drone"));
  EXPECT_TRUE(HasWarning(r, "r_search*(1 - lambda_theta) > h_drone"));  // 0.175 < 0.3
}

TEST(Dwa3dParams, WarningVerticalReachAlone) {
  Dwa3dParams p;
  p.r_search_m = 1.0;  // 1.0 * 0.5 = 0.5 > 0.4, but 1.0 * 0.25 = 0.25 < 0.3
  const auto r = Validate(p);
  EXPECT_FALSE(HasWarning(r, "r_search*(1 - lambda_psi) > r_drone"));
  EXPECT_TRUE(HasWarning(r, "r_search*(1 - lambda_theta) > h_drone"));
  EXPECT_THAT(r.warnings.front(), HasSubstr("0.25"));
}

}  // namespace

// Serialize (param_info.h) is the one list of fields: each once, under one name, and each name
// carries the unit its ParamInfo states.
TEST(Dwa3dParams, SerializeVisitsEveryFieldOnceWithItsUnitInItsName) {
  test::FieldNames visitor;
  Dwa3dParams p;
  p.Serialize(&visitor);
  EXPECT_EQ(visitor.names.size(), 35u);
  EXPECT_EQ(visitor.fields.size(), visitor.names.size()) << "a field visited twice";
  EXPECT_EQ(std::set<std::string>(visitor.names.begin(), visitor.names.end()).size(),
            visitor.names.size());
  EXPECT_TRUE(visitor.wrong_units.empty()) << ::testing::PrintToString(visitor.wrong_units);
  // The fields are the struct's own, laid out within it.
  for (const void* f : visitor.fields) {
    EXPECT_GE(static_cast<const char*>(f), reinterpret_cast<const char*>(&p));
    EXPECT_LT(static_cast<const char*>(f), reinterpret_cast<const char*>(&p) + sizeof p);
  }
}

// The generated reference lists every key with its default.
TEST(Dwa3dParams, MarkdownReferenceHasARowPerField) {
  Dwa3dParams p;
  MarkdownRows rows;
  p.Serialize(&rows);
  EXPECT_EQ(std::count(rows.rows.begin(), rows.rows.end(), '\n'), 35);
  EXPECT_NE(rows.rows.find("| `v_max_x_mps` | m/s | 0.3 | > 0; at most 100 (a planner limit) |"),
            std::string::npos)
      << rows.rows;
  EXPECT_NE(rows.rows.find("| `cast_backend` |  | dense | dense, octomap |"), std::string::npos);
}

}  // namespace dwa3d
