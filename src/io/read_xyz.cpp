// XYZ reader: one point a line, `x y z` or `x y z nx ny nz`.
#include "raw_geometry.h"
#include "text_reader.h"

namespace mlsurf::internal {

Raw_geometry read_xyz(const std::string& path, std::string_view text) {
  Text_reader reader(path, text);
  Raw_geometry g;
  std::size_t columns = 0;
  std::string_view line;
  while (reader.next(line)) {
    double v[7];
    std::size_t n = 0;
    for (std::string_view token = next_token(line); !token.empty(); token = next_token(line)) {
      if (n == 6) reader.fail("more than 6 columns; expected 'x y z' or 'x y z nx ny nz'");
      if (!parse_number(token, v[n++])) reader.fail(excerpt(token) + " is not a number");
    }
    if (n != 3 && n != 6) reader.fail(std::to_string(n) + " columns; expected 'x y z' or 'x y z nx ny nz'");
    if (columns == 0) columns = n;
    if (n != columns)
      reader.fail(std::to_string(n) + " columns where earlier lines have " + std::to_string(columns));
    g.points.emplace_back(v[0], v[1], v[2]);
    if (n == 6) g.normals.emplace_back(v[3], v[4], v[5]);
  }
  return g;
}

}  // namespace mlsurf::internal
