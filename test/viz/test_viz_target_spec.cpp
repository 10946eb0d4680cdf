// "--target-deg X,Y,R": degrees in, rad out, and a clear reason for every malformed input.

#include "viz/scenes/target_spec.hpp"

#include <gtest/gtest.h>

namespace forearm::viz {
namespace {

TEST(TargetSpec, ParsesDegreesIntoRad) {
  std::string error;
  const auto t = parse_target_deg("30,20,6", error);
  ASSERT_TRUE(t) << error;
  EXPECT_NEAR(t->centre_rad.x(), deg_to_rad(30), 1e-12);
  EXPECT_NEAR(t->centre_rad.y(), deg_to_rad(20), 1e-12);
  EXPECT_NEAR(t->radius_rad, deg_to_rad(6), 1e-12);
}

TEST(TargetSpec, AcceptsSpacesNegativesAndDecimals) {
  std::string error;
  const auto t = parse_target_deg(" -45.5, 72 ,1.8", error);
  ASSERT_TRUE(t) << error;
  EXPECT_NEAR(t->centre_rad.x(), deg_to_rad(-45.5), 1e-12);
  EXPECT_NEAR(t->radius_rad, deg_to_rad(1.8), 1e-12);
}

TEST(TargetSpec, RejectsMalformedInputWithTheReason) {
  for (const char* bad : {"", "abc", "30,20", "30,20,6,1", "30,,6", "30;20;6", "30,20,6x",
                          "nan,0,5", "inf,0,5", "1e999,0,5"}) {
    std::string error;
    EXPECT_FALSE(parse_target_deg(bad, error)) << bad;
    EXPECT_NE(error.find("expected X,Y,R"), std::string::npos) << bad << ": " << error;
  }
}

TEST(TargetSpec, RejectsValuesOutsideThePlot) {
  std::string error;
  EXPECT_FALSE(parse_target_deg("91,0,5", error));
  EXPECT_NE(error.find("outside"), std::string::npos) << error;
  EXPECT_FALSE(parse_target_deg("0,-90.5,5", error));
  EXPECT_FALSE(parse_target_deg("0,0,0", error));
  EXPECT_NE(error.find("radius"), std::string::npos) << error;
  EXPECT_FALSE(parse_target_deg("0,0,-2", error));
  EXPECT_TRUE(parse_target_deg("90,-90,90", error)) << error;
}

}  // namespace
}  // namespace forearm::viz
