// Format dispatch and validation for the readers.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/point_cloud.h>

#include "raw_geometry.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace mlsurf {

namespace {

// A regular file in one read into a string of its size: streaming it into
// an ostringstream reallocated and copied it as it grew (hound.off's 1.1 MB:
// 17 → 14 ms to load). Pipes and other streams are still streamed.
std::string read_whole_file(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  // A device or a socket can send without end (/dev/urandom, /dev/zero);
  // a pipe is read, up to a bound.
  if (std::filesystem::is_character_file(status) || std::filesystem::is_block_file(status) ||
      std::filesystem::is_socket(status))
    throw Error(path + ": is a device or a socket, not a file; save the points to a file first");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file (does it exist, and is it readable?)");
  if (!std::filesystem::is_regular_file(status)) {
    constexpr std::size_t most_from_a_stream = std::size_t(4) << 30;
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
      text.append(chunk, std::size_t(in.gcount()));
      if (text.size() > most_from_a_stream)
        throw Error(path + ": the stream sent more than 4 GiB without ending; save the points to a file first");
    }
    if (in.bad()) throw Error(path + ": read error");
    return text;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw Error(path + ": cannot tell the file's size: " + error.message());
  std::string text(std::size_t(size), '\0');
  if (!in.read(text.data(), std::streamsize(size))) throw Error(path + ": read error (did the file shrink?)");
  return text;
}

using Reader = internal::Raw_geometry (*)(const std::string&, std::string_view);

// The reader of path's format, from its name alone.
Reader reader_for(const std::string& path) {
  const std::string ext = internal::lower_extension(path);
  if (ext.empty())
    throw Error(path + ": no file extension to tell the format; mlsurf reads .off, .obj, .ply and .xyz (.pts, .txt)");
  if (ext == "off") return internal::read_off;
  if (ext == "obj") return internal::read_obj;
  if (ext == "ply") return internal::read_ply;
  if (ext == "xyz" || ext == "pts" || ext == "txt") return internal::read_xyz;
  throw Error(path + ": unknown format '." + ext + "'; mlsurf reads .off, .obj, .ply and .xyz (.pts, .txt)");
}

}  // namespace

namespace internal {

Raw_geometry parse_geometry(const std::string& path, std::string_view text) {
  Raw_geometry g = reader_for(path)(path, text);
  if (g.points.empty()) throw Error(path + ": the file holds no points");
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const Point& p = g.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error(path + ": point " + std::to_string(i) + " has a NaN or infinite coordinate; fix or remove it");
  }
  return g;
}

Point_cloud parse_points(const std::string& path, std::string_view text) {
  Raw_geometry g = parse_geometry(path, text);  // finite coordinates, normals one per point or none
  return make_point_cloud(std::move(g.points), std::move(g.normals));
}

Triangle_mesh parse_mesh(const std::string& path, std::string_view text) {
  Raw_geometry g = parse_geometry(path, text);
  for (const auto& t : g.triangles)
    for (std::uint32_t v : t)
      if (v >= g.points.size())
        throw Error(path + ": a face uses vertex " + std::to_string(v) + " but there are only " +
                    std::to_string(g.points.size()) + " vertices");
  Triangle_mesh mesh;
  mesh.vertices = std::move(g.points);
  mesh.triangles = std::move(g.triangles);
  return mesh;
}

}  // namespace internal

namespace {

// The whole file, once it is known to be a file of a format mlsurf reads.
std::string read_input(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw Error(path + ": is a directory, not a file");
  reader_for(path);  // an unknown format is refused before the file is read
  return read_whole_file(path);
}

}  // namespace

Point_cloud read_points(const std::string& path) { return internal::parse_points(path, read_input(path)); }

Triangle_mesh read_mesh(const std::string& path) { return internal::parse_mesh(path, read_input(path)); }

namespace internal {

std::string lower_extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace internal

}  // namespace mlsurf
