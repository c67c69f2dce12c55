// Evaluates the MLS function and its gradient along a line through the data.
//   example_evaluate_function INPUT.off [normal]
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mls_implicit_function.h>

#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s INPUT [normal]\n", argv[0]);
    return 2;
  }
  try {
    mlsurf::Mls_options options;
    if (argc > 2 && !std::strcmp(argv[2], "normal")) options.method = mlsurf::Mls_options::Method::normal;
    const mlsurf::Mls_implicit_function_3 f(mlsurf::read_points(argv[1]), options);
    const CGAL::Bbox_3 b = f.bbox();
    const mlsurf::Point from(b.xmin(), b.ymin(), b.zmin()), to(b.xmax(), b.ymax(), b.zmax());
    std::printf("radius %g (support %g), mean spacing %g\n", f.radius(), f.support_radius(), f.mean_spacing());
    for (int i = 0; i <= 20; ++i) {
      const mlsurf::Point x = from + (i / 20.0) * (to - from);
      mlsurf::Vector g;
      const double value = f.value_and_gradient(x, &g);
      std::printf("%6.3f  f = %+.5g  |grad f| = %.3f\n", i / 20.0, value, std::sqrt(g.squared_length()));
    }
    return 0;
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
