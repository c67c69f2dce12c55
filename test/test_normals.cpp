// Normal estimation and orientation against known normals.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mesh_sampling.h>
#include <mlsurf/normals.h>
#include <mlsurf/orient_normals.h>
#include <mlsurf/shapes.h>

#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>

#include <omp.h>

using namespace mlsurf;

namespace {

Normal_estimation_options tree_options() {
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::mst;
  return o;
}

// Unsigned angles (degrees) between estimated and true normal lines, sorted.
std::vector<double> line_angles(const std::vector<Vector>& a, const std::vector<Vector>& b) {
  std::vector<double> angles;
  for (std::size_t i = 0; i < a.size(); ++i)
    angles.push_back(std::acos(std::min(1.0, std::abs(a[i] * b[i]))) * 180 / 3.14159265358979);
  std::sort(angles.begin(), angles.end());
  return angles;
}

}  // namespace

TEST(Normals, PcaWithinTwoDegreesOnCleanSamples) {
  for (const auto& shape : {make_sphere(), make_torus()}) {
    Point_cloud cloud = sample_shape(*shape, {20000, 41});
    const std::vector<Vector> truth = cloud.normals;
    Normal_estimation_options o;
    o.method = Normal_estimation_options::Method::pca;
    o.orientation = Normal_estimation_options::Orientation::none;
    estimate_normals(cloud, o);
    // Within 2° on average and for 90% of the points; the tail is where 12
    // random neighbours bunch up on one side of a curved patch (torus: 95th
    // percentile 2.3°, worst of 20000 5°; jet fitting removes that bias).
    const std::vector<double> angles = line_angles(cloud.normals, truth);
    double mean = 0;
    for (double a : angles) mean += a / double(angles.size());
    EXPECT_LT(mean, 2.0) << shape->name();
    EXPECT_LT(angles[angles.size() * 90 / 100], 2.0) << shape->name();
    EXPECT_LT(angles.back(), 6.0) << shape->name();
  }
}

// mlsurf fits the planes on OpenMP threads, along a Hilbert curve: the same
// normals as CGAL's serial pca_estimate_normals, bit for bit, on any thread
// count; and the tree's signs do not depend on the threads either.
TEST(Normals, PcaIsCgalsFitOnAnyThreadCountAndTheTreeToo) {
  const Point_cloud cloud = sample_shape(*make_torus(), {20000, 43});
  using Pair = std::pair<Point, Vector>;
  std::vector<Pair> pairs;
  for (const Point& p : cloud.points) pairs.emplace_back(p, CGAL::NULL_VECTOR);
  CGAL::pca_estimate_normals<CGAL::Sequential_tag>(
      pairs, 12, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pair>())
                     .normal_map(CGAL::Second_of_pair_property_map<Pair>()));
  Normal_estimation_options pca;
  pca.method = Normal_estimation_options::Method::pca;
  pca.orientation = Normal_estimation_options::Orientation::none;
  pca.k = 12;
  Normal_estimation_options tree = pca;
  tree.orientation = Normal_estimation_options::Orientation::mst;
  const int threads = omp_get_max_threads();
  std::vector<Vector> oriented_first;
  for (int team : {1, 3}) {
    omp_set_num_threads(team);
    Point_cloud fitted = cloud, oriented = cloud;
    estimate_normals(fitted, pca);
    estimate_normals(oriented, tree);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const Vector& n = pairs[i].second;
      ASSERT_EQ(fitted.normals[i], n / std::sqrt(n.squared_length())) << i << " on " << team;
    }
    if (oriented_first.empty()) oriented_first = oriented.normals;
    EXPECT_EQ(oriented.normals, oriented_first) << "on " << team;
  }
  omp_set_num_threads(threads);
}

TEST(Normals, MstOrientsTheTorusOutward) {
  Point_cloud cloud = sample_shape(*make_torus(), {20000, 42});
  const std::vector<Vector> truth = cloud.normals;
  const Normal_estimation_report report = estimate_normals(cloud, tree_options());
  EXPECT_EQ(report.unoriented, 0u);
  EXPECT_EQ(compare_normals(cloud.normals, truth).flipped_fraction, 0.0);
}

TEST(Normals, OrientsCgalEstimatesInPointSetProcessingStyle) {
  // CGAL's PCA normals (arbitrary signs) on pairs, then mlsurf's orientation
  // through the same property maps: every normal outward, only signs changed.
  const Point_cloud cloud = sample_shape(*make_torus(), {20000, 42});
  using Pair = std::pair<Point, Vector>;
  std::vector<Pair> points;
  for (const Point& p : cloud.points) points.emplace_back(p, CGAL::NULL_VECTOR);
  const auto maps = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pair>())
                        .normal_map(CGAL::Second_of_pair_property_map<Pair>());
  CGAL::pca_estimate_normals<CGAL::Sequential_tag>(points, 12, maps);
  std::vector<Vector> before, after;
  for (const Pair& p : points) before.push_back(p.second);
  EXPECT_EQ(orient_normals(points, 12, maps), points.end());  // every point oriented
  for (const Pair& p : points) after.push_back(p.second);
  EXPECT_EQ(compare_normals(after, cloud.normals).flipped_fraction, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) ASSERT_TRUE(after[i] == before[i] || after[i] == -before[i]) << i;
  std::vector<Vector> too_few(cloud.size() - 1);
  EXPECT_THROW(orient_normals(cloud.points, too_few), Error);
  std::vector<Vector> normals = cloud.normals;
  EXPECT_THROW(orient_normals(cloud.points, normals, 0), Error);
}

TEST(Normals, MstOrientsHoundOutwardExceptItsHead) {
  // Known gap: hound's thin parts (ears, lips, the mouth's inside), where the
  // voxel test cannot tell the sides apart, still defeat the spanning tree:
  // 5.3% of the default estimator's (the jet's) normals end up flipped, 6.0%
  // of PCA's (10.4% without the exterior seeds; CGAL's own MST 13.8%). The
  // bound guards the gain; the goal is 0.
  MLSURF_REQUIRE_DATA(path, "assignment/hound.off");
  Point_cloud cloud = read_points(path);
  const std::vector<Vector> truth = cloud.normals;
  estimate_normals(cloud, tree_options());
  const Normal_comparison c = compare_normals(cloud.normals, truth);
  EXPECT_LT(c.flipped_fraction, 0.065);
  EXPECT_LT(c.median, 10.0);
  Point_cloud with_cgal = read_points(path);
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::cgal_mst;
  estimate_normals(with_cgal, o);
  EXPECT_LT(c.flipped_fraction, compare_normals(with_cgal.normals, truth).flipped_fraction);
}

TEST(Normals, ExteriorSeedsOrientTheSparseBunny) {
  // bunny-500.off: the tree alone, from the farthest point, oriented 89.6% of
  // the normals inward; seeds from the flood-filled exterior fix most of it.
  MLSURF_REQUIRE_DATA(path, "assignment/bunny-500.off");
  Point_cloud cloud = read_points(path);
  const std::vector<Vector> truth = cloud.normals;
  estimate_normals(cloud, tree_options());
  EXPECT_LT(compare_normals(cloud.normals, truth).flipped_fraction, 0.11);
}

TEST(Normals, AutomaticOrientationTakesWnncWhereTheTreeLeavesDoubtAndTheTreeElsewhere) {
  // bunny-500.off: the tree leaves 19 of 502 points with a confidence below
  // 1/4 (9.8% flipped), WNNC 2 (0.2%).
  MLSURF_REQUIRE_DATA(path, "assignment/bunny-500.off");
  Point_cloud sparse = read_points(path);
  const std::vector<Vector> truth = sparse.normals;
  Point_cloud by_wnnc = sparse;
  Normal_estimation_options wnnc;
  wnnc.orientation = Normal_estimation_options::Orientation::wnnc;
  estimate_normals(by_wnnc, wnnc);
  const Normal_estimation_report report = estimate_normals(sparse);
  EXPECT_EQ(report.orientation, Normal_estimation_options::Orientation::wnnc);
  EXPECT_EQ(sparse.normals, by_wnnc.normals);
  EXPECT_LT(compare_normals(sparse.normals, truth).flipped_fraction, 0.02);
  // A dense exact sample the tree orients with confidence, and a noisy one:
  // the tree's normals, bit for bit.
  Sample_options noisy;
  noisy.count = 20000;
  noisy.noise = 0.005;
  for (const Sample_options& options : {Sample_options{20000, 3}, noisy}) {
    Point_cloud automatic = sample_shape(*make_torus(), options), by_tree = automatic;
    EXPECT_EQ(estimate_normals(automatic).orientation, Normal_estimation_options::Orientation::mst);
    estimate_normals(by_tree, tree_options());
    EXPECT_EQ(automatic.normals, by_tree.normals) << "noise " << options.noise;
  }
}

TEST(Normals, ViewpointAndReferenceOrientations) {
  Point_cloud cloud = sample_shape(*make_sphere(), {3000, 43});
  const std::vector<Vector> truth = cloud.normals;
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::viewpoint;
  o.viewpoint = CGAL::ORIGIN;  // inside: every normal then points inward
  estimate_normals(cloud, o);
  EXPECT_EQ(compare_normals(cloud.normals, truth).flipped_fraction, 1.0);
  cloud.normals = truth;
  o.orientation = Normal_estimation_options::Orientation::reference;
  estimate_normals(cloud, o);
  EXPECT_EQ(compare_normals(cloud.normals, truth).flipped_fraction, 0.0);
}

TEST(Normals, JetEstimatesAndComparisonStatistics) {
  Point_cloud cloud = sample_shape(*make_torus(), {10000, 44});
  const std::vector<Vector> truth = cloud.normals;
  Normal_estimation_options o;
  o.method = Normal_estimation_options::Method::jet;
  o.k = 18;
  estimate_normals(cloud, o);
  const Normal_comparison c = compare_normals(cloud.normals, truth);
  EXPECT_LT(c.mean, 1.0);
  EXPECT_LE(c.median, c.p95);
  EXPECT_EQ(c.flipped_fraction, 0.0);
}

// Method::automatic: the jet's normals on clean input (nearer the truth than
// PCA's, and the same on one thread), with the default orientation as with
// the tree alone; PCA's on noisy input. Bit for bit, and the report says
// which.
TEST(Normals, AutomaticEstimatorIsTheJetOnCleanInputAndPcaOnNoisy) {
  using Method = Normal_estimation_options::Method;
  Sample_options noisy_sample;
  noisy_sample.count = 20000;
  noisy_sample.seed = 45;
  noisy_sample.noise = 0.005;
  for (const Sample_options& sample : {Sample_options{20000, 45}, noisy_sample}) {
    const Point_cloud input = sample_shape(*make_torus(), sample);
    const Method expected = sample.noise > 0 ? Method::pca : Method::jet;
    Point_cloud automatic = input, by_tree = input, explicit_estimator = input;
    EXPECT_EQ(estimate_normals(automatic).method, expected) << sample.noise;
    EXPECT_EQ(estimate_normals(by_tree, tree_options()).method, expected);
    Normal_estimation_options o = tree_options();
    o.method = expected;
    EXPECT_EQ(estimate_normals(explicit_estimator, o).method, expected);
    EXPECT_EQ(automatic.normals, explicit_estimator.normals) << sample.noise;
    EXPECT_EQ(by_tree.normals, explicit_estimator.normals) << sample.noise;
    EXPECT_EQ(compare_normals(automatic.normals, input.normals).flipped_fraction, 0.0);
    if (expected == Method::jet) {
      Point_cloud one_thread = input;  // each point's fit is its own
      const int threads = omp_get_max_threads();
      omp_set_num_threads(1);
      estimate_normals(one_thread);
      omp_set_num_threads(threads);
      EXPECT_EQ(one_thread.normals, automatic.normals);
      Point_cloud by_pca = input;
      o.method = Method::pca;
      estimate_normals(by_pca, o);
      EXPECT_LT(compare_normals(automatic.normals, input.normals).mean,
                0.5 * compare_normals(by_pca.normals, input.normals).mean);
    }
  }
}

// daratech's thin plates: the tree of PCA normals flips 0.10% of a 50k
// sample, the jet's own tree 0.05%, leaving fewer than half as many doubtful
// points, so the default takes the jet's tree; horse.off's jet tree turns a
// patch of the tail, and the default keeps the PCA tree's signs there.
TEST(Normals, AutomaticEstimatorTakesTheJetsTreeOnlyWhereItIsSurer) {
  MLSURF_REQUIRE_DATA(daratech, "meshes/daratech.off");
  MLSURF_REQUIRE_DATA(horse, "assignment/horse.off");
  Mesh_sample_options sample;
  sample.count = 50000;
  const Point_cloud plates = sample_mesh(read_mesh(daratech), sample);
  Point_cloud automatic = plates, by_pca = plates;
  EXPECT_EQ(estimate_normals(automatic).method, Normal_estimation_options::Method::jet);
  Normal_estimation_options pca;
  pca.method = Normal_estimation_options::Method::pca;
  estimate_normals(by_pca, pca);
  EXPECT_LT(compare_normals(automatic.normals, plates.normals).flipped_fraction, 0.0006);
  EXPECT_GT(compare_normals(by_pca.normals, plates.normals).flipped_fraction, 0.0008);

  const Point_cloud file = read_points(horse);
  Point_cloud horse_automatic = file, horse_pca = file;
  estimate_normals(horse_automatic);
  estimate_normals(horse_pca, pca);
  for (std::size_t i = 0; i < file.size(); ++i) ASSERT_GE(horse_pca.normals[i] * horse_automatic.normals[i], 0) << i;
}

// Twelve coincident neighbours leave the jet's quadric undetermined (CGAL's
// fit crashes on them): those points take the plane's normal, and every
// normal is a finite unit vector.
TEST(Normals, JetTakesThePlaneWhereNeighboursCoincide) {
  Point_cloud cloud = sample_shape(*make_sphere(), {2000, 47});
  const std::size_t distinct = cloud.size();
  for (std::size_t i = 0; i < 100; ++i)
    for (int copy = 0; copy < 13; ++copy) cloud.points.push_back(cloud.points[i]);
  cloud.normals.clear();
  EXPECT_EQ(estimate_normals(cloud).method, Normal_estimation_options::Method::jet);
  ASSERT_EQ(cloud.normals.size(), distinct + 1300);
  for (const Vector& n : cloud.normals) ASSERT_NEAR(n.squared_length(), 1.0, 1e-9);
}

TEST(Normals, BadInput) {
  Point_cloud tiny = sample_shape(*make_sphere(), {5, 1});
  EXPECT_THROW(estimate_normals(tiny), Error);
  Point_cloud bare = sample_shape(*make_sphere(), {100, 1});
  bare.normals.clear();
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::reference;
  EXPECT_THROW(estimate_normals(bare, o), Error);
  o.k = 1;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_THROW(compare_normals({Vector(0, 0, 1)}, {}), Error);
}

// k = 0 reads the noise: 12 on a clean sample, and on a noisy one enough
// neighbours to average it out, where 12 leaves the normals rough.
TEST(Normals, AutomaticNeighbourCountFollowsTheNoise) {
  const Point_cloud clean = sample_shape(*make_sphere(), {20000, 46});
  EXPECT_EQ(Normal_estimation_options::auto_k(clean.points), 12);
  // Too few points to tell noise from shape.
  EXPECT_EQ(Normal_estimation_options::auto_k(sample_shape(*make_sphere(), {30, 46}).points), 12);
  const Point_cloud noisy = sample_shape(*make_sphere(), {20000, 46, 0.005});
  const int k = Normal_estimation_options::auto_k(noisy.points);
  EXPECT_GT(k, 48);
  EXPECT_LE(k, 192);
  double mean[2];
  for (int automatic = 0; automatic < 2; ++automatic) {
    Point_cloud cloud = noisy;
    Normal_estimation_options o;
    o.k = automatic ? 0 : 12;
    const Normal_estimation_report report = estimate_normals(cloud, o);
    EXPECT_EQ(report.k, automatic ? k : 12);
    const Normal_comparison c = compare_normals(cloud.normals, noisy.normals);
    if (automatic) EXPECT_EQ(c.flipped_fraction, 0.0);  // k = 12 flips about 1%
    mean[automatic] = c.mean;
  }
  EXPECT_LT(mean[1], 0.5 * mean[0]) << "k = 12: " << mean[0] << "°, k = " << k << ": " << mean[1] << "°";
}

// The two faces of a thin slab face each other: the tree's edges between
// them give opposite normals, at any gap, even where the nearest neighbours
// of every point lie on the other face (a quarter of the pitch).
TEST(Normals, MstKeepsTwoPlatesOppositeAtAnyGap) {
  for (double gap : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    const Point_cloud plates = test::two_plates(gap);
    std::vector<Vector> normals = plates.normals;
    for (std::size_t i = 0; i < normals.size(); i += 2) normals[i] = -normals[i];  // the line, either sign
    orient_normals(plates.points, normals, 12);
    EXPECT_EQ(compare_normals(normals, plates.normals).flipped_fraction, 0) << "gap " << gap;
    Point_cloud estimated = plates;
    estimate_normals(estimated, {});
    EXPECT_EQ(compare_normals(estimated.normals, plates.normals).flipped_fraction, 0) << "gap " << gap;
  }
}
