#pragma once
// FileCursor: reads the tokens and binary items of a mesh file held in memory, and knows where it
// is, so that every parse error names the line (text) or byte offset (binary).
// Internal to softcut::scenes.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "softcut/scenes/input_error.h"

namespace softcut::scenes::detail {

// A place in a file, cheap to store per record.
struct FileLocation {
  enum class Unit : std::uint8_t { none, line, byte };
  Unit unit = Unit::none;
  std::uint64_t value = 0;  // 1-based line number, or 0-based byte offset

  // "line 17", "byte 1032", or "" for none.
  std::string to_string() const;
};

// Quotes a token for an error message, shortened and with unprintable bytes replaced.
std::string quoted(std::string_view token);

class FileCursor {
 public:
  FileCursor(std::string_view bytes, std::string source);

  const std::string& source() const { return source_; }
  // From here on, locations are byte offsets (the rest of a binary file has no useful lines).
  void report_byte_offsets() { byte_offsets_ = true; }
  // Text from this character to the end of its line is skipped like whitespace.
  void set_comment_character(char comment) { comment_ = comment; }

  // ---- Text ----
  // True when only whitespace (and comments) is left.
  bool at_end();
  // The next whitespace-separated token; at the end of the file, fails with "expected <what>".
  std::string_view next_token(std::string_view what);
  // The next token without consuming it; empty at the end of the file.
  std::string_view peek_token();
  // Fails unless the next token is `expected`.
  void expect_token(std::string_view expected);
  std::int64_t next_int64(std::string_view what);
  int next_int(std::string_view what);
  // A non-negative count of records that each take at least `min_bytes_per_record` bytes; fails
  // if the rest of the file is too short to hold them (so nobody allocates a bogus 10^12).
  std::uint64_t next_count(std::string_view what, std::uint64_t min_bytes_per_record);
  // A number; NaN and Inf are accepted here (the mesh builder rejects them with the node's name).
  double next_double(std::string_view what);
  // The rest of the current line, without its line break; moves to the start of the next line.
  std::string_view rest_of_line();
  // Moves just past `marker` (counting the lines it skips); false, and at the end, if absent.
  bool skip_past(std::string_view marker);

  // ---- Binary (little-endian) ----
  // Skips blanks and one line break: the separator between a text line and binary data.
  void skip_line_break();
  template <class T>
  T read_binary(std::string_view what) {
    require_bytes(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // Fails unless `count` records of `bytes_per_record` bytes fit in the rest of the file.
  void require_records(std::uint64_t count, std::uint64_t bytes_per_record, std::string_view what);

  // ---- Position and errors ----
  std::size_t offset() const { return position_; }
  std::size_t remaining() const { return bytes_.size() - position_; }
  // Where the last token or binary item read began.
  FileLocation location() const;
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void fail_at(const FileLocation& where, const std::string& problem) const;

 private:
  void skip_blanks();
  void require_bytes(std::size_t count, std::string_view what);
  void mark_item_start();

  std::string_view bytes_;
  std::string source_;
  std::size_t position_ = 0;
  std::uint64_t line_ = 1;  // line of position_
  std::size_t item_offset_ = 0;
  std::uint64_t item_line_ = 1;
  bool byte_offsets_ = false;
  char comment_ = '\0';
};

}  // namespace softcut::scenes::detail
