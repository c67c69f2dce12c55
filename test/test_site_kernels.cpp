// The vectorised site kernels against plain loops, in every instruction set
// this build holds and this CPU runs: which sites are in support and which
// nearest (the far field reads its k nearest input points off the sites in
// support), their weights and moments.
#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/site_kernel_table.h>
#include <mlsurf/internal/support_sites.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
  for (const internal::Site_kernel_table* kernels : internal::runnable_site_kernels())
  for (std::size_t count : {0, 1, 5, 8, 9, 17, 64, 301})
    for (int levels : {1, 3, 1000})
      for (bool zero_only : {false, true})
        for (std::size_t k : {1, 4, 9}) {
          const Support_sites s = random_sites(count, levels, unsigned(count * 7 + levels));
          std::size_t at[9];
          double r2[9];
          const std::size_t found = kernels->nearest_sites(s, zero_only, k, at, r2, HUGE_VAL);
          const std::vector<std::size_t> expected = brute_force_nearest(s, zero_only, k);
          ASSERT_EQ(found, expected.size())
              << kernels->instruction_set << ": " << count << " sites, " << levels << " levels, k " << k;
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

namespace {

// `count` candidates scattered in a box of side 2 about the origin, with radii
// and supports of their own (every third one outside any support).
internal::Candidate_sites random_candidates(std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-1, 1), radius(0.3, 1.2);
  internal::Candidate_sites candidates;
  candidates.count = count;
  for (std::vector<double>* a : {&candidates.x, &candidates.y, &candidates.z, &candidates.support2, &candidates.d,
                                 &candidates.h, &candidates.inv_h, &candidates.nx, &candidates.ny, &candidates.nz})
    a->resize(candidates.padded());
  const double n = std::sqrt(3.0);
  for (std::size_t q = 0; q < count; ++q) {
    candidates.x[q] = coordinate(rng), candidates.y[q] = coordinate(rng), candidates.z[q] = coordinate(rng);
    candidates.d[q] = coordinate(rng);
    candidates.nx[q] = 1 / n, candidates.ny[q] = -1 / n, candidates.nz[q] = 1 / n;
    const double h = radius(rng);
    candidates.h[q] = h, candidates.inv_h[q] = 1 / h;
    candidates.support2[q] = q % 3 == 2 ? 0 : h * h;
  }
  candidates.pad();
  return candidates;
}

}  // namespace

TEST(SiteKernels, EveryInstructionSetAgreesWithPlainLoops) {
  const std::vector<const internal::Site_kernel_table*> tables = internal::runnable_site_kernels();
  ASSERT_FALSE(tables.empty());
  EXPECT_EQ(std::string(tables.front()->instruction_set), "baseline");
  EXPECT_EQ(&internal::site_kernels(), tables.back());  // the widest is used
  const double x[3] = {0.1, -0.2, 0.05}, inv_s = 1 / 0.9;
  for (const internal::Site_kernel_table* kernels : tables)
    for (std::size_t count : {0, 1, 7, 8, 13, 100})
      for (bool normals : {false, true}) {
        SCOPED_TRACE(std::string(kernels->instruction_set) + ", " + std::to_string(count) + " candidates" +
                     (normals ? ", normals" : ""));
        const internal::Candidate_sites candidates = random_candidates(count, unsigned(count + normals));
        Support_sites sites;
        sites.reserve_for(candidates.padded());
        std::vector<double> h(candidates.padded() + internal::site_block);
        kernels->select_in_support(candidates, x, inv_s, normals, false, sites, h.data());
        // Those in support, in order, with their fields.
        std::size_t expected = 0;
        for (std::size_t q = 0; q < count; ++q) {
          const double dx = candidates.x[q] - x[0], dy = candidates.y[q] - x[1], dz = candidates.z[q] - x[2];
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (!(r2 < candidates.support2[q])) continue;
          ASSERT_LT(expected, sites.count);
          EXPECT_EQ(sites.candidate[expected], double(q));
          EXPECT_DOUBLE_EQ(sites.u[0][expected], dx * inv_s);
          EXPECT_DOUBLE_EQ(sites.r2[expected], r2);
          EXPECT_EQ(h[expected], candidates.h[q]);
          const double d = normals ? -(dx * candidates.nx[q] + dy * candidates.ny[q] + dz * candidates.nz[q])
                                   : candidates.d[q];
          EXPECT_NEAR(sites.d[expected], d, 1e-15);
          ++expected;
        }
        ASSERT_EQ(sites.count, expected);
        // Weights, then the moments of a degree-2 fit and their right-hand side.
        std::vector<double> inv_h(sites.count);
        for (std::size_t q = 0; q < sites.count; ++q) inv_h[q] = 1 / h[q];
        kernels->wendland_weights(sites.r2.data(), inv_h.data(), sites.count, sites.w.data(), sites.g.data());
        for (std::size_t q = 0; q < sites.count; ++q) {
          const double t = std::sqrt(sites.r2[q]) / h[q];
          EXPECT_NEAR(sites.w[q], std::pow(1 - t, 4) * (4 * t + 1), 1e-14);
          EXPECT_NEAR(sites.g[q], -20 * std::pow(1 - t, 3) / (h[q] * h[q]), 1e-12);
        }
        sites.pad();
        double moments[internal::moment_slots], rhs[10];
        kernels->accumulate_moments(sites, 2, moments, rhs);
        double total = 0;
        for (std::size_t q = 0; q < sites.count; ++q) total += sites.w[q];
        EXPECT_NEAR(kernels->weight_sum(sites), total, 1e-12);
        for (int a = 0; a <= 4; ++a)
          for (int b = 0; a + b <= 4; ++b)
            for (int c = 0; a + b + c <= 4; ++c) {
              double sum = 0;
              for (std::size_t q = 0; q < sites.count; ++q)
                sum += sites.w[q] * std::pow(sites.u[0][q], a) * std::pow(sites.u[1][q], b) * std::pow(sites.u[2][q], c);
              EXPECT_NEAR(moments[internal::monomial_index(a, b, c)], sum, 1e-12) << a << b << c;
            }
        double z_rhs = 0;
        for (std::size_t q = 0; q < sites.count; ++q) z_rhs += sites.w[q] * sites.d[q] * sites.u[2][q];
        EXPECT_NEAR(rhs[3], z_rhs, 1e-12);
        // A cluster's part: the candidates within reach of a centre.
        internal::Candidate_sites part;
        for (std::vector<double>* a : {&part.x, &part.y, &part.z, &part.support2, &part.d, &part.h, &part.inv_h,
                                       &part.nx, &part.ny, &part.nz})
          a->resize(candidates.padded() + internal::site_block);
        kernels->select_candidates(candidates, x, 0.5, part);
        std::size_t within = 0;
        for (std::size_t q = 0; q < count; ++q) {
          const double dx = candidates.x[q] - x[0], dy = candidates.y[q] - x[1], dz = candidates.z[q] - x[2];
          if (!(dx * dx + dy * dy + dz * dz < 0.5)) continue;
          ASSERT_LT(within, part.count);
          EXPECT_EQ(part.x[within], candidates.x[q]);
          EXPECT_EQ(part.h[within], candidates.h[q]);
          ++within;
        }
        EXPECT_EQ(part.count, within);
      }
}
