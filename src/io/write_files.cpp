// Mesh and point writers; every file goes through a temporary name and a rename.
#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include "raw_geometry.h"
#include <mlsurf/internal/unfinished_outputs.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace mlsurf {

namespace {

template <class T>
void put(std::string& out, T value) {
  static_assert(sizeof(T) == 8 || sizeof(T) == 4 || sizeof(T) == 1, "PLY writer stores 64-, 32- and 8-bit values");
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86 and arm64 Linux are little-endian, as the header says
  out.append(bytes, sizeof(T));
}

// "x y z [nx ny nz]" vertex lines, then "3 a b c" face lines: the body
// that OFF and ascii PLY share.
void put_text_body(std::ostringstream& s, const Triangle_mesh& m) {
  const bool normals = !m.normals.empty();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    s << m.vertices[i].x() << ' ' << m.vertices[i].y() << ' ' << m.vertices[i].z();
    if (normals) s << ' ' << m.normals[i].x() << ' ' << m.normals[i].y() << ' ' << m.normals[i].z();
    s << '\n';
  }
  for (const auto& t : m.triangles) s << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

std::string mesh_as_off(const Triangle_mesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << (m.normals.empty() ? "OFF\n" : "NOFF\n") << m.vertices.size() << ' ' << m.triangles.size() << " 0\n";
  put_text_body(s, m);
  return s.str();
}

std::string mesh_as_obj(const Triangle_mesh& m) {
  std::ostringstream s;
  s.precision(17);
  const bool normals = !m.normals.empty();
  for (const Point& p : m.vertices) s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Vector& n : m.normals) s << "vn " << n.x() << ' ' << n.y() << ' ' << n.z() << '\n';
  for (const auto& t : m.triangles) {
    s << 'f';
    for (std::uint32_t v : t) {
      s << ' ' << v + 1;
      if (normals) s << "//" << v + 1;
    }
    s << '\n';
  }
  return s.str();
}

std::string ply_header(const char* format, std::size_t n_vertices, bool normals, bool colors, std::size_t n_faces,
                       bool with_faces, const char* coordinate_type, bool view_ids = false) {
  std::ostringstream s;
  s << "ply\nformat " << format << " 1.0\ncomment written by mlsurf\nelement vertex " << n_vertices << '\n';
  for (const char* c : {"x", "y", "z"}) s << "property " << coordinate_type << ' ' << c << '\n';
  if (normals)
    for (const char* c : {"nx", "ny", "nz"}) s << "property " << coordinate_type << ' ' << c << '\n';
  if (colors)
    for (const char* c : {"red", "green", "blue"}) s << "property uchar " << c << '\n';
  if (view_ids) s << "property int view\n";
  if (with_faces) s << "element face " << n_faces << "\nproperty list uchar int vertex_indices\n";
  s << "end_header\n";
  return s.str();
}

// Whether binary PLY's float holds these points faithfully: to 2^-24 of
// each coordinate's magnitude, which is a millionth of their extent or
// better where no coordinate exceeds 16 extents (data far from the origin
// for its size, such as georeferenced scans, needs double), and in float's
// normal range (beyond it: inf, or denormals that merge vertices).
bool float_holds(const std::vector<Point>& points) {
  if (points.empty()) return true;
  double lo[3], hi[3], largest = 0;
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = points[0][c];
  for (const Point& p : points)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
      largest = std::max(largest, std::abs(p[c]));
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (largest == 0) return true;
  return largest <= double(std::numeric_limits<float>::max()) / 2 && largest <= 16 * extent &&
         extent >= 1e6 * double(std::numeric_limits<float>::min());
}

// Binary coordinates: float where it holds the points, else double.
template <class Value>
void put_coordinates(std::string& out, const Point& p) {
  for (int c = 0; c < 3; ++c) put(out, Value(p[c]));
}

std::string mesh_as_ply(const Triangle_mesh& m, bool ascii) {
  const bool normals = !m.normals.empty();
  if (ascii) {
    std::ostringstream s;
    s.precision(17);
    s << ply_header("ascii", m.vertices.size(), normals, false, m.triangles.size(), true, "double");
    put_text_body(s, m);
    return s.str();
  }
  const bool doubles = !float_holds(m.vertices);
  std::string out = ply_header("binary_little_endian", m.vertices.size(), normals, false, m.triangles.size(), true,
                               doubles ? "double" : "float");
  out.reserve(out.size() + m.vertices.size() * (doubles ? 48 : 24) + m.triangles.size() * 13);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if (doubles) {
      put_coordinates<double>(out, m.vertices[i]);
      if (normals)
        for (int c = 0; c < 3; ++c) put(out, double(m.normals[i][c]));
      continue;
    }
    put_coordinates<float>(out, m.vertices[i]);
    if (normals)
      for (int c = 0; c < 3; ++c) put(out, float(m.normals[i][c]));
  }
  for (const auto& t : m.triangles) {
    put(out, std::uint8_t(3));
    for (std::uint32_t v : t) put(out, std::int32_t(v));
  }
  return out;
}

// The binary PLY of a point cloud: float coordinates, then normals, colours
// and view ids where given.
std::string points_as_ply(const std::vector<Point>& points, const std::vector<Vector>& normals,
                          const std::vector<Rgb>& colors, const std::vector<std::int32_t>& view_ids) {
  const bool doubles = !float_holds(points);
  std::string out = ply_header("binary_little_endian", points.size(), !normals.empty(), !colors.empty(), 0, false,
                               doubles ? "double" : "float", !view_ids.empty());
  out.reserve(out.size() + points.size() * (normals.empty() ? 12 : 24) * (doubles ? 2 : 1) + colors.size() * 3 +
              view_ids.size() * 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (doubles) put_coordinates<double>(out, points[i]);
    else put_coordinates<float>(out, points[i]);
    if (!normals.empty())
      for (int c = 0; c < 3; ++c) {
        if (doubles) put(out, double(normals[i][c]));
        else put(out, float(normals[i][c]));
      }
    if (!colors.empty())
      for (std::uint8_t c : colors[i]) put(out, c);
    if (!view_ids.empty()) put(out, view_ids[i]);
  }
  return out;
}

// "x y z [nx ny nz]" per line, as read_points() reads .xyz, .pts and .txt.
std::string points_as_xyz(const Triangle_mesh& cloud) {
  std::ostringstream s;
  s.precision(17);
  put_text_body(s, cloud);
  return s.str();
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  // Unique per call, not only per process: threads may write one path at once
  // (the last rename wins, and each file is whole).
  static std::atomic<unsigned long> calls{0};
  const std::string temporary = path + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(calls++);
  const internal::Unfinished_output unfinished(temporary);  // a signal from here on removes it
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot create the file (" + std::strerror(errno) + "); is the folder writable?");
    out.write(content.data(), std::streamsize(content.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw Error(path + ": write failed (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Error(path + ": cannot move the finished file into place (" + reason + ")");
  }
}

bool is_mesh_path(const std::string& path) {
  const std::string ext = internal::lower_extension(path);
  return ext == "off" || ext == "obj" || ext == "ply";
}

void write_mesh(const std::string& path, const Triangle_mesh& mesh, bool ascii) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size())
    throw Error(path + ": the mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                std::to_string(mesh.vertices.size()) + " vertices");
  const std::string ext = internal::lower_extension(path);
  if (ext == "off") write_file_atomically(path, mesh_as_off(mesh));
  else if (ext == "obj") write_file_atomically(path, mesh_as_obj(mesh));
  else if (ext == "ply") write_file_atomically(path, mesh_as_ply(mesh, ascii));
  else throw Error(path + ": unknown mesh format '." + ext + "'; use .off, .obj or .ply");
}

bool is_point_path(const std::string& path, bool with_colours) {
  const std::string ext = internal::lower_extension(path);
  if (with_colours) return ext == "ply";
  return ext == "ply" || ext == "off" || ext == "xyz" || ext == "pts" || ext == "txt";
}

void write_points(const std::string& path, const std::vector<Point>& points, const std::vector<Vector>& normals,
                  const std::vector<Rgb>& colors, const std::vector<std::int32_t>& view_ids) {
  for (std::size_t size : {normals.size(), colors.size(), view_ids.size()})
    if (size != 0 && size != points.size())
      throw Error(path + ": normals, colours and view ids must be empty or one per point");
  const std::string ext = internal::lower_extension(path);
  if (ext == "ply") {
    write_file_atomically(path, points_as_ply(points, normals, colors, view_ids));
    return;
  }
  if (!is_point_path(path))
    throw Error(path + ": unknown point format '." + ext + "'; use .ply, .xyz (or .pts, .txt) or .off");
  if (!colors.empty()) throw Error(path + ": coloured points need .ply");
  if (!view_ids.empty()) throw Error(path + ": view ids need .ply");
  Triangle_mesh cloud;  // no triangles: the OFF and xyz text bodies are its vertex lines
  cloud.vertices = points;
  cloud.normals = normals;
  write_file_atomically(path, ext == "off" ? mesh_as_off(cloud) : points_as_xyz(cloud));
}

}  // namespace mlsurf
