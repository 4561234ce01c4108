#include "file_cursor.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <utility>

namespace softcut::scenes::detail {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

}  // namespace

std::string FileLocation::to_string() const {
  switch (unit) {
    case Unit::line: return "line " + std::to_string(value);
    case Unit::byte: return "byte " + std::to_string(value);
    case Unit::none: break;
  }
  return {};
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string shown = "'";
  for (std::size_t i = 0; i < std::min(token.size(), kMaxShown); ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    shown += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMaxShown) shown += "...";
  return shown + "'";
}

FileCursor::FileCursor(std::string_view bytes, std::string source)
    : bytes_(bytes), source_(std::move(source)) {}

void FileCursor::skip_blanks() {
  while (position_ < bytes_.size()) {
    const char c = bytes_[position_];
    if (c == '\n') {
      ++line_;
      ++position_;
    } else if (is_blank(c)) {
      ++position_;
    } else if (comment_ != '\0' && c == comment_) {
      while (position_ < bytes_.size() && bytes_[position_] != '\n') ++position_;
    } else {
      break;
    }
  }
}

void FileCursor::mark_item_start() {
  item_offset_ = position_;
  item_line_ = line_;
}

bool FileCursor::at_end() {
  skip_blanks();
  return position_ == bytes_.size();
}

std::string_view FileCursor::next_token(std::string_view what) {
  skip_blanks();
  mark_item_start();
  if (position_ == bytes_.size())
    fail("unexpected end of file, expected " + std::string(what));
  const std::size_t start = position_;
  while (position_ < bytes_.size() && !is_blank(bytes_[position_]) &&
         !(comment_ != '\0' && bytes_[position_] == comment_))
    ++position_;
  return bytes_.substr(start, position_ - start);
}

std::string_view FileCursor::peek_token() {
  skip_blanks();
  std::size_t end = position_;
  while (end < bytes_.size() && !is_blank(bytes_[end]) &&
         !(comment_ != '\0' && bytes_[end] == comment_))
    ++end;
  return bytes_.substr(position_, end - position_);
}

void FileCursor::expect_token(std::string_view expected) {
  const std::string_view token = next_token(expected);
  if (token != expected)
    fail("expected " + std::string(expected) + ", found " + quoted(token));
}

std::int64_t FileCursor::next_int64(std::string_view what) {
  std::string_view token = next_token(what);
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error == std::errc::result_out_of_range)
    fail(std::string(what) + " " + quoted(token) + " is out of range");
  if (error != std::errc() || end != token.data() + token.size())
    fail("expected " + std::string(what) + " (an integer), found " + quoted(token));
  return value;
}

int FileCursor::next_int(std::string_view what) {
  const std::int64_t value = next_int64(what);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail(std::string(what) + " " + std::to_string(value) + " is out of range");
  return static_cast<int>(value);
}

std::uint64_t FileCursor::next_count(std::string_view what, std::uint64_t min_bytes_per_record) {
  const std::int64_t value = next_int64(what);
  if (value < 0) fail(std::string(what) + " is negative (" + std::to_string(value) + ")");
  const auto count = static_cast<std::uint64_t>(value);
  if (min_bytes_per_record > 0 && count > remaining() / min_bytes_per_record)
    fail(std::string(what) + " " + std::to_string(count) + " is more than the remaining " +
         std::to_string(remaining()) + " bytes of the file can hold");
  return count;
}

double FileCursor::next_double(std::string_view what) {
  std::string_view token = next_token(what);
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  // Out of range means overflow to +-Inf or underflow towards 0: keep from_chars' verdict only for
  // overflow, which the builder then reports as a non-finite coordinate.
  if (error == std::errc::result_out_of_range && end == token.data() + token.size()) {
    const bool negative = token[0] == '-';
    const auto exponent_at = token.find_first_of("eE");
    const bool tiny = exponent_at != std::string_view::npos && exponent_at + 1 < token.size() &&
                      token[exponent_at + 1] == '-';
    if (tiny) return negative ? -0.0 : 0.0;
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (error != std::errc() || end != token.data() + token.size())
    fail("expected " + std::string(what) + " (a number), found " + quoted(token));
  return value;
}

std::string_view FileCursor::rest_of_line() {
  mark_item_start();
  const std::size_t start = position_;
  while (position_ < bytes_.size() && bytes_[position_] != '\n') ++position_;
  std::string_view line = bytes_.substr(start, position_ - start);
  if (position_ < bytes_.size()) {
    ++position_;
    ++line_;
  }
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool FileCursor::skip_past(std::string_view marker) {
  const std::size_t found = bytes_.find(marker, position_);
  const std::size_t end = found == std::string_view::npos ? bytes_.size() : found + marker.size();
  line_ += static_cast<std::uint64_t>(
      std::count(bytes_.begin() + static_cast<std::ptrdiff_t>(position_),
                 bytes_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
  position_ = end;
  return found != std::string_view::npos;
}

void FileCursor::skip_line_break() {
  while (position_ < bytes_.size() &&
         (bytes_[position_] == ' ' || bytes_[position_] == '\t' || bytes_[position_] == '\r'))
    ++position_;
  mark_item_start();
  if (position_ == bytes_.size() || bytes_[position_] != '\n')
    fail("expected a line break before binary data");
  ++position_;
  ++line_;
}

void FileCursor::require_bytes(std::size_t count, std::string_view what) {
  mark_item_start();
  if (remaining() < count)
    fail("unexpected end of file, expected " + std::string(what) + " (" + std::to_string(count) +
         " bytes, " + std::to_string(remaining()) + " left)");
}

void FileCursor::require_records(std::uint64_t count, std::uint64_t bytes_per_record,
                                 std::string_view what) {
  mark_item_start();
  if (bytes_per_record > 0 && count > remaining() / bytes_per_record)
    fail(std::to_string(count) + " " + std::string(what) + " of " +
         std::to_string(bytes_per_record) + " bytes do not fit in the remaining " +
         std::to_string(remaining()) + " bytes of the file");
}

FileLocation FileCursor::location() const {
  if (byte_offsets_) return {FileLocation::Unit::byte, item_offset_};
  return {FileLocation::Unit::line, item_line_};
}

void FileCursor::fail(const std::string& problem) const { fail_at(location(), problem); }

void FileCursor::fail_at(const FileLocation& where, const std::string& problem) const {
  throw InputError(source_, where.to_string(), problem);
}

}  // namespace softcut::scenes::detail
