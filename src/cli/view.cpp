// `mlsurf view` (the program mlsurf-view, which mlsurf starts): the
// interactive viewer, or one offscreen frame as PNG.
#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include "../viewer/picture.h"
#include "../viewer/viewer_app.h"
#include "arguments.h"
#include "commands.h"
#include "run_options.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace mlsurf::cli {

static const char* view_help = R"(usage: mlsurf view [INPUT] [options]

Shows a point cloud and its reconstruction, with a panel to change the
method, degree, weight, radius, epsilon, hole cap, resolution, alignment,
normals and neighbour search; only the stages after a changed parameter
rerun, on a background thread. INPUT defaults to builtin:torus; drop a file
onto the window to open another.

  keys 1-4       views: 1 points (+normals), 2 constraints (surface blue,
                 outside red, inside green), 3 grid nodes coloured by f
                 (red outside, green inside, white at the surface) on a
                 slicing plane, 4 the mesh
  left drag      rotate      right drag   pan      wheel   zoom      r   reset

options:
  --method M         auto (default: apss for noisy input, else constraint),
                     constraint, normal, imls, rimls, apss, rbf, csrbf,
                     mpu, poisson
  --second M         a second pane with method M, same input, shared camera
  --view N           the first view, 1-4 (default 4)
  --slice AXIS,POS   grid view: cut across grid axis 0, 1 or 2 at POS in 0..1
                     (default 2,0.5); --no-slice shows every node
  --normals          draw the normals in the points view
  --wireframe        draw the mesh's edges
  --size WxH         window or picture size (default 1280x800)
  --screenshot PNG   render one frame offscreen and exit (works under
                     xvfb-run); the pipeline runs to the end first
  --mesh MESH        with --screenshot: a picture of the mesh file as it is,
                     no INPUT, no reconstruction (mlsurf compare draws its
                     pictures this way)
  --frame X0,Y0,Z0,X1,Y1,Z1   the box --mesh's camera frames (default the
                     mesh's bounding box), to show several meshes alike
plus the options of 'mlsurf reconstruct' (--resolution, --radius, --degree,
--estimate-normals, --k, --normal-method, ...).
)";

namespace {

std::array<int, 2> parse_size(const std::string& text) {
  int width = 0, height = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &extra) != 3 || x != 'x')
    throw Error("bad --size '" + text + "'; give WIDTHxHEIGHT, e.g. 800x600");
  viewer::require_picture_size(width, height);
  return {width, height};
}

viewer::Box parse_frame(const std::string& text) {
  viewer::Box box;
  char commas[5] = {}, extra = 0;
  const int read = std::sscanf(text.c_str(), "%lf%c%lf%c%lf%c%lf%c%lf%c%lf%c", &box.min[0], &commas[0], &box.min[1],
                               &commas[1], &box.min[2], &commas[2], &box.max[0], &commas[3], &box.max[1], &commas[4],
                               &box.max[2], &extra);
  bool valid = read == 11;
  for (char c : commas) valid = valid && c == ',';
  for (int a = 0; a < 3; ++a)
    valid = valid && std::isfinite(box.min[a]) && std::isfinite(box.max[a]) && box.min[a] <= box.max[a];
  if (!valid) throw Error("bad --frame '" + text + "'; give X0,Y0,Z0,X1,Y1,Z1 with X0 <= X1, Y0 <= Y1, Z0 <= Z1");
  if (!(box.diagonal() > 0)) throw Error("--frame '" + text + "' is a single point; give a box with extent");
  return box;
}

// --mesh: one picture of a mesh file, framed on --frame or its own box.
int write_mesh_file_picture(const Arguments& args) {
  if (!args.has("--screenshot")) throw Error("--mesh draws a picture: give --screenshot PNG too");
  if (!args.positionals().empty()) throw Error("--mesh takes no INPUT: the mesh is shown as it is");
  const std::string mesh_file = args.get("--mesh"), png = args.get("--screenshot");
  const Triangle_mesh mesh = read_mesh(mesh_file);
  if (mesh.triangles.empty()) throw Error(mesh_file + ": no triangles to draw");
  const viewer::Box frame = args.has("--frame") ? parse_frame(args.get("--frame")) : viewer::bounding_box(mesh.vertices);
  const auto size = args.has("--size") ? parse_size(args.get("--size")) : std::array<int, 2>{480, 360};
  viewer::write_mesh_picture(png, mesh, frame, size[0], size[1]);
  std::printf("%s -> %s (%dx%d)\n", mesh_file.c_str(), png.c_str(), size[0], size[1]);
  return 0;
}

}  // namespace

int view_command(int argc, char** argv) {
  std::set<std::string> values = run_value_options(), flags = run_flags();
  values.insert({"--second", "--view", "--slice", "--size", "--screenshot", "--mesh", "--frame"});
  flags.insert({"--normals", "--wireframe", "--no-slice"});
  Arguments args("view", argc, argv, values, flags);
  if (args.help()) {
    std::fputs(view_help, stdout);
    return 0;
  }
  if (args.has("--mesh")) return write_mesh_file_picture(args);
  if (args.has("--frame")) throw Error("--frame belongs to --mesh");
  viewer::Viewer_options options;
  if (args.positionals().size() > 1) throw Error("give at most one INPUT (see --help)");
  if (!args.positionals().empty()) options.input = args.positionals()[0];
  options.load = [](const std::string& spec) { return load_input(spec).cloud; };
  options.parameters = parse_run_parameters(args);
  if (args.has("--second")) {
    options.second_method = args.get("--second");
    Run_parameters check;
    check.set_method(options.second_method);  // throws with the valid names
  }
  const int view = args.get_int("--view", 4);
  if (view < 1 || view > 4) throw Error("--view must be 1 (points), 2 (constraints), 3 (grid) or 4 (mesh)");
  options.view.view = viewer::View(view);
  options.view.show_normals = args.has("--normals");
  options.view.slice.enabled = !args.has("--no-slice");
  if (args.has("--slice")) {
    int axis = -1;
    double position = -1;
    char comma = 0, extra = 0;
    if (std::sscanf(args.get("--slice").c_str(), "%d%c%lf%c", &axis, &comma, &position, &extra) != 3 ||
        comma != ',' || axis < 0 || axis > 2 || !(position >= 0 && position <= 1))
      throw Error("bad --slice '" + args.get("--slice") + "'; give AXIS,POSITION with AXIS 0..2, POSITION 0..1");
    options.view.slice.axis = axis;
    options.view.slice.position = position;
  }
  options.wireframe = args.has("--wireframe");
  if (args.has("--size")) {
    const auto size = parse_size(args.get("--size"));
    options.width = size[0];
    options.height = size[1];
  }
  options.screenshot = args.get("--screenshot");
  if (!options.screenshot.empty()) {
    const std::filesystem::path folder = std::filesystem::path(options.screenshot).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))  // before the long work
      throw Error("cannot write " + options.screenshot + ": no folder " + folder.string());
    viewer::write_screenshot(options);
    std::printf("%s view of %s -> %s (%dx%d)\n", viewer::view_name(options.view.view), options.input.c_str(),
                options.screenshot.c_str(), options.width, options.height);
    return 0;
  }
  viewer::run_viewer(options);
  return 0;
}

}  // namespace mlsurf::cli
