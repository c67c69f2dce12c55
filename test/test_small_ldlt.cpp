// Small_ldlt against Eigen's pivoted LDLT: the same solutions of positive
// definite systems, and ill-posed ones refused.
#include <mlsurf/internal/small_ldlt.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <random>

using namespace mlsurf;

namespace {

// Σ w b bᵀ over random sites in the unit ball, b the quadric basis of u:
// the normal matrix of a degree-2 fit.
Eigen::Matrix<double, 10, 10> normal_matrix(int sites, bool flat, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix<double, 10, 10> M = Eigen::Matrix<double, 10, 10>::Zero();
  for (int q = 0; q < sites; ++q) {
    const double x = u(rng), y = u(rng), z = flat ? 0.0 : u(rng), w = 0.5 + 0.5 * u(rng);
    Eigen::Matrix<double, 10, 1> b;
    b << 1, x, y, z, x * x, y * y, z * z, x * y, x * z, y * z;
    M += w * b * b.transpose();
  }
  return M;
}

}  // namespace

TEST(SmallLdlt, SolvesLikeEigensPivotedLdlt) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const Eigen::Matrix<double, 10, 10> M = normal_matrix(40, false, seed);
    const Eigen::Matrix<double, 10, 3> b = Eigen::Matrix<double, 10, 3>::Random();
    internal::Small_ldlt<10> ldlt;
    ASSERT_TRUE(ldlt.factor(M, 1e-10)) << seed;
    const Eigen::Matrix<double, 10, 3> x = ldlt.solve(b);
    const Eigen::Matrix<double, 10, 3> expected = M.ldlt().solve(b);
    EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm()) << seed;
    EXPECT_LT((M * x - b).norm(), 1e-10 * b.norm()) << seed;
  }
}

TEST(SmallLdlt, RefusesSitesTooFlatForAQuadric) {
  // z = 0 for every site: the z, z², xz and yz terms vanish, M is singular.
  internal::Small_ldlt<10> ldlt;
  EXPECT_FALSE(ldlt.factor(normal_matrix(40, true, 3), 1e-10));
  // The same sites regularised by a prior λI are well posed.
  EXPECT_TRUE(ldlt.factor(normal_matrix(40, true, 3) + 0.1 * Eigen::Matrix<double, 10, 10>::Identity(), 1e-10));
}

TEST(SmallLdlt, RefusesIndefiniteAndNonFiniteMatrices) {
  internal::Small_ldlt<4> ldlt;
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M(2, 2) = -1;
  EXPECT_FALSE(ldlt.factor(M, 1e-10));
  M(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ldlt.factor(M, 1e-10));
  M(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ldlt.factor(M, 1e-10));
  EXPECT_TRUE(ldlt.factor(Eigen::Matrix4d::Identity(), 1e-10));
  EXPECT_EQ(ldlt.solve(Eigen::Vector4d(1, 2, 3, 4)), Eigen::Vector4d(1, 2, 3, 4));
}
