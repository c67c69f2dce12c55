// Pictures without a screen: every view of a built-in sample rendered
// offscreen (ctest runs this under xvfb-run), checked for size and coverage.
#include "viewer/picture.h"
#include "viewer/viewer_app.h"

#include <mlsurf/error.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cstdlib>

using namespace mlsurf;
using namespace mlsurf::viewer;

namespace {

Viewer_options torus_screenshot(View view, const std::string& path) {
  Viewer_options options;
  options.input = "builtin:torus";
  options.load = [](const std::string&) { return sample_shape(*make_torus(), {4000, 3}); };
  options.parameters.reconstruction.grid.resolution = {64, 0, 0};
  options.view.view = view;
  options.view.show_normals = true;
  options.width = 320;
  options.height = 240;
  options.screenshot = path;
  return options;
}

bool have_display() { return std::getenv("DISPLAY") != nullptr; }

}  // namespace

TEST(ViewerRender, EveryViewShowsTheObject) {
  if (!have_display()) GTEST_SKIP() << "no DISPLAY: ctest runs this under xvfb-run when xvfb is installed";
  for (int v = 1; v <= 4; ++v) {
    const std::string path = test::temp_dir() + "/view" + std::to_string(v) + ".png";
    write_screenshot(torus_screenshot(View(v), path));
    const Image image = read_png(path);
    EXPECT_EQ(image.width, 320);
    EXPECT_EQ(image.height, 240);
    const double coverage = object_coverage(image);
    // The framed torus covers about a quarter to a half of the picture; a
    // blank frame or one flooded with colour is a failure.
    EXPECT_GT(coverage, 0.05) << view_name(View(v));
    EXPECT_LT(coverage, 0.8) << view_name(View(v));
  }
}

TEST(ViewerRender, TheMeshIsShadedNotFlat) {
  if (!have_display()) GTEST_SKIP() << "no DISPLAY";
  const std::string path = test::temp_dir() + "/mesh.png";
  write_screenshot(torus_screenshot(View::mesh, path));
  const Image image = read_png(path);
  // Headlight shading: the torus's pixels span a range of brightness.
  int darkest = 255, brightest = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    const int r = image.rgb[i];
    if (r <= 40) continue;  // background
    darkest = std::min(darkest, r), brightest = std::max(brightest, r);
  }
  EXPECT_GT(brightest - darkest, 80);
}

TEST(ViewerRender, SideBySidePanesEachHoldTheObject) {
  if (!have_display()) GTEST_SKIP() << "no DISPLAY";
  const std::string path = test::temp_dir() + "/pair.png";
  Viewer_options options = torus_screenshot(View::mesh, path);
  options.second_method = "normal";
  options.width = 640;
  write_screenshot(options);
  const Image image = read_png(path);
  ASSERT_EQ(image.width, 640);
  Image left{320, image.height, {}}, right{320, image.height, {}};
  for (int y = 0; y < image.height; ++y) {
    const auto row = image.rgb.begin() + std::ptrdiff_t(3 * 640 * y);
    left.rgb.insert(left.rgb.end(), row, row + 3 * 320);
    right.rgb.insert(right.rgb.end(), row + 3 * 320, row + 3 * 640);
  }
  EXPECT_GT(object_coverage(left), 0.05);
  EXPECT_GT(object_coverage(right), 0.05);
}

TEST(ViewerRender, BadRequestsFailCleanly) {
  if (!have_display()) GTEST_SKIP() << "no DISPLAY";
  const std::string path = test::temp_dir() + "/none.png";
  Viewer_options options = torus_screenshot(View::mesh, path);
  options.width = 4;
  EXPECT_THROW(write_screenshot(options), Error);
  options = torus_screenshot(View::mesh, test::temp_dir() + "/no/such/folder/x.png");
  EXPECT_THROW(write_screenshot(options), Error);
  options = torus_screenshot(View::mesh, path);
  options.parameters.reconstruction.mls.degree = 5;
  EXPECT_THROW(write_screenshot(options), Error);
  EXPECT_THROW(read_png(path), Error);  // nothing half-written
}
