// Line-oriented tokenizer shared by the text formats (OFF, OBJ, XYZ, ascii PLY).
#pragma once
#include <mlsurf/error.h>

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>

namespace mlsurf::internal {

/// Hands out the lines of a text, with `#` comments, trailing CR and
/// surrounding blanks removed, and numbers every line so errors can say where.
class Text_reader {
 public:
  Text_reader(std::string path, std::string_view text, bool strip_comments = true)
      : path_(std::move(path)), text_(text), strip_comments_(strip_comments) {}

  /// Next line with content; false at the end of the text.
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view raw = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_number_;
      if (strip_comments_) {
        std::size_t hash = raw.find('#');
        if (hash != std::string_view::npos) raw = raw.substr(0, hash);
      }
      raw = trim(raw);
      if (!raw.empty()) {
        line = raw;
        return true;
      }
    }
    return false;
  }

  /// Byte offset just past the last line handed out (for binary PLY bodies).
  std::size_t offset() const { return pos_ < text_.size() ? pos_ : text_.size(); }
  std::size_t line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(line_number_) + ": " + what);
  }

  static std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
  }
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

 private:
  std::string path_;
  std::string_view text_;
  bool strip_comments_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

/// `text` as an error message may show it: at most 24 characters, each byte
/// outside printable ASCII as \xNN, so that a binary file's bytes never
/// reach the terminal raw.
inline std::string printable(std::string_view text) {
  constexpr std::size_t most = 24;
  static const char* const hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < most; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (text.size() > most) out += "...";
  return out;
}

/// printable(text) in single quotes.
inline std::string excerpt(std::string_view text) { return "'" + printable(text) + "'"; }

/// Splits off the next whitespace-separated token; empty at the end.
inline std::string_view next_token(std::string_view& s) {
  while (!s.empty() && Text_reader::is_blank(s.front())) s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && !Text_reader::is_blank(s[n])) ++n;
  std::string_view token = s.substr(0, n);
  s.remove_prefix(n);
  return token;
}

/// Parses a whole token as a number; false if it is not one.
template <class T>
bool parse_number(std::string_view token, T& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace mlsurf::internal
