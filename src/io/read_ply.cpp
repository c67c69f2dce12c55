// PLY reader: ascii, binary_little_endian and binary_big_endian bodies.
#include "raw_geometry.h"
#include "text_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mlsurf::internal {

namespace {

enum class Ply_type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::size_t size_of(Ply_type t) {
  switch (t) {
    case Ply_type::int8: case Ply_type::uint8: return 1;
    case Ply_type::int16: case Ply_type::uint16: return 2;
    case Ply_type::int32: case Ply_type::uint32: case Ply_type::float32: return 4;
    case Ply_type::float64: return 8;
  }
  return 1;
}

bool parse_type(std::string_view name, Ply_type& t) {
  static const std::pair<const char*, Ply_type> names[] = {
      {"char", Ply_type::int8},     {"int8", Ply_type::int8},       {"uchar", Ply_type::uint8},
      {"uint8", Ply_type::uint8},   {"short", Ply_type::int16},     {"int16", Ply_type::int16},
      {"ushort", Ply_type::uint16}, {"uint16", Ply_type::uint16},   {"int", Ply_type::int32},
      {"int32", Ply_type::int32},   {"uint", Ply_type::uint32},     {"uint32", Ply_type::uint32},
      {"float", Ply_type::float32}, {"float32", Ply_type::float32}, {"double", Ply_type::float64},
      {"float64", Ply_type::float64}};
  for (const auto& [n, type] : names)
    if (name == n) { t = type; return true; }
  return false;
}

struct Property {
  std::string name;
  Ply_type type = Ply_type::float32;
  bool is_list = false;
  Ply_type count_type = Ply_type::uint8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
  std::size_t min_record_bytes() const {
    std::size_t n = 0;
    for (const auto& p : properties) n += p.is_list ? size_of(p.count_type) : size_of(p.type);
    return n;
  }
};

enum class Encoding { ascii, little, big };

// Reads scalar values from the body, whatever its encoding.
class Body_reader {
 public:
  Body_reader(const std::string& path, std::string_view text, std::size_t offset, Encoding encoding,
              std::size_t header_lines)
      : path_(path), encoding_(encoding), bytes_(text.substr(offset)), lines_(path, text.substr(offset), false) {
    line_base_ = header_lines;
  }

  // Called at the start of each element record (one line in ascii).
  void begin_record(const char* element, std::size_t index) {
    element_ = element;
    index_ = index;
    if (encoding_ != Encoding::ascii) return;
    if (!lines_.next(line_))
      fail("truncated: the header announces more " + excerpt(element) + " records than the file holds");
  }

  double read(Ply_type t) {
    if (encoding_ == Encoding::ascii) {
      std::string_view token = next_token(line_);
      double v = 0;
      if (token.empty()) fail("too few values");
      if (!parse_number(token, v)) fail(excerpt(token) + " is not a number");
      return v;
    }
    std::size_t n = size_of(t);
    if (pos_ + n > bytes_.size())
      fail("truncated: the file ends inside " + element_ + " " + std::to_string(index_));
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    if (encoding_ == Encoding::big) std::reverse(b, b + n);
    switch (t) {
      case Ply_type::int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case Ply_type::uint8: return b[0];
      case Ply_type::int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Ply_type::uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Ply_type::int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Ply_type::uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Ply_type::float32: { float v; std::memcpy(&v, b, 4); return v; }
      case Ply_type::float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  std::size_t bytes_left() const { return bytes_.size() - pos_; }
  bool ascii() const { return encoding_ == Encoding::ascii; }

  [[noreturn]] void fail(const std::string& what) const {
    std::string where = path_;
    if (encoding_ == Encoding::ascii) where += ":" + std::to_string(line_base_ + lines_.line_number());
    throw Error(where + ": " + what + (element_.empty() ? "" : " (" + element_ + " " + std::to_string(index_) + ")"));
  }

 private:
  const std::string& path_;
  Encoding encoding_;
  std::string_view bytes_;
  std::size_t pos_ = 0;
  Text_reader lines_;
  std::string_view line_;
  std::size_t line_base_ = 0;
  std::string element_;
  std::size_t index_ = 0;
};

}  // namespace

Raw_geometry read_ply(const std::string& path, std::string_view text) {
  Text_reader header(path, text, false);
  std::string_view line;
  if (!header.next(line) || line != "ply") throw Error(path + ":1: not a PLY file (the first line must be 'ply')");
  Encoding encoding = Encoding::ascii;
  bool have_format = false;
  std::vector<Element> elements;
  for (;;) {
    if (!header.next(line)) header.fail("truncated header: no 'end_header' line");
    std::string_view keyword = next_token(line);
    if (keyword == "end_header") break;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string_view f = next_token(line);
      if (f == "ascii") encoding = Encoding::ascii;
      else if (f == "binary_little_endian") encoding = Encoding::little;
      else if (f == "binary_big_endian") encoding = Encoding::big;
      else header.fail("unknown PLY format " + excerpt(f));
      have_format = true;
    } else if (keyword == "element") {
      Element e;
      e.name = printable(next_token(line));  // names reach error messages
      if (!parse_number(next_token(line), e.count)) header.fail("bad element count");
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) header.fail("'property' before any 'element'");
      Property p;
      std::string_view type = next_token(line);
      if (type == "list") {
        p.is_list = true;
        if (!parse_type(next_token(line), p.count_type)) header.fail("unknown list count type");
        type = next_token(line);
      }
      if (!parse_type(type, p.type)) header.fail("unknown property type " + excerpt(type));
      p.name = printable(next_token(line));
      elements.back().properties.push_back(std::move(p));
    } else {
      header.fail("unexpected header line starting with " + excerpt(keyword));
    }
  }
  if (!have_format) header.fail("the header has no 'format' line");

  Body_reader body(path, text, header.offset(), encoding, header.line_number());
  Raw_geometry g;
  bool found_vertices = false;
  for (const Element& e : elements) {
    const std::size_t min_bytes = body.ascii() ? 2 : std::max<std::size_t>(1, e.min_record_bytes());
    check_count_fits(path, header.line_number(), (excerpt(e.name) + " records").c_str(), e.count, min_bytes,
                     body.bytes_left());
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const std::string& n = e.properties[k].name;
      for (int c = 0; c < 3; ++c) {
        if (n == std::string(1, char('x' + c))) xyz[c] = int(k);
        if (n == std::string("n") + char('x' + c)) nxyz[c] = int(k);
      }
      if (n == "vertex_indices" || n == "vertex_index") indices = int(k);
    }
    if (is_vertex) {
      if (found_vertices)
        throw Error(path + ": a second 'vertex' element; mlsurf reads PLY files with one (merge them first)");
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) throw Error(path + ": the vertex element lacks x, y or z");
      for (const int k : {xyz[0], xyz[1], xyz[2], nxyz[0], nxyz[1], nxyz[2]})
        if (k >= 0 && e.properties[std::size_t(k)].is_list)
          throw Error(path + ": vertex property " + excerpt(e.properties[std::size_t(k)].name) +
                      " is a list; a coordinate or normal component must be a scalar (float or double)");
      found_vertices = true;
      g.points.reserve(e.count);
    }
    const bool has_normals = is_vertex && nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
    if (has_normals) g.normals.reserve(e.count);
    std::vector<double> values(e.properties.size());
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < e.count; ++i) {
      body.begin_record(e.name.c_str(), i);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          values[k] = body.read(p.type);
          continue;
        }
        double count = body.read(p.count_type);
        // a whole number (a float type can hold NaN or 2.5) in 0..1e6
        if (!(count >= 0 && count <= 1e6) || count != std::floor(count)) body.fail("bad list length");
        ids.clear();
        for (std::size_t j = 0; j < std::size_t(count); ++j) {
          double id = body.read(p.type);
          if (is_face && int(k) == indices) {
            if (id < 0) body.fail("negative vertex index");
            if (!(id < 4294967296.0) || id != std::floor(id))
              body.fail("a vertex index that is no whole number below 2^32");
            ids.push_back(std::uint32_t(id));
          }
        }
      }
      if (is_vertex) {
        g.points.emplace_back(values[xyz[0]], values[xyz[1]], values[xyz[2]]);
        if (has_normals) g.normals.emplace_back(values[nxyz[0]], values[nxyz[1]], values[nxyz[2]]);
      } else if (is_face && !ids.empty()) {
        append_fan(ids.data(), ids.size(), g.triangles);
      }
    }
  }
  if (!found_vertices) throw Error(path + ": the PLY header has no 'vertex' element");
  return g;
}

}  // namespace mlsurf::internal
