// CGAL's Poisson reconstruction in a child process, returning a mesh and report.
#include <mlsurf/error.h>
#include <mlsurf/internal/peak_memory.h>
#include <mlsurf/poisson.h>
#include <mlsurf/internal/statistics.h>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/make_surface_mesh.h>
#include <Eigen/Core>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace mlsurf {

void Poisson_options::validate() const {
  if (!(sm_angle > 0 && sm_angle < 60)) throw Error("the Poisson mesher's angle must be in (0, 60) degrees");
  if (!(sm_radius > 0) || !(sm_distance > 0)) throw Error("the Poisson mesher's radius and distance must be positive");
}

namespace {

using Point_with_normal = std::pair<Point, Vector>;
using Poisson = CGAL::Poisson_reconstruction_function<Epick>;
using Tr = CGAL::Surface_mesh_default_triangulation_3;
using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
using Surface = CGAL::Implicit_surface_3<Epick, Poisson>;

// Runs in the child: the whole CGAL pipeline, the mesh written to `fd`.
int poisson_child(const Point_cloud& cloud, const Poisson_options& o, int fd) {
  Eigen::setNbThreads(1);  // no OpenMP in a forked child
  std::vector<Point_with_normal> points;
  for (std::size_t i = 0; i < cloud.size(); ++i) points.emplace_back(cloud.points[i], cloud.normals[i]);
  const auto point_map = CGAL::First_of_pair_property_map<Point_with_normal>();
  const auto normal_map = CGAL::Second_of_pair_property_map<Point_with_normal>();
  Poisson function(points.begin(), points.end(), point_map, normal_map);
  if (!function.compute_implicit_function()) return 3;
  const double spacing =
      CGAL::compute_average_spacing<CGAL::Sequential_tag>(points, 6, CGAL::parameters::point_map(point_map));
  const Point inner = function.get_inner_point();
  const double radius = 5.0 * std::sqrt(function.bounding_sphere().squared_radius());
  const double dichotomy = o.sm_distance * spacing / 1000.0;
  const Surface surface(function, Epick::Sphere_3(inner, radius * radius), dichotomy / radius);
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(o.sm_angle, o.sm_radius * spacing, o.sm_distance * spacing);
  Tr triangulation;
  C2t3 complex(triangulation);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_with_boundary_tag());
  CGAL::Surface_mesh<Point> mesh;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, mesh);
  std::vector<double> buffer;
  buffer.push_back(double(mesh.number_of_vertices()));
  buffer.push_back(double(mesh.number_of_faces()));
  for (auto v : mesh.vertices())
    for (int c = 0; c < 3; ++c) buffer.push_back(mesh.point(v)[c]);
  for (auto f : mesh.faces())
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) buffer.push_back(double(v.idx()));
  const char* bytes = reinterpret_cast<const char*>(buffer.data());
  std::size_t left = buffer.size() * sizeof(double);
  while (left > 0) {
    const ssize_t written = ::write(fd, bytes, left);
    if (written <= 0) return 4;
    bytes += written, left -= std::size_t(written);
  }
  return 0;
}

}  // namespace

Reconstruction reconstruct_poisson(const Point_cloud& cloud, const Poisson_options& options) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const Point_index index(cloud.points);
  const Cloud_statistics stats = compute_statistics(cloud, index);
  require_reconstructible(cloud, stats, true);
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw Error("Poisson: cannot create a pipe");
  const pid_t child = ::fork();
  if (child < 0) throw Error("Poisson: cannot start the worker process");
  if (child == 0) {
    ::close(pipe_fd[0]);
    int code = 5;
    try {
      code = poisson_child(cloud, options, pipe_fd[1]);
    } catch (...) {
      code = 6;  // CGAL's failure behaviour throws on a failed check
    }
    ::close(pipe_fd[1]);
    ::_exit(code);
  }
  ::close(pipe_fd[1]);
  std::vector<char> data;
  char chunk[65536];
  for (ssize_t n; (n = ::read(pipe_fd[0], chunk, sizeof chunk)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    data.insert(data.end(), chunk, chunk + n);
  }
  ::close(pipe_fd[0]);
  int status = 0;
  struct rusage usage {};
  while (::wait4(child, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw Error(std::string("CGAL's Poisson reconstruction crashed on this input (") + ::strsignal(WTERMSIG(status)) +
                "); it is known to fail on small or flat clouds. Use an MLS method instead");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("CGAL's Poisson reconstruction failed on this input (code " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                ", 3: the Poisson solve failed, 6: a CGAL check failed)");
  std::vector<double> numbers(data.size() / sizeof(double));
  std::memcpy(numbers.data(), data.data(), numbers.size() * sizeof(double));
  if (numbers.size() < 2) throw Error("CGAL's Poisson reconstruction returned nothing");
  const std::size_t nv = std::size_t(numbers[0]), nf = std::size_t(numbers[1]);
  if (numbers.size() != 2 + 3 * nv + 3 * nf) throw Error("CGAL's Poisson reconstruction returned a truncated mesh");
  Reconstruction result;
  for (std::size_t i = 0; i < nv; ++i) result.mesh.vertices.emplace_back(numbers[2 + 3 * i], numbers[3 + 3 * i], numbers[4 + 3 * i]);
  for (std::size_t f = 0; f < nf; ++f) {
    const double* t = &numbers[2 + 3 * nv + 3 * f];
    result.mesh.triangles.push_back({std::uint32_t(t[0]), std::uint32_t(t[1]), std::uint32_t(t[2])});
  }
  Reconstruction_report& r = result.report;
  r.method = "poisson";
  r.points = cloud.size();
  r.mean_spacing = stats.mean_spacing;
  r.diagonal = stats.diagonal;
  r.stages.push_back({"poisson", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  r.topology = analyze_topology(result.mesh);
  r.peak_memory_bytes = std::max(peak_memory_bytes(), std::size_t(usage.ru_maxrss) * 1024);  // ru_maxrss is in kB
  return result;
}

}  // namespace mlsurf
