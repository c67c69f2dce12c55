// The viewer's stages, worker thread and colouring, without a display.
#include "viewer/background_worker.h"
#include "viewer/scene.h"

#include <mlsurf/error.h>
#include <mlsurf/shapes.h>

#include <gtest/gtest.h>

using namespace mlsurf;
using namespace mlsurf::viewer;

namespace {

Point_cloud torus(std::size_t n = 3000) { return sample_shape(*make_torus(), {n, 21}); }

Pipeline_parameters coarse() {
  Pipeline_parameters p;
  p.reconstruction.grid.resolution = {48, 0, 0};
  return p;
}

void expect_closed(const Pipeline_result& r) {
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.mesh);
  const Mesh_topology t = analyze_topology(*r.mesh);
  EXPECT_TRUE(t.closed() && t.manifold()) << t.summary();
  EXPECT_EQ(t.genus(), 1);
}

}  // namespace

TEST(ViewerPipeline, ReRunsOnlyTheStagesAfterAChange) {
  Pipeline pipeline(torus());
  Pipeline_parameters p = coarse();
  const Pipeline_result first = pipeline.run(p);
  expect_closed(first);
  EXPECT_EQ(pipeline.runs(Stage::fit), 1);

  p.reconstruction.min_component = 0.2;  // mesh stage only
  Pipeline_result r = pipeline.run(p);
  expect_closed(r);
  EXPECT_EQ(pipeline.runs(Stage::fit), 1);
  EXPECT_EQ(pipeline.runs(Stage::sample), 1);
  EXPECT_EQ(pipeline.runs(Stage::mesh), 2);
  ASSERT_FALSE(r.timings.empty());
  EXPECT_TRUE(r.timings.front().cached);  // the fit was kept
  EXPECT_FALSE(r.timings.back().cached);

  p.reconstruction.grid.resolution = {40, 0, 0};  // sample and mesh
  r = pipeline.run(p);
  expect_closed(r);
  EXPECT_LT(r.report.grid_cells[0], first.report.grid_cells[0]);  // the coarser grid was used
  EXPECT_EQ(pipeline.runs(Stage::fit), 1);
  EXPECT_EQ(pipeline.runs(Stage::sample), 2);

  p.reconstruction.mls.radius.value = 12;  // everything from the fit
  expect_closed(pipeline.run(p));
  EXPECT_EQ(pipeline.runs(Stage::fit), 2);
  EXPECT_EQ(pipeline.runs(Stage::normals), 1);

  pipeline.run(p);  // nothing changed: nothing runs
  EXPECT_EQ(pipeline.runs(Stage::fit), 2);
  EXPECT_EQ(pipeline.runs(Stage::mesh), 4);

  p.reconstruction.mls.cap_holes = false;  // a different function: the fit again
  expect_closed(pipeline.run(p));
  EXPECT_EQ(pipeline.runs(Stage::fit), 3);

  p.estimate_normals = true;
  expect_closed(pipeline.run(p));
  EXPECT_EQ(pipeline.runs(Stage::normals), 2);
  EXPECT_EQ(pipeline.runs(Stage::fit), 4);
}

TEST(ViewerPipeline, AFailedStageReportsAndLeavesNothingStale) {
  Pipeline pipeline(torus());
  Pipeline_parameters p = coarse();
  expect_closed(pipeline.run(p));
  p.reconstruction.mls.degree = 7;  // impossible
  const Pipeline_result failed = pipeline.run(p);
  EXPECT_NE(failed.error.find("degree"), std::string::npos) << failed.error;
  EXPECT_FALSE(failed.mesh);
  EXPECT_FALSE(failed.function);
  EXPECT_TRUE(failed.cloud);  // the stage before the failure stays
  p.reconstruction.mls.degree = 1;
  expect_closed(pipeline.run(p));
}

TEST(ViewerPipeline, PoissonRunsAsTheMeshStage) {
  Pipeline pipeline(torus(4000));
  Pipeline_parameters p = coarse();
  p.set_method("poisson");
  EXPECT_EQ(p.method_label(), "poisson");
  const Pipeline_result r = pipeline.run(p);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.function);
  EXPECT_FALSE(r.values);
  ASSERT_TRUE(r.mesh);
  EXPECT_GT(r.mesh->triangles.size(), 100u);
  const Pane_content grid = build_pane_content(r, View_settings{View::grid, false, {}});
  EXPECT_EQ(grid.points.size(), 0u);
  EXPECT_FALSE(grid.note.empty());
  EXPECT_THROW(p.set_method("marching"), Error);
}

TEST(ViewerWorker, TheNewestRequestWins) {
  Background_worker worker(torus());
  Pipeline_parameters a = coarse(), b = coarse();
  b.reconstruction.grid.resolution = {32, 0, 0};
  worker.request(a);
  worker.request(b);
  worker.wait_idle();
  EXPECT_FALSE(worker.busy());
  const auto result = worker.take_result();
  ASSERT_TRUE(result);
  expect_closed(*result);
  Pipeline reference(torus());
  EXPECT_EQ(result->report.grid_cells, reference.run(b).report.grid_cells);  // b's grid, not a's
  EXPECT_FALSE(worker.take_result());  // taken once
}

TEST(ViewerScene, ColoursFollowTheSignOfF) {
  auto expect_color = [](const std::array<float, 3>& a, const std::array<float, 3>& b) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-6f);
  };
  expect_color(value_color(1.0, 1.0), palette::outside);
  expect_color(value_color(-1.0, 1.0), palette::inside);
  expect_color(value_color(0.0, 1.0), {1, 1, 1});
  expect_color(value_color(5.0, 1.0), palette::outside);  // saturates
  const auto half = value_color(0.25, 1.0);
  EXPECT_GT(half[0], half[1]);  // reddish, paler than saturated
  EXPECT_GT(half[1], palette::outside[1]);
}

TEST(ViewerScene, ViewsShowWhatThePipelineMade) {
  Pipeline pipeline(torus());
  const Pipeline_result r = pipeline.run(coarse());
  ASSERT_TRUE(r.error.empty()) << r.error;
  View_settings settings;
  settings.view = View::points;
  settings.show_normals = true;
  Pane_content c = build_pane_content(r, settings);
  EXPECT_EQ(c.points.size(), r.cloud->size());
  EXPECT_EQ(c.lines.size(), 2 * r.cloud->size());

  settings.view = View::constraints;
  c = build_pane_content(r, settings);
  const Constraint_set& set = *r.function->constraints();
  ASSERT_EQ(c.points.size(), set.size());
  for (std::size_t j = 0; j < set.size(); ++j) {
    const std::array<float, 3> color{c.points.colors[3 * j], c.points.colors[3 * j + 1], c.points.colors[3 * j + 2]};
    const auto expected = set.kinds[j] == Constraint_set::Kind::surface   ? palette::surface
                          : set.kinds[j] == Constraint_set::Kind::outside ? palette::outside
                                                                          : palette::inside;
    ASSERT_EQ(color, expected) << j;
  }

  // The slice holds exactly the evaluated nodes of one grid layer, and
  // their colour's sign agrees with f there.
  settings.view = View::grid;
  settings.slice = {true, 2, 0.5};
  c = build_pane_content(r, settings);
  const Grid_3& grid = r.values->grid();
  const int layer = int(std::lround(0.5 * grid.cells[2]));
  std::size_t expected = 0, inside = 0;
  for (int j = 0; j <= grid.cells[1]; ++j)
    for (int i = 0; i <= grid.cells[0]; ++i) {
      float v = 0;
      if (r.values->value(i, j, layer, v) && std::isfinite(v)) ++expected, inside += v < 0;
    }
  EXPECT_EQ(c.points.size(), expected);
  std::size_t green = 0;
  for (std::size_t n = 0; n < c.points.size(); ++n) green += c.points.colors[3 * n + 1] > c.points.colors[3 * n];
  EXPECT_EQ(green, inside);
  EXPECT_GT(inside, 0u);  // the torus's midplane crosses its inside

  settings.view = View::mesh;
  c = build_pane_content(r, settings);
  EXPECT_EQ(c.mesh.indices.size(), 3 * r.mesh->triangles.size());
}
