// Weight functions: values, compact support, derivative, parsing.
#include <mlsurf/error.h>
#include <mlsurf/weights.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mlsurf;

TEST(Weights, WendlandFormula) {
  Weight_function w;
  double value, g;
  w.evaluate(0.0, 2.0, value, g);
  EXPECT_DOUBLE_EQ(value, 1.0);
  w.evaluate(1.0, 2.0, value, g);  // r = 1, h = 2: (1/2)^4 (3)
  EXPECT_DOUBLE_EQ(value, 0.1875);
  w.evaluate(3.999999, 2.0, value, g);
  EXPECT_NEAR(value, 0.0, 1e-12);
}

TEST(Weights, GradientFactorMatchesFiniteDifferences) {
  for (auto kind : {Weight_function::Kind::wendland, Weight_function::Kind::gaussian,
                    Weight_function::Kind::inverse_distance}) {
    Weight_function w;
    w.kind = kind;
    const double h = 0.7;
    for (double r : {0.1, 0.3, 0.55}) {
      double value, g, plus, minus, unused;
      w.evaluate(r * r, h, value, g);
      const double e = 1e-6;
      w.evaluate((r + e) * (r + e), h, plus, unused);
      w.evaluate((r - e) * (r - e), h, minus, unused);
      // ∇ₓw = g (x − c), so dw/dr = g r.
      EXPECT_NEAR((plus - minus) / (2 * e), g * r, 1e-5 * std::max(1.0, std::abs(g * r)))
          << Weight_function::name(kind) << " r=" << r;
    }
  }
}

TEST(Weights, GaussianReachesZeroAtItsCutoff) {
  Weight_function w;
  w.kind = Weight_function::Kind::gaussian;
  double value, g;
  const double cut = Weight_function::gaussian_cutoff;
  w.evaluate(cut * cut * (1 - 1e-12), 1.0, value, g);
  EXPECT_NEAR(value, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.support_factor(), cut);
}

TEST(Weights, ParsingAndValidation) {
  EXPECT_EQ(Weight_function::parse("gaussian"), Weight_function::Kind::gaussian);
  EXPECT_THROW(Weight_function::parse("cubic"), Error);
  Weight_function w;
  w.kind = Weight_function::Kind::inverse_distance;
  w.power = 0;
  EXPECT_THROW(w.validate(), Error);
}

TEST(RelativeLength, UnitsAndErrors) {
  EXPECT_DOUBLE_EQ(Relative_length::parse("4").resolve(0.5, 10), 2.0);
  EXPECT_DOUBLE_EQ(Relative_length::parse("4s").resolve(0.5, 10), 2.0);
  EXPECT_DOUBLE_EQ(Relative_length::parse("0.1d").resolve(0.5, 10), 1.0);
  EXPECT_DOUBLE_EQ(Relative_length::parse("3a").resolve(0.5, 10), 3.0);
  for (const char* bad : {"", "x", "-1", "0", "2q", "1e999", "nan"}) EXPECT_THROW(Relative_length::parse(bad), Error) << bad;
}
