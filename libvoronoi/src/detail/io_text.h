// A line-aware tokenizer over an in-memory ascii file, for the OFF, OBJ, STL and PLY readers.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>

namespace voronoi::detail {

/// Blanks separate tokens inside a line; '\n' ends a line ("\r\n" works: '\r' is a blank).
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Walks a text token by token without crossing lines unless asked to, counting lines (1-based).
/// With `hash_comments`, '#' starts a comment that runs to the end of its line, also right
/// after a token ("0#red" is the token "0").
class TextCursor {
 public:
  TextCursor(std::string_view text, bool hash_comments, std::int64_t first_line = 1)
      : begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        line_(first_line),
        comments_(hash_comments) {}

  std::int64_t line() const { return line_; }
  bool eof() const { return p_ == end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  /// True when the text ends with '\n', i.e. its last line is complete.
  bool ends_with_newline() const { return end_ != begin_ && end_[-1] == '\n'; }

  void skip_blanks() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
  }

  /// At the end of the current line: '\n', end of text, or a comment.
  bool at_eol() {
    skip_blanks();
    return p_ == end_ || *p_ == '\n' || (comments_ && *p_ == '#');
  }

  /// The next token on the current line; empty at the end of the line.
  std::string_view token() {
    skip_blanks();
    const char* b = p_;
    if (comments_) {
      while (p_ != end_ && !is_blank(*p_) && *p_ != '\n' && *p_ != '#') ++p_;
    } else {
      while (p_ != end_ && !is_blank(*p_) && *p_ != '\n') ++p_;
    }
    return {b, static_cast<std::size_t>(p_ - b)};
  }

  /// The rest of the current line without leading/trailing blanks or a comment.
  std::string_view rest_of_line() {
    skip_blanks();
    const char* b = p_;
    const char* e = p_;
    while (e != end_ && *e != '\n' && !(comments_ && *e == '#')) ++e;
    const char* stop = e;
    while (stop != b && is_blank(stop[-1])) --stop;
    p_ = e;
    return {b, static_cast<std::size_t>(stop - b)};
  }

  /// Skips the rest of the current line (comment included) and its '\n'.
  void next_line() {
    const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    if (nl == nullptr) {
      p_ = end_;
      return;
    }
    p_ = static_cast<const char*>(nl) + 1;
    ++line_;
  }

  /// Skips blank and comment-only lines (and blanks at the start of a line). Returns false at
  /// the end of the text; otherwise the cursor is on the first token of a data line.
  bool next_data_line() {
    for (;;) {
      skip_blanks();
      if (p_ == end_) return false;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
        continue;
      }
      if (comments_ && *p_ == '#') {
        next_line();
        continue;
      }
      return true;
    }
  }

  /// The next token anywhere ahead (crossing lines); empty at the end of the text.
  std::string_view next_token() {
    if (!next_data_line()) return {};
    return token();
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  std::int64_t line_;
  bool comments_;
};

/// Case-insensitive ASCII equality.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

/// Skips a UTF-8 byte order mark.
inline std::string_view strip_bom(std::string_view bytes) {
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF &&
      static_cast<unsigned char>(bytes[1]) == 0xBB &&
      static_cast<unsigned char>(bytes[2]) == 0xBF) {
    bytes.remove_prefix(3);
  }
  return bytes;
}

}  // namespace voronoi::detail
