// NavParams bounds: CheckNavParams names every bad key; the filter refuses bad params, specs, models.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "swan/nav/navigation_filter.hpp"

namespace swan {
namespace {

bool Has(const std::vector<Violation>& v, const std::string& key) {
  for (const auto& x : v) {
    if (x.key == key) return true;
  }
  return false;
}

TEST(NavParams, DefaultsPass) {
  std::vector<Violation> out;
  CheckNavParams(NavParams{}, out);
  EXPECT_TRUE(out.empty());
}

TEST(NavParams, NegativeAndNonFiniteValuesAreReportedWithTheirKey) {
  NavParams p;
  p.model_accel_noise = -1.0;
  p.current_walk = std::numeric_limits<double>::quiet_NaN();
  p.gate_probability = 1.0;
  p.stale_time = std::numeric_limits<double>::infinity();
  p.initial_heading_sigma = -0.1;
  p.max_rejections = 0;
  p.max_fix_latency = -0.5;
  std::vector<Violation> out;
  CheckNavParams(p, out);
  EXPECT_EQ(out.size(), 7u);
  for (const char* key : {"navigation.model_accel_noise", "navigation.current_walk", "navigation.gate_probability",
                          "navigation.stale_time", "navigation.initial_heading_sigma_deg", "navigation.max_rejections",
                          "navigation.max_fix_latency"}) {
    EXPECT_TRUE(Has(out, key)) << key;
  }
  EXPECT_THROW(NavigationFilter{p}, ConfigError);
}

TEST(NavParams, TheRestBlendKeysAreBounded) {
  NavParams p;
  p.model_accel_noise_at_rest = -0.001;
  p.rest_speed = 0.0;  // divided by: must be positive
  std::vector<Violation> out;
  CheckNavParams(p, out);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_TRUE(Has(out, "navigation.model_accel_noise_at_rest"));
  EXPECT_TRUE(Has(out, "navigation.rest_speed"));
  p.model_accel_noise_at_rest = 0.0;  // 0 is the off switch, allowed
  p.rest_speed = 0.2;
  out.clear();
  CheckNavParams(p, out);
  EXPECT_TRUE(out.empty());
}

TEST(NavParams, BadSpecOrModelIsRefused) {
  NavSensorSpec s;
  s.dvl_sigma = 0.0;
  EXPECT_THROW((NavigationFilter{NavParams{}, s}), std::invalid_argument);
  NavVehicleModel m;
  m.drag[1] = -3.0;
  EXPECT_THROW((NavigationFilter{NavParams{}, NavSensorSpec{}, m}), std::invalid_argument);
}

}  // namespace
}  // namespace swan
