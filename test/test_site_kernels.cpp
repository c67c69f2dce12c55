// The vectorised site kernels against plain loops: which sites are nearest
// (the far field reads its k nearest input points off the sites in support).
#include "../src/core/support_sites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace mlsurf;
using internal::Support_sites;

namespace {

// `count` sites with squared distances drawn from `levels` distinct values (few
// levels: many ties), every third one an offset constraint (d ≠ 0).
Support_sites random_sites(std::size_t count, int levels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, levels - 1);
  Support_sites s;
  s.reserve_for(count);
  s.count = count;
  for (std::size_t q = 0; q < count; ++q) {
    s.r2[q] = 0.25 * level(rng);
    s.d[q] = q % 3 == 1 ? 0.01 : 0.0;
  }
  s.pad();
  return s;
}

// The k nearest by a stable sort: an earlier site first among equals.
std::vector<std::size_t> brute_force_nearest(const Support_sites& s, bool zero_only, std::size_t k) {
  std::vector<std::size_t> order;
  for (std::size_t q = 0; q < s.count; ++q)
    if (!zero_only || s.d[q] == 0) order.push_back(q);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.r2[a] < s.r2[b]; });
  order.resize(std::min(order.size(), k));
  return order;
}

}  // namespace

TEST(SiteKernels, NearestSitesAgreeWithASortIncludingTies) {
  for (std::size_t count : {0, 1, 5, 8, 9, 17, 64, 301})
    for (int levels : {1, 3, 1000})
      for (bool zero_only : {false, true})
        for (std::size_t k : {1, 4, 9}) {
          const Support_sites s = random_sites(count, levels, unsigned(count * 7 + levels));
          std::size_t at[9];
          double r2[9];
          const std::size_t found = internal::nearest_sites(s, zero_only, k, at, r2);
          const std::vector<std::size_t> expected = brute_force_nearest(s, zero_only, k);
          ASSERT_EQ(found, expected.size()) << count << " sites, " << levels << " levels, k " << k;
          for (std::size_t j = 0; j < found; ++j) {
            EXPECT_EQ(at[j], expected[j]) << count << " sites, " << levels << " levels, k " << k << ", rank " << j;
            EXPECT_EQ(r2[j], s.r2[expected[j]]);
          }
        }
}

TEST(SiteKernels, NearestSitesNeverReturnThePadding) {
  Support_sites s = random_sites(3, 1000, 5);
  for (std::size_t q = s.count; q < s.padded(); ++q) s.r2[q] = -1;  // nearer than any real site
  std::size_t at[9];
  double r2[9];
  ASSERT_EQ(internal::nearest_sites(s, false, 9, at, r2), 3u);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(at[j], 3u);
}

TEST(SiteKernels, NearestSitesBelowABoundAreTheNearestBelowIt) {
  for (std::size_t count : {9, 64, 301})
    for (std::size_t k : {1, 9}) {
      const Support_sites s = random_sites(count, 1000, unsigned(count + k));
      std::size_t all_at[9], at[9];
      double all_r2[9], r2[9];
      const std::size_t all = internal::nearest_sites(s, true, k, all_at, all_r2);
      ASSERT_GT(all, 0u);
      for (std::size_t cut = 0; cut < all; ++cut) {  // below the cut-th: exactly the nearer ones (ties!)
        const std::size_t found = internal::nearest_sites(s, true, k, at, r2, all_r2[cut]);
        ASSERT_EQ(found, std::size_t(std::lower_bound(all_r2, all_r2 + all, all_r2[cut]) - all_r2))
            << count << " sites, k " << k;
        for (std::size_t j = 0; j < found; ++j) EXPECT_EQ(at[j], all_at[j]);
      }
      // A bound beyond the k-th changes nothing.
      ASSERT_EQ(internal::nearest_sites(s, true, k, at, r2, all_r2[all - 1] * 1.01), all);
      for (std::size_t j = 0; j < all; ++j) EXPECT_EQ(at[j], all_at[j]);
    }
}
