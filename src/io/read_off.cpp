// OFF / NOFF / COFF / CNOFF reader (geomview's vertex layout: x y z [n] [c]).
#include "raw_geometry.h"
#include "text_reader.h"

namespace mlsurf::internal {

namespace {

// Reads the numbers of one line into `out`; returns how many were read.
template <std::size_t N>
std::size_t read_doubles(std::string_view line, std::array<double, N>& out, const Text_reader& reader) {
  std::size_t n = 0;
  for (; n < N; ++n) {
    std::string_view token = next_token(line);
    if (token.empty()) break;
    if (!parse_number(token, out[n])) reader.fail(excerpt(token) + " is not a number");
  }
  return n;
}

}  // namespace

Raw_geometry read_off(const std::string& path, std::string_view text) {
  Text_reader reader(path, text);
  std::string_view line;
  if (!reader.next(line)) throw Error(path + ": empty file, expected an OFF header");

  std::string_view header = next_token(line);
  bool has_normals = false;
  if (header == "NOFF" || header == "CNOFF" || header == "NCOFF") {
    has_normals = true;
  } else if (header != "OFF" && header != "COFF") {
    reader.fail("expected an OFF, NOFF, COFF or CNOFF header, found " + excerpt(header));
  }
  // The counts stand on the header line or on the next line with content.
  if (Text_reader::trim(line).empty() && !reader.next(line)) reader.fail("missing the vertex and face counts");
  std::size_t counts[3] = {0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    std::string_view token = next_token(line);
    if (!parse_number(token, counts[i]))
      reader.fail("expected the vertex and face counts, found " + excerpt(token));
  }
  const std::size_t n_vertices = counts[0], n_faces = counts[1];
  const std::size_t left = text.size() - reader.offset();
  check_count_fits(path, reader.line_number(), "vertices", n_vertices, 6, left);
  check_count_fits(path, reader.line_number(), "faces", n_faces, 2, left);

  Raw_geometry g;
  g.points.reserve(n_vertices);
  if (has_normals) g.normals.reserve(n_vertices);
  const std::size_t wanted = has_normals ? 6 : 3;
  for (std::size_t i = 0; i < n_vertices; ++i) {
    if (!reader.next(line))
      reader.fail("truncated: the header announces " + std::to_string(n_vertices) + " vertices, found " +
                  std::to_string(i));
    std::array<double, 6> v{};
    if (read_doubles(line, v, reader) < wanted)
      reader.fail("vertex " + std::to_string(i) + " needs " + std::to_string(wanted) + " numbers");
    g.points.emplace_back(v[0], v[1], v[2]);
    if (has_normals) g.normals.emplace_back(v[3], v[4], v[5]);
  }
  std::vector<std::uint32_t> ids;
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (!reader.next(line))
      reader.fail("truncated: the header announces " + std::to_string(n_faces) + " faces, found " +
                  std::to_string(f));
    std::size_t n = 0;
    std::string_view token = next_token(line);
    if (!parse_number(token, n)) reader.fail("face " + std::to_string(f) + " must start with its vertex count");
    ids.clear();
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t id = 0;
      token = next_token(line);
      if (!parse_number(token, id)) break;  // dummy faces (`1 2 3`) are allowed; only meshes need them whole
      ids.push_back(id);
    }
    if (ids.size() == n) append_fan(ids.data(), ids.size(), g.triangles);
  }
  return g;
}

void append_fan(const std::uint32_t* ids, std::size_t n, std::vector<std::array<std::uint32_t, 3>>& triangles) {
  for (std::size_t k = 2; k < n; ++k) triangles.push_back({ids[0], ids[k - 1], ids[k]});
}

void check_count_fits(const std::string& path, std::size_t line, const char* what, std::size_t count,
                      std::size_t min_bytes, std::size_t bytes_left) {
  if (count > bytes_left / min_bytes + 1)
    throw Error(path + ":" + std::to_string(line) + ": the header announces " + std::to_string(count) + " " + what +
                ", more than the " + std::to_string(bytes_left) + " remaining bytes can hold (corrupt header?)");
}

}  // namespace mlsurf::internal
