// atan2_nonneg against std::atan2 over the whole half plane y >= 0.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/fast_math.h"

namespace graspd {
namespace {

TEST(FastMath, Atan2NonNegativeIsWithinAFewUlpOfTheLibrary) {
  double worst = 0.0;
  for (int i = 0; i <= 2000; ++i)
    for (int j = 0; j <= 200; ++j) {
      const float angle = static_cast<float>(M_PI * i / 2000.0);
      const float scale = std::ldexp(1.0f, j / 10 - 10);
      const float y = scale * std::sin(angle), x = scale * std::cos(angle);
      if (y < 0.0f) continue;
      const double error = std::fabs(double(atan2_nonneg(y, x)) - std::atan2(double(y), double(x)));
      worst = std::max(worst, error);
    }
  EXPECT_LT(worst, 5e-7);  // ≈ 2 ulp at π
}

TEST(FastMath, Atan2NonNegativeEdgeCases) {
  EXPECT_EQ(atan2_nonneg(0.0f, 1.0f), 0.0f);
  EXPECT_NEAR(atan2_nonneg(0.0f, -1.0f), M_PI, 1e-7);
  EXPECT_NEAR(atan2_nonneg(1.0f, 0.0f), M_PI / 2, 1e-7);
  EXPECT_EQ(atan2_nonneg(0.0f, 0.0f), 0.0f);
  EXPECT_NEAR(atan2_nonneg(1.0f, 1.0f), M_PI / 4, 1e-7);
}

}  // namespace
}  // namespace graspd
