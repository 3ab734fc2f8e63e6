// Command CSV: the piecewise-constant schedule and every rejection names file:line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "dwa3d/sim/vehicle/command_file.h"

namespace dwa3d::sim::vehicle {
namespace {

using ::testing::HasSubstr;

CommandSchedule Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseCommandCsv(in, "cmd.csv");
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CommandFile, PiecewiseConstantSchedule) {
  const CommandSchedule s = Parse("t,vx,vz,wz\r\n0,0.3,0,0\r\n\n2.5,0,0.2,0.1\r\n4,9,9,9\r\n");
  EXPECT_EQ(s.end_s, 4.0);
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_EQ(s.At(0.0).vx_mps, 0.3);
  EXPECT_EQ(s.At(2.4999).vx_mps, 0.3);
  EXPECT_EQ(s.At(2.5).vz_mps, 0.2);
  EXPECT_EQ(s.At(3.9).wz_radps, 0.1);
  EXPECT_EQ(s.At(10.0).wz_radps, 0.1);  // the last row's values are never flown
}

TEST(CommandFile, RejectionsNameFileLineAndReason) {
  EXPECT_THAT(ErrorOf(""), HasSubstr("cmd.csv:1: empty file"));
  EXPECT_THAT(ErrorOf("t,vx,vy,wz\n0,0,0,0\n1,0,0,0\n"),
              HasSubstr("cmd.csv:1: expected the header"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0\n1,0,0,0\n"), HasSubstr("cmd.csv:2: expected 4 values"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,nan,0,0\n"),
              HasSubstr("cmd.csv:3: vx is not finite"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,0,inf,0\n"),
              HasSubstr("cmd.csv:3: vz is not finite"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,0,0,x\n"),
              HasSubstr("cmd.csv:3: wz is not a number"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,0.3m,0,0\n"), HasSubstr("cmd.csv:3: vx is not a"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,,0,0\n"), HasSubstr("cmd.csv:3: vx is not a"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0.5,0,0,0\n1,0,0,0\n"), HasSubstr("cmd.csv:2: the first row"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n1,0,0,0\n1,0,0,0\n"), HasSubstr("cmd.csv:4: t must"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n"), HasSubstr("need at least two rows"));
  EXPECT_THAT(ErrorOf("t,vx,vz,wz\n0,0,0,0\n4000,0,0,0\n"), HasSubstr("cmd.csv:3: t beyond"));
  EXPECT_THROW(LoadCommandCsv("/nonexistent/cmd.csv"), InputError);
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
