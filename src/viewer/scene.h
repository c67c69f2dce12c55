// mlsurf viewer: what each view draws, as flat float arrays ready for the
// GPU. Built on the CPU from a Pipeline_result; no OpenGL here, so the
// colouring rules are tested without a display.
#pragma once
#include "pipeline.h"

#include <array>
#include <string>
#include <vector>

namespace mlsurf::viewer {

/// The four views of keys 1–4.
enum class View { points = 1, constraints = 2, grid = 3, mesh = 4 };
const char* view_name(View view);

/// Points or line segments (two vertices each) with a colour per vertex.
struct Colored_vertices {
  std::vector<float> positions;  ///< x, y, z per vertex
  std::vector<float> colors;     ///< r, g, b in 0..1 per vertex
  std::size_t size() const { return positions.size() / 3; }
  void add(const Point& p, const std::array<float, 3>& c);
};

struct Mesh_buffers {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> indices;
};

/// Where the grid view cuts: nodes within half a cell of the plane
/// axis = position (0..1 across the grid) are drawn; off draws every
/// evaluated node (thinned to at most `max_nodes`).
struct Slice {
  bool enabled = true;
  int axis = 2;
  double position = 0.5;
};

/// The colours the views use (and the tests check).
namespace palette {
constexpr std::array<float, 3> surface{0.25f, 0.45f, 1.0f};  // blue
constexpr std::array<float, 3> outside{0.95f, 0.25f, 0.2f};  // red
constexpr std::array<float, 3> inside{0.2f, 0.85f, 0.3f};    // green
constexpr std::array<float, 3> point{0.92f, 0.92f, 0.92f};
constexpr std::array<float, 3> normal{0.95f, 0.75f, 0.2f};
constexpr std::array<float, 3> background{0.11f, 0.12f, 0.14f};
}  // namespace palette

/// The colour of f at a node: red outside, green inside, fading to white at
/// the zero set, saturated where |f| ≥ `scale`.
std::array<float, 3> value_color(double f, double scale);

Colored_vertices input_points(const Point_cloud& cloud);
/// One segment per normal, `length` long.
Colored_vertices normal_lines(const Point_cloud& cloud, double length);
Colored_vertices constraint_points(const Constraint_set& constraints);
Colored_vertices grid_nodes(const Grid_values& values, const Slice& slice, double scale,
                            std::size_t max_nodes = 2000000);
Mesh_buffers mesh_buffers(const Triangle_mesh& mesh);

/// What one pane shows.
struct Pane_content {
  Colored_vertices points;  ///< drawn as points
  Colored_vertices lines;   ///< segments, two vertices each
  Mesh_buffers mesh;
  std::string note;  ///< why the view is empty or partial ("Poisson has no grid"), or ""
};

struct View_settings {
  View view = View::mesh;
  bool show_normals = false;  ///< normal segments in the points view
  Slice slice;
};

/// The content of `settings.view` for one pipeline result.
Pane_content build_pane_content(const Pipeline_result& result, const View_settings& settings);

/// The axis-aligned box around a cloud, for framing the camera.
struct Box {
  std::array<double, 3> min{0, 0, 0}, max{0, 0, 0};
  std::array<double, 3> center() const;
  double diagonal() const;
};
Box bounding_box(const std::vector<Point>& points);

}  // namespace mlsurf::viewer
