// The options of a run, each defined once (run_options.h says why).
#include "run_options.h"

#include <mlsurf/error.h>

#include "arguments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mlsurf::cli {

std::string Run_parameters::method_label() const {
  return poisson ? "poisson" : Mls_options::method_name(reconstruction.mls.method);
}

Reconstruction_options Run_parameters::reconstruction_for(bool normals_estimated) const {
  Reconstruction_options options = reconstruction;
  options.replace_stray_normals &= !normals_estimated;
  return options;
}

void Run_parameters::set_method(const std::string& label) {
  poisson = label == "poisson";
  if (!poisson) reconstruction.mls.method = Mls_options::parse_method(label);
}

namespace {

// "512M", "2G", "1.5G", "800000K" or plain bytes.
std::size_t parse_bytes(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = text.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KiB") scale = 1024.0;
  else if (unit == "M" || unit == "MiB") scale = 1048576.0;
  else if (unit == "G" || unit == "GiB") scale = 1073741824.0;
  if (used == 0 || scale == 0 || !(value > 0) || !std::isfinite(value))
    throw Error("bad --memory-limit '" + text + "'; give a size such as 512M or 2G");
  if (value * scale < 1)  // would round to 0, which means no limit
    throw Error("bad --memory-limit '" + text + "': less than one byte; give a size such as 512M or 2G");
  if (value * scale > 1e18) throw Error("bad --memory-limit '" + text + "': more than any machine has");
  return std::size_t(value * scale);
}

Point parse_point(const std::string& text, const char* flag) {
  std::stringstream s(text);
  double c[3];
  char comma1 = 0, comma2 = 0;
  if (!(s >> c[0] >> comma1 >> c[1] >> comma2 >> c[2]) || comma1 != ',' || comma2 != ',' || !s.eof())
    throw Error("bad " + std::string(flag) + " '" + text + "'; give X,Y,Z");
  return Point(c[0], c[1], c[2]);
}

// "1.33,1.67" or "none": factors above 1, increasing (validate() checks).
std::vector<double> parse_factors(const std::string& text, const char* flag) {
  std::vector<double> factors;
  if (text == "none") return factors;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(value > 1) || !std::isfinite(value) ||
        (!factors.empty() && value <= factors.back()))
      throw Error("bad " + std::string(flag) + " '" + text + "'; give increasing factors above 1, such as 1.33,1.67, or none");
    factors.push_back(value);
  }
  if (factors.empty() || text.back() == ',') throw Error("bad " + std::string(flag) + " '" + text + "'; give factors such as 1.33,1.67, or none");
  return factors;
}

// Values as text, exactly: two runs differ in an option exactly when its
// texts differ.
std::string exact(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}
std::string exact(const Relative_length& length) {
  return exact(length.value) +
         (length.unit == Relative_length::Unit::spacing ? "s" : length.unit == Relative_length::Unit::diagonal ? "d" : "a");
}
std::string exact(const Point& p) { return exact(p.x()) + "," + exact(p.y()) + "," + exact(p.z()); }
std::string yes_no(bool b) { return b ? "true" : "false"; }

// An option's value only where it applies: the MLS stages' under an MLS
// method, the estimator's where normals are estimated.
std::string mls_only(const Run_parameters& p, std::string value) { return p.poisson ? std::string() : value; }
std::string mpu_only(const Run_parameters& p, std::string value) {
  return !p.poisson && p.reconstruction.mls.method == Mls_options::Method::mpu ? value : std::string();
}
std::string rbf_only(const Run_parameters& p, std::string value) {
  return !p.poisson && p.reconstruction.mls.method == Mls_options::Method::rbf ? value : std::string();
}
std::string estimated_only(const Run_parameters& p, std::string value) {
  return p.estimate_normals ? value : std::string();
}

Mls_options& mls(Run_parameters& p) { return p.reconstruction.mls; }
const Mls_options& mls(const Run_parameters& p) { return p.reconstruction.mls; }

const std::vector<Run_option> table = {
    // function
    {"--method", "M", "function",
     "auto (default), constraint, normal (Shen et al. 2004),\n"
     "imls (Kolluri 2005), rimls (Oztireli et al. 2009), apss\n"
     "(Guennebaud and Gross 2007), rbf (one global radial\n"
     "basis function with greedy centres, Carr et al. 2001,\n"
     "through constraint MLS's constraints), csrbf (compactly\n"
     "supported RBF over the points' tangent planes, Ohtake et al.\n"
     "2003) or mpu (multi-level\n"
     "partition of unity, Ohtake et al. 2003); poisson runs CGAL's Poisson\n"
     "reconstruction instead (with the parameters of CGAL's\n"
     "example; the other options do not apply). auto measures\n"
     "the noise (as 'mlsurf info' prints it) and picks apss\n"
     "for noisy input, constraint for exact samples",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.set_method(a.get(f));
     },
     [](const Run_parameters& p) { return p.method_label(); }},
    {"--rbf-kernel", "K", "function", "rbf's radial function: biharmonic (r, default),\ntriharmonic (r^3) or thin-plate (r^2 log r)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) mls(p).rbf.kernel = Rbf_options::parse_kernel(a.get(f));
     },
     [](const Run_parameters& p) { return rbf_only(p, Rbf_options::kernel_name(mls(p).rbf.kernel)); }},
    {"--rbf-accuracy", "L", "function",
     "rbf: add centres until every constraint is fitted\nwithin L (default 0.1s)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) mls(p).rbf.accuracy = Relative_length::parse(a.get(f));
     },
     [](const Run_parameters& p) { return rbf_only(p, exact(mls(p).rbf.accuracy)); }},
    {"--rbf-centres", "N", "function",
     "rbf: at most N centres (default 4000; the dense solve\ncosts N^3/3)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (!a.has(f)) return;
       const int n = a.get_int(f, 0);
       if (n < 5) throw Error("--rbf-centres needs at least 5 centres");
       mls(p).rbf.max_centres = std::size_t(n);
       mls(p).rbf.initial_centres = std::min(mls(p).rbf.initial_centres, mls(p).rbf.max_centres);
     },
     [](const Run_parameters& p) { return rbf_only(p, std::to_string(mls(p).rbf.max_centres)); }},
    {"--mpu-tolerance", "L", "function",
     "mpu: split a cell while its fit is farther than L from\na point of its ball (default 0.25s, but at least 4 x the\nnoise sigma where the input is noisy)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) mls(p).mpu.tolerance = Relative_length::parse(a.get(f));
     },
     [](const Run_parameters& p) { return mpu_only(p, exact(mls(p).mpu.tolerance)); }},
    {"--mpu-sharp-angle", "A", "function",
     "mpu: a ball whose normals fall into two or three clusters\nat least A degrees apart, and that no quadric fits, joins\none fit per cluster sharply (default 30; 0: never)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).mpu.sharp_angle = a.get_double(f, mls(p).mpu.sharp_angle); },
     [](const Run_parameters& p) { return mpu_only(p, exact(mls(p).mpu.sharp_angle)); }},
    {"--sigma-r", "X", "function", "RIMLS residual weight, x radius (default 0.5)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).rimls_sigma_r = a.get_double(f, mls(p).rimls_sigma_r); },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).rimls_sigma_r)); }},
    {"--sigma-n", "X", "function", "RIMLS normal weight (default 0.5)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).rimls_sigma_n = a.get_double(f, mls(p).rimls_sigma_n); },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).rimls_sigma_n)); }},
    {"--iterations", "N", "function", "RIMLS refits at most (default 10)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).rimls_iterations = a.get_int(f, mls(p).rimls_iterations); },
     [](const Run_parameters& p) { return mls_only(p, std::to_string(mls(p).rimls_iterations)); }},
    {"--degree", "D", "function",
     "polynomial degree 0, 1 or 2 (default: 2 for constraint,\n"
     "0 for normal, as in Shen et al.)",
     Stage::fit, [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).degree = a.get_int(f, mls(p).degree); },
     [](const Run_parameters& p) { return mls_only(p, std::to_string(mls(p).degree)); }},
    {"--weight", "W", "function", "wendland (default), gaussian (cut at 3h) or inverse", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) mls(p).weight.kind = Weight_function::parse(a.get(f));
     },
     [](const Run_parameters& p) { return mls_only(p, Weight_function::name(mls(p).weight.kind)); }},
    {"--power", "P", "function", "exponent of the inverse weight (default 2)", Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).weight.power = a.get_double(f, mls(p).weight.power); },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).weight.power)); }},
    {"--radius", "L", "function",
     "weight radius h (default 6s, but at least 7 x the noise\n"
     "sigma where the input is noisy; a value given here is\n"
     "used as is)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (!a.has(f)) return;
       mls(p).radius = Relative_length::parse(a.get(f));
       mls(p).noise_radius = 0;  // a value asked for is used as given
       p.reconstruction.wider_radii.clear();
     },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).radius)); }},
    {"", nullptr, "function", "", Stage::fit, nullptr,
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).noise_radius)); }},
    {"--wider-radii", "F,F", "function",
     "where the mesh has small handles, refit at the radius\n"
     "times each factor in turn and keep a run with fewer\n"
     "(default 1.33,1.67; 'none' fits once; none with\n"
     "--radius)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.reconstruction.wider_radii = parse_factors(a.get(f), f);
     },
     [](const Run_parameters& p) {
       std::string text;
       for (double factor : p.reconstruction.wider_radii) text += (text.empty() ? "" : ",") + exact(factor);
       return mls_only(p, text.empty() ? "none" : text);
     }},
    {"--adaptive-radius", nullptr, "function",
     "grow each point's radius up to 3x where the sampling\n"
     "is sparse (default: one radius everywhere)",
     Stage::fit, [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).adaptive_radius = a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(mls(p).adaptive_radius)); }},
    {"--epsilon", "L", "function",
     "initial constraint offset (default 0.01d, but at most\n"
     "half the radius; a value given here is used as is)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (!a.has(f)) return;
       mls(p).epsilon = Relative_length::parse(a.get(f));
       mls(p).max_epsilon_radius = 0;  // a value asked for is used as given
     },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).epsilon)); }},
    {"", nullptr, "function", "", Stage::fit, nullptr,
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).max_epsilon_radius)); }},
    {"", nullptr, "function", "", Stage::fit, nullptr,
     [](const Run_parameters& p) { return mls_only(p, std::to_string(mls(p).max_halvings)); }},
    {"--far-field-weight", "W", "function",
     "pull towards the far field where data is thin\n"
     "(default 0.1; 0: textbook MLS, see the docs)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).far_field_weight = a.get_double(f, mls(p).far_field_weight); },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).far_field_weight)); }},
    {"--no-hole-cap", nullptr, "function",
     "keep the fit's extension across holes in the sample\n"
     "(by default f is cut where the points' winding number\n"
     "falls below 1/4, farther than --hole-margin from them)\n"
     "and the outside pockets it grows inside the solid;\n"
     "without the cap a hole wider than the band lets the\n"
     "outside in, and the mesh is a shell around the data",
     Stage::fit, [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).cap_holes = !a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(!mls(p).cap_holes)); }},
    {"--no-pocket-fill", nullptr, "function",
     "keep only those pockets (by default f turns negative\n"
     "where the winding number exceeds 3/4, farther than\n"
     "--hole-margin from the data, as overlapping shells\n"
     "grow them; a winding-number query at most nodes outside)",
     Stage::fit, [](const Arguments& a, const char* f, Run_parameters& p) { mls(p).fill_pockets = !a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(!mls(p).fill_pockets)); }},
    {"--hole-margin", "L", "function",
     "no point nearer than L to the data is capped or filled\n"
     "(default 2s)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) mls(p).hole_margin = Relative_length::parse(a.get(f));
     },
     [](const Run_parameters& p) { return mls_only(p, exact(mls(p).hole_margin)); }},
    {"", nullptr, "function", "", Stage::fit, nullptr,
     [](const Run_parameters& p) { return mls_only(p, std::to_string(int(mls(p).neighbour_search))); }},
    // grid
    {"--resolution", "N", "grid",
     "cells sized so N span the longest side of the data and\n"
     "its band, or NX,NY,NZ per axis (default: about one cell\n"
     "per mean spacing, 64 to 256); the grid ends a spacing\n"
     "and a cell or two beyond the data, where it cuts the\n"
     "closure of an opening at the data's edge flat",
     Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.reconstruction.grid.resolution = Grid_options::parse_resolution(a.get(f));
     },
     [](const Run_parameters& p) {
       const std::array<int, 3>& r = p.reconstruction.grid.resolution;
       return mls_only(p, std::to_string(r[0]) + "," + std::to_string(r[1]) + "," + std::to_string(r[2]));
     }},
    {"--cell-size", "X", "grid", "absolute cell size instead of a resolution", Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       p.reconstruction.grid.cell_size = a.get_double(f, 0);
       if (a.has(f) && !(p.reconstruction.grid.cell_size > 0)) throw Error(std::string(f) + " must be positive");
     },
     [](const Run_parameters& p) { return mls_only(p, exact(p.reconstruction.grid.cell_size)); }},
    {"", nullptr, "grid", "", Stage::sample, nullptr,
     [](const Run_parameters& p) { return mls_only(p, std::to_string(p.reconstruction.grid.max_cells)); }},
    {"--align", "A", "grid", "axis (default) or pca (principal axes of the points)", Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.reconstruction.grid.alignment = Grid_options::parse_alignment(a.get(f));
     },
     [](const Run_parameters& p) { return mls_only(p, Grid_options::alignment_name(p.reconstruction.grid.alignment)); }},
    {"--dense", nullptr, "grid", "evaluate every node exactly, not just the band (reference mode)", Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.dense = a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(p.reconstruction.dense)); }},
    {"--lipschitz", "L", "grid",
     "interpolate band nodes whose sign a sparser lattice of\n"
     "exact values proves, assuming |grad f| <= L (default 2;\n"
     "0 evaluates every band node)",
     Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       p.reconstruction.lipschitz = a.get_double(f, p.reconstruction.lipschitz);
     },
     [](const Run_parameters& p) { return mls_only(p, exact(p.reconstruction.lipschitz)); }},
    // input
    {"--keep-outliers", nullptr, "input",
     "fit every point; by default the points whose 6 nearest\n"
     "neighbours lie farther than 8 x the mean such distance\n"
     "are removed first (CGAL's remove_outliers), where a\n"
     "screen of 4000 points finds any",
     Stage::fit, [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.remove_outliers = !a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(!p.reconstruction.remove_outliers)); }},
    {"--keep-stray-normals", nullptr, "input",
     "fit the file's normals as they are; by default a normal\n"
     "over 60 degrees from its neighbourhood's plane, with under\n"
     "40% of its 12 nearest in its own tangent plane but within\n"
     "40 degrees of the axis their normals share (a patch of a\n"
     "scan's per-view normals where views disagree) takes the\n"
     "plane's normal, where a screen of 4000 points finds 0.1%\n"
     "(normals from --estimate-normals are not tested)",
     Stage::fit,
     [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.replace_stray_normals = !a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(!p.reconstruction.replace_stray_normals)); }},
    {"", nullptr, "input", "", Stage::fit, nullptr,
     [](const Run_parameters& p) {
       const Outlier_options& o = p.reconstruction.outliers;
       return mls_only(p, std::to_string(o.k) + "," + exact(o.distance) + "," + std::to_string(o.screen_samples));
     }},
    // mesh
    {"--min-component", "F", "mesh", "drop components under F x the largest (default 0.1; 0 keeps all)", Stage::mesh,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       p.reconstruction.min_component = a.get_double(f, p.reconstruction.min_component);
     },
     [](const Run_parameters& p) { return mls_only(p, exact(p.reconstruction.min_component)); }},
    {"--project", nullptr, "mesh", "Newton-project vertices onto f = 0", Stage::mesh,
     [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.project = a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(p.reconstruction.project)); }},
    {"--exact-normals", nullptr, "mesh",
     "vertex normals from the gradient of f (refits f at every\n"
     "vertex) instead of differences on the grid",
     Stage::mesh, [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.exact_normals = a.has(f); },
     [](const Run_parameters& p) { return mls_only(p, yes_no(p.reconstruction.exact_normals)); }},
    {"--threads", "T", "mesh", "worker threads (default 0: all cores)", Stage::none,
     [](const Arguments& a, const char* f, Run_parameters& p) { p.reconstruction.threads = a.get_int(f, 0); },
     [](const Run_parameters& p) { return std::to_string(p.reconstruction.threads); }},
    {"--tiles", "N", "mesh",
     "fill the band in N tiles in turn, each from the sites\n"
     "near it alone: the same mesh without every site indexed\n"
     "at once (default auto: one per 125k points, at most 16;\n"
     "local fits only, not rbf, csrbf, mpu)",
     Stage::none,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (!a.has(f) || a.get(f) == "auto") return;
       p.reconstruction.band_sharing.tiles = a.get_int(f, 0);
       if (p.reconstruction.band_sharing.tiles < 1)
         throw Error("bad --tiles " + a.get(f) + ": give auto or 1 or more tiles");
     },
     [](const Run_parameters& p) {
       const int tiles = p.reconstruction.band_sharing.tiles;
       return mls_only(p, tiles ? std::to_string(tiles) : std::string("auto"));
     }},
    {"--memory-limit", "S", "mesh",
     "fail before allocating if the grid needs more than S\n"
     "(e.g. 512M, 2G), naming a resolution that fits",
     Stage::sample,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.reconstruction.memory_limit = parse_bytes(a.get(f));
     },
     [](const Run_parameters& p) { return mls_only(p, std::to_string(p.reconstruction.memory_limit)); }},
    // normals
    {"--estimate-normals", nullptr, "normals",
     "estimate and orient normals first (for files with none\n"
     "or untrusted ones)",
     Stage::normals, [](const Arguments& a, const char* f, Run_parameters& p) { p.estimate_normals = a.has(f); },
     [](const Run_parameters& p) { return yes_no(p.estimate_normals); }},
    {"--normal-method", "M", "normals", "auto (default: the jet where 12 neighbours\nsuffice, pca where the noise needs more), pca\nor jet (local quadric fit)", Stage::normals,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.normals.method = Normal_estimation_options::parse_method(a.get(f));
     },
     [](const Run_parameters& p) { return estimated_only(p, Normal_estimation_options::method_name(p.normals.method)); }},
    {"--k", "K", "normals", "neighbours per point (default 0: from the data, 12\non clean input, up to 192 on noisy)", Stage::normals,
     [](const Arguments& a, const char* f, Run_parameters& p) { p.normals.k = a.get_int(f, p.normals.k); },
     [](const Run_parameters& p) { return estimated_only(p, std::to_string(p.normals.k)); }},
    {"--orient", "O", "normals",
     "auto (default): mst, and wnnc too where the tree leaves\n"
     "over 0.2% of the points with an orientation confidence\n"
     "below 1/4 on input without noise, keeping wnnc where it\n"
     "leaves fewer than half as many;\n"
     "mst: spanning tree over the neighbour graph,\n"
     "with edges that leave the tangent planes penalised;\n"
     "cgal-mst: CGAL's mst_orient_normals; wnnc: a global\n"
     "solve by winding-number normal consistency, which gives\n"
     "the whole normal (the estimator and --k go unused),\n"
     "best on sparse samples; viewpoint: towards --viewpoint,\n"
     "a scanner position; reference: agree with the file's\n"
     "own normals; none",
     Stage::normals,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.normals.orientation = Normal_estimation_options::parse_orientation(a.get(f));
     },
     [](const Run_parameters& p) {
       return estimated_only(p, Normal_estimation_options::orientation_name(p.normals.orientation));
     }},
    {"--viewpoint", "X,Y,Z", "normals", "the scanner position of --orient viewpoint", Stage::normals,
     [](const Arguments& a, const char* f, Run_parameters& p) {
       if (a.has(f)) p.normals.viewpoint = parse_point(a.get(f), f);
     },
     [](const Run_parameters& p) { return estimated_only(p, exact(p.normals.viewpoint)); }},
};

bool is_normal_estimator(const Run_option& o) { return o.stage == Stage::normals && o.flag != std::string("--estimate-normals"); }

// `mlsurf normals` calls the estimator --method, reconstruct --normal-method.
const char* normal_flag(const Run_option& o, const char* method_flag) {
  return o.flag == std::string("--normal-method") ? method_flag : o.flag;
}

// The viewpoint orientation has no default position worth guessing.
void require_viewpoint(const Normal_estimation_options& o, const Arguments& args, const char* flag) {
  if (o.orientation == Normal_estimation_options::Orientation::viewpoint && !args.has(flag))
    throw Error("--orient viewpoint needs " + std::string(flag) + " X,Y,Z");
}

std::string help_entry(const std::string& flag_and_argument, const char* help) {
  constexpr std::size_t column = 19;  // the help starts 21 characters in
  std::string out = "  " + flag_and_argument;
  out += flag_and_argument.size() < column ? std::string(column - flag_and_argument.size(), ' ') : "  ";
  for (const char* c = help; *c; ++c) out += *c == '\n' ? "\n" + std::string(column + 2, ' ') : std::string(1, *c);
  return out + "\n";
}

std::string flag_and_argument(const Run_option& o, const char* flag) {
  return o.argument ? std::string(flag) + " " + o.argument : std::string(flag);
}

}  // namespace

const std::vector<Run_option>& run_options() { return table; }

std::set<std::string> run_value_options() {
  std::set<std::string> names;
  for (const Run_option& o : table)
    if (*o.flag && o.argument) names.insert(o.flag);
  return names;
}

std::set<std::string> run_flags() {
  std::set<std::string> names;
  for (const Run_option& o : table)
    if (*o.flag && !o.argument) names.insert(o.flag);
  return names;
}

Run_parameters parse_run_parameters(const Arguments& args) {
  Run_parameters p;
  for (const Run_option& o : table)
    if (o.set) o.set(args, o.flag, p);
  require_viewpoint(p.normals, args, "--viewpoint");
  p.reconstruction.validate();
  p.normals.validate();
  return p;
}

std::set<std::string> normal_value_options(const char* method_flag) {
  std::set<std::string> names;
  for (const Run_option& o : table)
    if (is_normal_estimator(o)) names.insert(normal_flag(o, method_flag));
  return names;
}

Normal_estimation_options parse_normal_options(const Arguments& args, const char* method_flag) {
  Run_parameters p;
  for (const Run_option& o : table)
    if (is_normal_estimator(o)) o.set(args, normal_flag(o, method_flag), p);
  require_viewpoint(p.normals, args, "--viewpoint");
  p.normals.validate();
  return p.normals;
}

std::string run_options_help() {
  std::string out, section;
  for (const Run_option& o : table) {
    if (!*o.flag) continue;
    if (section != o.section) out += (section = o.section) + ":\n";
    out += help_entry(flag_and_argument(o, o.flag), o.help);
  }
  return out;
}

std::string normal_options_help(const char* method_flag) {
  std::string out;
  for (const Run_option& o : table)
    if (is_normal_estimator(o))
      out += help_entry(flag_and_argument(o, normal_flag(o, method_flag)), o.help);
  return out;
}

int first_changed_stage(const Run_parameters& a, const Run_parameters& b) {
  int first = stage_count;
  for (const Run_option& o : table)
    if (o.stage != Stage::none && int(o.stage) < first && o.value(a) != o.value(b)) first = int(o.stage);
  return first;
}

std::string run_options_json(const Run_parameters& parameters, int indent) {
  std::string out = "{";
  const std::string pad(std::size_t(indent), ' ');
  bool first = true;
  for (const Run_option& o : table) {
    const std::string value = o.value(parameters);
    if (!*o.flag || value.empty()) continue;
    out += (first ? "\n" : ",\n") + pad + "\"" + std::string(o.flag + 2) + "\": \"" + value + "\"";
    first = false;
  }
  return out + "\n" + std::string(std::size_t(std::max(indent - 2, 0)), ' ') + "}";
}

}  // namespace mlsurf::cli
