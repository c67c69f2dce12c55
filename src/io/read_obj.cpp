// Wavefront OBJ reader: `v` and `vn` lines, polygons from `f` lines.
#include "raw_geometry.h"
#include "text_reader.h"

namespace mlsurf::internal {

namespace {

Point read_triple(std::string_view rest, const Text_reader& reader, const char* what) {
  double v[3];
  for (double& x : v) {
    std::string_view token = next_token(rest);
    if (!parse_number(token, x)) reader.fail(std::string(what) + " needs three numbers");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

Raw_geometry read_obj(const std::string& path, std::string_view text) {
  Text_reader reader(path, text);
  Raw_geometry g;
  std::vector<Vector> vn;
  std::vector<std::uint32_t> ids;
  std::string_view line;
  while (reader.next(line)) {
    std::string_view tag = next_token(line);
    if (tag == "v") {
      g.points.push_back(read_triple(line, reader, "a 'v' line"));
    } else if (tag == "vn") {
      vn.push_back(read_triple(line, reader, "a 'vn' line") - CGAL::ORIGIN);
    } else if (tag == "f") {
      ids.clear();
      for (std::string_view token = next_token(line); !token.empty(); token = next_token(line)) {
        long long id = 0;
        std::string_view index = token.substr(0, token.find('/'));
        if (!parse_number(index, id) || id == 0) reader.fail("bad face index " + excerpt(token));
        // Negative indices count back from the last vertex read so far.
        long long resolved = id > 0 ? id - 1 : static_cast<long long>(g.points.size()) + id;
        if (resolved < 0) reader.fail("face index " + excerpt(token) + " is before the first vertex");
        ids.push_back(static_cast<std::uint32_t>(resolved));
      }
      append_fan(ids.data(), ids.size(), g.triangles);
    }
  }
  if (!vn.empty()) {
    if (vn.size() != g.points.size())
      throw Error(path + ": " + std::to_string(g.points.size()) + " 'v' lines but " + std::to_string(vn.size()) +
                  " 'vn' lines; normals are paired with points by order, so the counts must match");
    g.normals = std::move(vn);
  }
  return g;
}

}  // namespace mlsurf::internal
