// The default method follows the data: constraint MLS on exact samples,
// APSS with a radius of at least 7σ on noisy ones, which then come out as
// one closed surface of the right genus near the true one.
#include <mlsurf/io.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;
using Method = Mls_options::Method;

namespace {

Point_cloud torus_sample(double noise, std::size_t count = 40000) {
  Sample_options o;
  o.count = count;
  o.noise = noise;
  return sample_shape(*make_torus(), o);
}

}  // namespace

TEST(AutomaticMethod, ExactSamplesGetConstraintMlsUnchanged) {
  const Point_cloud cloud = torus_sample(0);
  const Mls_implicit_function_3 automatic(cloud);
  EXPECT_EQ(automatic.options().method, Method::constraint);
  EXPECT_FALSE(automatic.noise().is_noise()) << "growth " << automatic.noise().growth();
  Mls_options constraint;
  constraint.method = Method::constraint;
  const Mls_implicit_function_3 explicit_constraint(cloud, constraint);
  EXPECT_EQ(automatic.radius(), explicit_constraint.radius()) << "no noise, no larger radius";
  for (const Point& x : {Point(1.4, 0, 0), Point(0.3, 0.9, 0.1), Point(0, 0, 0)})
    EXPECT_EQ(automatic(x), explicit_constraint(x)) << "the same function, bit for bit";
}

TEST(AutomaticMethod, NoisySamplesGetApssWithARadiusThatAveragesTheNoise) {
  const auto torus = make_torus();
  const Point_cloud noisy = torus_sample(0.005);  // σ = 0.5% of the diagonal, about 1.6 spacings
  const Mls_implicit_function_3 f(noisy);
  EXPECT_EQ(f.options().method, Method::apss);
  ASSERT_TRUE(f.noise().is_noise());
  const double diagonal = std::sqrt(2.8 * 2.8 * 2 + 0.8 * 0.8);
  EXPECT_NEAR(f.noise().sigma / (0.005 * diagonal), 1.0, 0.2);
  EXPECT_GE(f.radius(), 7 * f.noise().sigma * (1 - 1e-12));
  EXPECT_GT(f.radius(), 6 * f.mean_spacing()) << "the noise sets the radius here";

  const Reconstruction automatic = reconstruct_surface(noisy);
  EXPECT_TRUE(automatic.report.automatic_method);
  EXPECT_EQ(automatic.report.method, "apss");
  EXPECT_GT(automatic.report.noise, 0);
  EXPECT_TRUE(automatic.report.topology.watertight()) << automatic.report.topology.summary();
  EXPECT_EQ(automatic.report.topology.components, 1u);
  EXPECT_EQ(automatic.report.topology.genus(), 1) << automatic.report.topology.summary();

  // What the automatic choice is for: constraint MLS at its clean-data
  // radius fits the noise, grows handles and lies farther from the torus.
  Reconstruction_options plain;
  plain.mls.method = Method::constraint;
  plain.mls.noise_radius = 0;
  plain.wider_radii.clear();  // at that radius alone: wider ones close the handles too
  const Reconstruction constraint = reconstruct_surface(noisy, plain);
  EXPECT_GT(constraint.report.topology.genus(), 1) << constraint.report.topology.summary();
  EXPECT_LT(test::mean_error(automatic.mesh, *torus), test::mean_error(constraint.mesh, *torus));
  EXPECT_LT(test::mean_error(automatic.mesh, *torus), 0.2 * 0.005 * diagonal);
}

TEST(AutomaticMethod, AGivenRadiusIsUsedAsGiven) {
  const Point_cloud noisy = torus_sample(0.005, 10000);
  Mls_options o;
  o.radius = Relative_length{Relative_length::Unit::spacing, 3};
  o.noise_radius = 0;
  const Mls_implicit_function_3 f(noisy, o);
  EXPECT_DOUBLE_EQ(f.radius(), 3 * f.mean_spacing());
}

TEST(AutomaticMethod, TheChoiceIsInTheJsonReport) {
  const Reconstruction r = reconstruct_surface(torus_sample(0.005, 10000));
  const std::string json = r.report.to_json();
  EXPECT_NE(json.find("\"method\": \"apss\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"automatic_method\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"noise\": "), std::string::npos) << json;
}
