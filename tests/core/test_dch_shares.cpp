// A histogram band's shares (normalize_bands) are its counts divided by its members: computed in
// float, they must equal the published double division rounded to float.
#include <gtest/gtest.h>

#include <cstdint>

#include "core/features/dch.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

TEST(DchShares, AreTheCountsDividedInDoubleAndRoundedToFloat) {
  const PointCloud tube = test::cylinder_y(0.03f, 0.1f, 300, 150);
  DchParams shares = dch_preset("schulz2017-grasp");
  shares.band_half_width_m = 0.006;  // more members per band, more distinct quotients
  DchParams counts = shares;
  counts.normalize_bands = false;
  const auto queries = queries_for_all_points(tube.size(), {0.3f});
  const DescriptorSet a = compute_dch(tube, queries, shares);
  const DescriptorSet b = compute_dch(tube, queries, counts);
  const int per_band = dch_bin_count(shares);
  std::size_t divided = 0;
  for (Eigen::Index q = 0; q < a.values.cols(); ++q)
    for (int band = 0; band < shares.band_count; ++band) {
      const float members = b.values.block(band * per_band, q, per_band, 1).sum();
      for (int bin = 0; bin < per_band; ++bin) {
        const double count = b.values(band * per_band + bin, q);
        const float expected = members > 0.0f ? static_cast<float>(count / members) : 0.0f;
        ASSERT_EQ(a.values(band * per_band + bin, q), expected)
            << "query " << q << " band " << band << " bin " << bin;
        divided += members > 0.0f;
      }
    }
  EXPECT_GT(divided, 100000u);
}

TEST(DchShares, FloatAndDoubleDivisionAgreeForEveryCountBelow2To24) {
  // Why the float division may stand in for the double one: double rounding of a quotient is
  // innocuous when 53 ≥ 2·24 + 2 bits. Every pair up to 3,000 members, and the top of the
  // exact range.
  for (std::uint32_t members = 1; members <= 3000; ++members)
    for (std::uint32_t count = 0; count <= members; ++count)
      ASSERT_EQ(static_cast<float>(count) / static_cast<float>(members),
                static_cast<float>(double(count) / members))
          << count << " / " << members;
  for (std::uint32_t members = (1u << 24) - 2000; members < (1u << 24); ++members)
    for (const std::uint32_t count : {1u, 3u, members / 3, members - 1})
      ASSERT_EQ(static_cast<float>(count) / static_cast<float>(members),
                static_cast<float>(double(count) / members))
          << count << " / " << members;
}

}  // namespace
}  // namespace graspd
