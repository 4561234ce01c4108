// Legacy .vtk and XML .vtu unstructured grids, read by VTK's own readers. VTK readers report
// problems through error events and return what they could read; we observe those events (and
// capture whatever other VTK objects would print to the console) and throw, so a bad file never
// yields a partial mesh and never prints. VTK trusts a file's structure more than a reader of
// untrusted files may, so:
//   - before a legacy file goes to VTK, its declared counts are checked against the file size
//     (VTK would otherwise allocate whatever a corrupt header asks for); every cell block VTK
//     could read is walked (a classic "CELLS n size" list whose point counts run past its end
//     makes VTK read out of bounds; 5.x OFFSETS must fit CONNECTIVITY); and every FIELD block
//     among the dataset keywords is read as VTK would (VTK 9.1 crashes on one it cannot read);
//   - before a .vtu goes to VTK, its NumberOfPoints / NumberOfCells / NumberOfComponents and the
//     block count of compressed data are bounded by the file size;
//   - after VTK has read a grid, its cell arrays (offsets, connectivity, types) are checked for
//     consistency and every point id for range before any cell is looked at.
// These checks came from fuzzing (tests/fuzz/); each finding has a case in vtk_reader_test.cpp.

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "file_cursor.h"
#include "mesh_file_builder.h"
#include "mesh_format_readers.h"
#include "vtk_error_observer.h"

namespace softcut::scenes::detail {
namespace {

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

bool parse_count(std::string_view token, std::uint64_t& value) {
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

bool parse_integer(std::string_view token, std::int64_t& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

// "# vtk DataFile Version 3.0": VTK's legacy reader knows versions 1.0 to 5.1. Returns the
// major version (from 5 on, cells are OFFSETS and CONNECTIVITY arrays).
int check_legacy_version(std::string_view first_line, const std::string& source) {
  std::string_view version = first_line.substr(22);
  while (!version.empty() && (version.front() == ' ' || version.front() == '\t'))
    version.remove_prefix(1);
  while (!version.empty() && (version.back() == ' ' || version.back() == '\r')) version.remove_suffix(1);
  int major = -1, minor = -1;
  const auto dot = version.find('.');
  const bool parsed =
      dot != std::string_view::npos &&
      std::from_chars(version.data(), version.data() + dot, major).ptr == version.data() + dot &&
      std::from_chars(version.data() + dot + 1, version.data() + version.size(), minor).ptr ==
          version.data() + version.size();
  if (!parsed || major < 1 || major > 5 || minor < 0 || (major == 5 && minor > 1))
    throw InputError(source, "line 1",
                     "unknown legacy VTK file version " + quoted(version) + " (known: 1.0 to 5.1)");
  return major;
}

// The classic cell list after "CELLS <cells> <size>": <size> integers, each cell its point count
// then its point ids. Walks the list so that no point count runs past its end and the number of
// cells is the declared one. `list_start` is the offset of the line after the CELLS line.
void check_classic_cell_list(std::string_view bytes, std::size_t list_start, std::uint64_t cells,
                             std::uint64_t size, bool binary, std::uint64_t first_line,
                             const std::string& source) {
  std::uint64_t position = 0, cells_found = 0, next_cell_start = 0;
  std::uint64_t line = first_line;
  std::size_t offset = list_start;
  std::string location;
  const auto fail = [&](const std::string& problem) { throw InputError(source, location, problem); };
  while (position < size) {
    std::int64_t value = 0;
    if (binary) {
      location = "byte " + std::to_string(offset);
      if (bytes.size() - offset < 4)
        fail("unexpected end of file in the CELLS list (" + std::to_string(position) + " of " +
             std::to_string(size) + " values read)");
      // Legacy VTK binary data is big-endian.
      const auto byte = [&](std::size_t k) {
        return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[offset + k]));
      };
      value = static_cast<std::int32_t>(byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3));
      offset += 4;
    } else {
      while (offset < bytes.size() && (bytes[offset] == ' ' || bytes[offset] == '\t' ||
                                       bytes[offset] == '\r' || bytes[offset] == '\n')) {
        if (bytes[offset] == '\n') ++line;
        ++offset;
      }
      location = "line " + std::to_string(line);
      if (offset == bytes.size())
        fail("unexpected end of file in the CELLS list (" + std::to_string(position) + " of " +
             std::to_string(size) + " values read)");
      const std::size_t start = offset;
      while (offset < bytes.size() && bytes[offset] != ' ' && bytes[offset] != '\t' &&
             bytes[offset] != '\r' && bytes[offset] != '\n')
        ++offset;
      const std::string_view token = bytes.substr(start, offset - start);
      if (!parse_integer(token, value))
        fail("expected an integer in the CELLS list, found " + quoted(token));
    }
    if (position == next_cell_start) {
      if (value < 0 || static_cast<std::uint64_t>(value) > size - position - 1)
        fail("cell " + std::to_string(cells_found) + " declares " + std::to_string(value) +
             " points, more than the rest of the CELLS list (" + std::to_string(size - position - 1) +
             " values) holds");
      next_cell_start = position + 1 + static_cast<std::uint64_t>(value);
      ++cells_found;
    }
    ++position;
  }
  if (cells_found != cells)
    fail("CELLS declares " + std::to_string(cells) + " cells, but its list holds " +
         std::to_string(cells_found));
}

// Reads the integers of a legacy data block, ASCII tokens or big-endian binary values, and
// knows the line (ASCII) or byte offset (binary) of the last one read.
class LegacyValues {
 public:
  LegacyValues(std::string_view bytes, std::size_t start, std::uint64_t line, bool binary,
               const std::string& source)
      : bytes_(bytes), offset_(start), line_(line), binary_(binary), source_(source) {}

  // The next whitespace-separated word (ASCII and binary: keyword lines are text in both).
  std::string_view next_word(std::string_view what) {
    skip_blanks();
    mark();
    if (offset_ == bytes_.size()) fail("unexpected end of file, expected " + std::string(what));
    const std::size_t start = offset_;
    while (offset_ < bytes_.size() && !is_blank(bytes_[offset_])) ++offset_;
    return bytes_.substr(start, offset_ - start);
  }
  // After a keyword line in a binary file: moves past the rest of the line.
  void skip_line() {
    while (offset_ < bytes_.size() && bytes_[offset_] != '\n') ++offset_;
    if (offset_ < bytes_.size()) {
      ++offset_;
      ++line_;
    }
  }
  // The next integer: a token, or a big-endian value of `width` bytes (4 or 8).
  std::int64_t next_integer(std::string_view what, int width) {
    std::int64_t value = 0;
    if (binary_) {
      mark();
      if (bytes_.size() - offset_ < static_cast<std::size_t>(width))
        fail("unexpected end of file, expected " + std::string(what));
      std::uint64_t raw = 0;
      for (int k = 0; k < width; ++k)
        raw = raw << 8 | static_cast<unsigned char>(bytes_[offset_ + static_cast<std::size_t>(k)]);
      offset_ += static_cast<std::size_t>(width);
      value = width == 4 ? static_cast<std::int32_t>(raw) : static_cast<std::int64_t>(raw);
    } else {
      const std::string_view token = next_word(what);
      if (!parse_integer(token, value))
        fail("expected " + std::string(what) + " (an integer), found " + quoted(token));
    }
    return value;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_, location_, problem);
  }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip_blanks() {
    while (offset_ < bytes_.size() && is_blank(bytes_[offset_])) {
      if (bytes_[offset_] == '\n') ++line_;
      ++offset_;
    }
  }
  void mark() {
    location_ = binary_ ? "byte " + std::to_string(offset_) : "line " + std::to_string(line_);
  }

  std::string_view bytes_;
  std::size_t offset_;
  std::uint64_t line_;
  bool binary_;
  const std::string& source_;
  std::string location_;
};

// The 5.x cell block after "CELLS <offsets> <connectivity>": "OFFSETS <type>" with <offsets>
// values, then "CONNECTIVITY <type>" with <connectivity> values. The offsets must start at 0,
// never decrease and end at <connectivity>: VTK's reader trusts them (and leaks its arrays on a
// malformed block).
void check_modern_cell_block(std::string_view bytes, std::size_t block_start,
                             std::uint64_t block_line, std::uint64_t offset_count,
                             std::uint64_t connectivity_count, bool binary,
                             const std::string& source) {
  LegacyValues values(bytes, block_start, block_line, binary, source);
  const auto array_width = [&](std::string_view keyword) {
    const std::string_view found = values.next_word(keyword);
    if (found != keyword)
      values.fail("expected " + std::string(keyword) + ", found " + quoted(found));
    const std::string_view type = values.next_word("an array type");
    if (type != "vtktypeint64" && type != "vtktypeint32")
      values.fail("expected the " + std::string(keyword) +
                  " type vtktypeint64 or vtktypeint32, found " + quoted(type));
    if (binary) values.skip_line();
    return type == "vtktypeint64" ? 8 : 4;
  };
  if (offset_count == 0) values.fail("CELLS declares no offsets (it needs cells + 1)");
  const int offset_width = array_width("OFFSETS");
  std::int64_t previous = 0;
  for (std::uint64_t i = 0; i < offset_count; ++i) {
    const std::int64_t offset = values.next_integer("a cell offset", offset_width);
    if (i == 0 && offset != 0) values.fail("the first cell offset is " + std::to_string(offset) + ", not 0");
    if (offset < previous)
      values.fail("cell offset " + std::to_string(offset) + " is smaller than the one before it");
    if (static_cast<std::uint64_t>(offset) > connectivity_count)
      values.fail("cell offset " + std::to_string(offset) + " is past the " +
                  std::to_string(connectivity_count) + " connectivity values");
    previous = offset;
  }
  if (static_cast<std::uint64_t>(previous) != connectivity_count)
    values.fail("the last cell offset is " + std::to_string(previous) + ", not the " +
                std::to_string(connectivity_count) + " connectivity values");
  const int connectivity_width = array_width("CONNECTIVITY");
  for (std::uint64_t i = 0; i < connectivity_count; ++i)
    values.next_integer("a point id", connectivity_width);
}

// VTK's legacy reader takes any word that starts with "cells" (in any case) for the CELLS
// keyword and reads its two counts as a stream would (across line breaks, stopping at the first
// non-digit). A word can also start where a binary block ends, inside what looks like one token
// here. So every "cells" after the DATASET line that is followed by two integers is checked as
// the cell block VTK would read there: before version 5 a classic list (the line break after the
// counts, then the list, in binary files), from 5 on OFFSETS and CONNECTIVITY arrays.
void check_every_cell_list(std::string_view bytes, std::size_t search_start,
                           std::uint64_t search_line, int major_version, bool binary,
                           const std::string& source) {
  std::string lower(bytes);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto blank = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  std::size_t counted_to = search_start;
  std::uint64_t line = search_line;
  const auto line_of = [&](std::size_t offset) {  // offsets may go back: "cells" inside a list
    const auto from = bytes.begin() + static_cast<std::ptrdiff_t>(std::min(offset, counted_to));
    const auto to = bytes.begin() + static_cast<std::ptrdiff_t>(std::max(offset, counted_to));
    const auto breaks = static_cast<std::uint64_t>(std::count(from, to, '\n'));
    line = offset >= counted_to ? line + breaks : line - breaks;
    counted_to = offset;
    return line;
  };
  // A stream's >> of an integer: skips blanks, reads an optional sign and digits.
  const auto read_integer = [&](std::size_t& position, std::int64_t& value) {
    while (position < bytes.size() && blank(bytes[position])) ++position;
    std::size_t start = position;
    if (start < bytes.size() && bytes[start] == '+') ++start;
    const auto [end, error] = std::from_chars(bytes.data() + start, bytes.data() + bytes.size(), value);
    if (error != std::errc()) return false;
    position = static_cast<std::size_t>(end - bytes.data());
    return true;
  };
  for (std::size_t found = lower.find("cells", search_start); found != std::string::npos;
       found = lower.find("cells", found + 5)) {
    std::size_t position = found + 5;
    while (position < bytes.size() && !blank(bytes[position])) ++position;  // rest of the word
    std::int64_t first = 0, second = 0;
    if (!read_integer(position, first) || !read_integer(position, second)) continue;
    const std::string location = binary ? "byte " + std::to_string(found)
                                        : "line " + std::to_string(line_of(found));
    if (first < 0 || second < 0 || static_cast<std::uint64_t>(first) > bytes.size() ||
        static_cast<std::uint64_t>(second) > bytes.size())
      throw InputError(source, location,
                       "CELLS declares " + std::to_string(first) + " and " + std::to_string(second) +
                           " values; the " + std::to_string(bytes.size()) +
                           " bytes of the file cannot hold that");
    const auto cells = static_cast<std::uint64_t>(first), size = static_cast<std::uint64_t>(second);
    if (major_version >= 5) {
      check_modern_cell_block(bytes, position, binary ? 0 : line_of(position), cells, size, binary,
                              source);
    } else {
      std::size_t list_start = position;
      if (binary) {
        while (list_start < bytes.size() && bytes[list_start] != '\n') ++list_start;
        if (list_start < bytes.size()) ++list_start;
      }
      check_classic_cell_list(bytes, list_start, cells, size, binary,
                              binary ? 0 : line_of(list_start), source);
    }
  }
}

// Bytes per value of a legacy data type name (lower case), 0 for "bit", -1 if unknown; "string"
// arrays are not followed here (-2).
int legacy_type_size(std::string_view type) {
  if (type == "bit") return 0;
  if (type == "unsigned_char" || type == "char" || type == "signed_char") return 1;
  if (type == "unsigned_short" || type == "short") return 2;
  if (type == "unsigned_int" || type == "int" || type == "float") return 4;
  if (type == "unsigned_long" || type == "long" || type == "double" || type == "vtkidtype" ||
      type == "vtktypeint64" || type == "vtktypeuint64" || type == "unsigned_long_long" ||
      type == "long_long")
    return 8;
  if (type == "string" || type == "utf8_string" || type == "variant") return -2;
  return -1;
}

// A FIELD block among the dataset's own keywords: when any of its arrays fails to read, VTK 9.1's
// vtkUnstructuredGridReader dereferences the null field data it gets back and crashes. Where the
// dataset keywords end cannot be told without following every binary block as VTK does, so every
// word that starts with "field" is read here as the FIELD block VTK would read there (blocks in
// POINT_DATA and CELL_DATA have the same form), and a block VTK could not read is an error.
void check_dataset_field_blocks(std::string_view bytes, std::size_t search_start, bool binary,
                                const std::string& source) {
  std::string lower(bytes);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto blank = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  std::size_t position = search_start;  // where the last block read ends
  for (std::size_t found = lower.find("field", search_start); found != std::string::npos;
       found = lower.find("field", std::max(found + 5, position))) {
    if (found > 0 && !blank(bytes[found - 1])) continue;  // inside a word, e.g. an array name
    position = found;
    const auto fail = [&](const std::string& problem) {
      throw InputError(source, "byte " + std::to_string(found), "in the FIELD block here: " + problem);
    };
    const auto word = [&]() {
      while (position < bytes.size() && blank(bytes[position])) ++position;
      const std::size_t start = position;
      while (position < bytes.size() && !blank(bytes[position])) ++position;
      return std::string_view(lower).substr(start, position - start);
    };
    const auto integer = [&](std::string_view what) {
      while (position < bytes.size() && blank(bytes[position])) ++position;
      std::int64_t value = 0;
      const auto [stop, error] = std::from_chars(bytes.data() + position, bytes.data() + bytes.size(), value);
      if (error != std::errc() || value < 0) fail("expected " + std::string(what));
      position = static_cast<std::size_t>(stop - bytes.data());
      return static_cast<std::uint64_t>(value);
    };
    word();  // "field" and whatever the word holds after it
    word();  // the block's name
    const std::uint64_t arrays = integer("the number of arrays");
    if (arrays > bytes.size()) fail("more arrays than the file can hold");
    for (std::uint64_t a = 0; a < arrays; ++a) {
      const std::string_view name = word();
      if (name.empty()) fail("unexpected end of file, expected an array");
      if (name == "null_array") continue;
      const std::uint64_t components = integer("the number of components");
      const std::uint64_t tuples = integer("the number of tuples");
      const std::string_view type = word();
      const int size = legacy_type_size(type);
      if (size == -1) fail("unknown array type " + quoted(type));
      if (size == -2) break;  // string arrays: the rest of this block is left to VTK
      if (components != 0 && tuples > bytes.size() / components) fail("an array larger than the file");
      const std::uint64_t values = components * tuples;
      if (binary) {
        while (position < bytes.size() && bytes[position] != '\n') ++position;  // VTK's getline
        if (position < bytes.size()) ++position;
        const std::uint64_t length = size == 0 ? (values + 7) / 8 : values * static_cast<std::uint64_t>(size);
        if (length > bytes.size() - position) fail("an array that runs past the end of the file");
        position += static_cast<std::size_t>(length);
      } else {
        for (std::uint64_t v = 0; v < values; ++v) {
          while (position < bytes.size() && blank(bytes[position])) ++position;
          double value = 0;
          const auto [stop, error] = std::from_chars(bytes.data() + position, bytes.data() + bytes.size(), value);
          if (error != std::errc() && error != std::errc::result_out_of_range)
            fail("an array value that is not a number");
          position = static_cast<std::size_t>(stop - bytes.data());
        }
      }
      // An optional METADATA block (VTK 8.2 and later) ends at an empty line.
      std::size_t peek = position;
      while (peek < bytes.size() && blank(bytes[peek])) ++peek;
      if (std::string_view(lower).substr(peek, 8) == "metadata") {
        const std::size_t empty_line = bytes.find("\n\n", peek);
        position = empty_line == std::string_view::npos ? bytes.size() : empty_line + 1;
      }
    }
  }
}

bool is_vtk_type_name(std::string_view token) {
  for (std::string_view name : {"bit", "unsigned_char", "char", "unsigned_short", "short",
                                "unsigned_int", "int", "unsigned_long", "long", "float", "double",
                                "vtkIdType", "vtktypeint64", "vtktypeuint64", "string"})
    if (token == name) return true;
  return false;
}

// The header lines VTK needs (version, title, encoding, dataset), and every declared count that
// a file of this size could not hold. Each value takes at least one byte.
void check_legacy_header_and_counts(std::string_view bytes, const std::string& source) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < bytes.size();) {
    std::size_t end = bytes.find('\n', start);
    if (end == std::string_view::npos) end = bytes.size();
    lines.push_back(bytes.substr(start, end - start));
    start = end + 1;
  }
  const auto line_location = [](std::size_t index) { return "line " + std::to_string(index + 1); };
  if (lines.empty() || lines[0].substr(0, 22) != "# vtk DataFile Version")
    throw InputError(source, "line 1", "not a legacy VTK file (expected '# vtk DataFile Version')");
  const int major_version = check_legacy_version(lines[0], source);
  if (lines.size() < 4) throw InputError(source, "", "truncated legacy VTK header");
  const auto encoding = split_blanks(lines[2]);
  if (encoding.size() != 1 || (encoding[0] != "ASCII" && encoding[0] != "BINARY"))
    throw InputError(source, "line 3", "expected ASCII or BINARY, found " + quoted(lines[2]));
  const bool binary = encoding[0] == "BINARY";
  std::size_t dataset_line = 3;
  while (dataset_line < lines.size() && split_blanks(lines[dataset_line]).empty()) ++dataset_line;
  const auto dataset = dataset_line < lines.size() ? split_blanks(lines[dataset_line])
                                                   : std::vector<std::string_view>{};
  if (dataset.size() != 2 || dataset[0] != "DATASET" || dataset[1] != "UNSTRUCTURED_GRID")
    throw InputError(source, line_location(dataset_line),
                     "expected DATASET UNSTRUCTURED_GRID, found " +
                         quoted(dataset_line < lines.size() ? lines[dataset_line] : ""));

  const std::uint64_t size = bytes.size();
  std::optional<std::uint64_t> declared_cells, declared_types;
  std::size_t types_line = 0;
  for (std::size_t index = dataset_line + 1; index < lines.size(); ++index) {
    const auto tokens = split_blanks(lines[index]);
    if (tokens.empty()) continue;
    // Keyword lines with counts: "POINTS n type", "CELLS n size", "CELL_TYPES n",
    // "POINT_DATA n", "CELL_DATA n", "LOOKUP_TABLE name n", and field arrays
    // "name components tuples type".
    std::uint64_t values = 0;
    bool declares = false;
    std::uint64_t a = 0, b = 0;
    const std::string_view keyword = tokens[0];
    if (keyword == "POINTS" && tokens.size() >= 2 && parse_count(tokens[1], a)) {
      declares = true;
      values = a > size ? a : 3 * a;
    } else if ((keyword == "CELLS" || keyword == "CELL_TYPES" || keyword == "POINT_DATA" ||
                keyword == "CELL_DATA") &&
               tokens.size() >= 2 && parse_count(tokens[1], a)) {
      declares = true;
      values = a;
      if (tokens.size() >= 3 && parse_count(tokens[2], b)) values = std::max(a, b);
    } else if (keyword == "LOOKUP_TABLE" && tokens.size() >= 3 && parse_count(tokens[2], a)) {
      declares = true;
      values = a;
    } else if (tokens.size() == 4 && is_vtk_type_name(tokens[3]) && parse_count(tokens[1], a) &&
               parse_count(tokens[2], b)) {
      declares = true;
      values = (a != 0 && b > size / a) ? size + 1 : a * b;
    }
    if (declares && values > size)
      throw InputError(source, line_location(index),
                       "declares " + std::to_string(values) + " values, more than the " +
                           std::to_string(size) + " bytes of the file can hold");
    if (keyword == "CELLS" && tokens.size() >= 3 && parse_count(tokens[2], b))
      declared_cells = major_version >= 5 && a > 0 ? a - 1 : a;
    if (keyword == "CELL_TYPES" && tokens.size() >= 2 && parse_count(tokens[1], a)) {
      declared_types = a;
      types_line = index;
    }
  }
  const auto dataset_offset = static_cast<std::size_t>(lines[dataset_line].data() - bytes.data());
  check_dataset_field_blocks(bytes, dataset_offset, binary, source);
  check_every_cell_list(bytes, dataset_offset, dataset_line + 1, major_version, binary, source);
  // VTK sizes the grid's type array by the cell count, whatever CELL_TYPES declares.
  if (declared_cells && declared_types && *declared_cells != *declared_types)
    throw InputError(source, line_location(types_line),
                     "CELL_TYPES declares " + std::to_string(*declared_types) +
                         " types for the " + std::to_string(*declared_cells) + " cells");
}

bool is_higher_order_tet(int cell_type) {
  return cell_type == VTK_QUADRATIC_TETRA || cell_type == VTK_HIGHER_ORDER_TETRAHEDRON ||
         cell_type == VTK_LAGRANGE_TETRAHEDRON || cell_type == VTK_BEZIER_TETRAHEDRON;
}

// The physical tag a "gmsh:physical" value gives: the value when it is an integer in int's
// range, else 0 (as for TetGen's region attribute).
int physical_tag(double value) {
  if (value == std::trunc(value) && std::abs(value) <= std::numeric_limits<int>::max())
    return static_cast<int>(value);
  return 0;
}

std::string format_id(double id) {
  if (std::abs(id) < 9.2e18) return std::to_string(static_cast<std::int64_t>(id));
  return std::to_string(id);
}

// Points and tets of a grid VTK has read without error. The cell arrays are checked before use:
// VTK's accessors trust them, and a corrupt file can make them disagree.
MeshFileData convert_grid(vtkUnstructuredGrid* grid, const std::string& source,
                          const std::string& format) {
  if (grid == nullptr) throw InputError(source, "", "VTK read no unstructured grid");
  MeshFileBuilder builder(source, source, "cell");
  const vtkIdType point_count = grid->GetNumberOfPoints();
  builder.reserve_nodes(static_cast<std::size_t>(point_count));
  for (vtkIdType point = 0; point < point_count; ++point) {
    double p[3];
    grid->GetPoint(point, p);
    builder.add_node(point, fem::Vec3(p[0], p[1], p[2]), {});
  }

  vtkCellArray* cells = grid->GetCells();
  const vtkIdType cell_count = cells != nullptr ? cells->GetNumberOfCells() : 0;
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  const vtkIdType type_count = types != nullptr ? types->GetNumberOfTuples() : 0;
  if (type_count != cell_count)
    throw InputError(source, "", "the file has " + std::to_string(cell_count) + " cells but " +
                                     std::to_string(type_count) + " cell types");
  vtkDataArray* offsets = cell_count > 0 ? cells->GetOffsetsArray() : nullptr;
  vtkDataArray* connectivity = cell_count > 0 ? cells->GetConnectivityArray() : nullptr;
  if (cell_count > 0) {
    if (offsets == nullptr || connectivity == nullptr ||
        offsets->GetNumberOfTuples() != cell_count + 1 || offsets->GetComponent(0, 0) != 0.0 ||
        offsets->GetComponent(cell_count, 0) !=
            static_cast<double>(connectivity->GetNumberOfTuples()))
      throw InputError(source, "", "the cell offsets do not match the cell connectivity");
    for (vtkIdType cell = 0; cell < cell_count; ++cell)
      if (offsets->GetComponent(cell + 1, 0) < offsets->GetComponent(cell, 0))
        throw InputError(source, "", "the cell offsets decrease at cell " + std::to_string(cell));
  }

  vtkDataArray* physical = grid->GetCellData()->GetArray("gmsh:physical");
  if (physical != nullptr &&
      (physical->GetNumberOfComponents() != 1 || physical->GetNumberOfTuples() != cell_count))
    throw InputError(source, "", "the \"gmsh:physical\" cell array has " +
                                     std::to_string(physical->GetNumberOfTuples()) + " tuples of " +
                                     std::to_string(physical->GetNumberOfComponents()) +
                                     " components; expected one value per cell (" +
                                     std::to_string(cell_count) + ")");
  for (vtkIdType cell = 0; cell < cell_count; ++cell) {
    const auto begin = static_cast<vtkIdType>(offsets->GetComponent(cell, 0));
    const auto end = static_cast<vtkIdType>(offsets->GetComponent(cell + 1, 0));
    for (vtkIdType k = begin; k < end; ++k) {
      const double id = connectivity->GetComponent(k, 0);
      if (!(id >= 0 && id < static_cast<double>(point_count)))
        throw InputError(source, "", "cell " + std::to_string(cell) + " refers to point " +
                                         format_id(id) + ", which is not defined (the file has " +
                                         std::to_string(point_count) + " points)");
    }
    const int type = types->GetValue(cell);
    if (is_higher_order_tet(type))
      throw InputError(source, "", "cell " + std::to_string(cell) +
                                       " is a second-order tetrahedron, which is not supported");
    if (type != VTK_TETRA) {
      builder.count_skipped_cells();
      continue;
    }
    const auto first = static_cast<vtkIdType>(offsets->GetComponent(cell, 0));
    const auto size = static_cast<vtkIdType>(offsets->GetComponent(cell + 1, 0)) - first;
    if (size != 4)
      throw InputError(source, "", "tetrahedron cell " + std::to_string(cell) + " has " +
                                       std::to_string(size) + " points");
    std::array<std::int64_t, 4> nodes{};  // in range, as checked above
    for (vtkIdType k = 0; k < 4; ++k)
      nodes[static_cast<std::size_t>(k)] =
          static_cast<std::int64_t>(connectivity->GetComponent(first + k, 0));
    const int tag = physical != nullptr ? physical_tag(physical->GetComponent(cell, 0)) : 0;
    builder.add_tet(cell, nodes, tag, {});
  }
  return builder.finish(format);
}

template <class Reader>
MeshFileData read_with_vtk(const std::filesystem::path& file, const std::string& format) {
  const std::string source = file.string();
  VtkOutputCapture console;
  vtkNew<Reader> reader;
  vtkNew<VtkErrorObserver> observer;
  observer->watch(reader);
  observer->watch(reader->GetExecutive());
  reader->SetFileName(source.c_str());
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw InputError(source, "", "VTK ran out of memory reading the file (corrupt counts?)");
  }
  if (observer->has_error()) throw InputError(source, "", "VTK: " + observer->first_error());
  if (!console.first_error().empty()) throw InputError(source, "", "VTK: " + console.first_error());
  return convert_grid(reader->GetOutput(), source, format);
}

// ---- .vtu pre-checks ----
// VTK's XML reader sizes its arrays from the counts the file declares, and the block table of
// compressed data from the count in its header, before any data is read: a few corrupt bytes ask
// for gigabytes. These checks bound every such count by what the file could hold.

// The value of `name="..."` in the tag that starts at `tag_start`, or "" if absent.
std::string_view attribute_in_tag(std::string_view text, std::size_t tag_start, std::string_view name) {
  const std::size_t tag_end = text.find('>', tag_start);
  const std::string_view tag = text.substr(tag_start, tag_end == std::string_view::npos
                                                          ? std::string_view::npos
                                                          : tag_end - tag_start);
  const std::string key = " " + std::string(name) + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string_view::npos) return {};
  const std::size_t start = at + key.size();
  const std::size_t end = tag.find('"', start);
  return end == std::string_view::npos ? tag.substr(start) : tag.substr(start, end - start);
}

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// The first `count` bytes that the base64 text from `start` decodes to (fewer if it ends).
std::string decode_base64_prefix(std::string_view text, std::size_t start, std::size_t count) {
  std::string out;
  std::uint32_t bits = 0;
  int bit_count = 0;
  for (std::size_t i = start; i < text.size() && out.size() < count; ++i) {
    const char c = text[i];
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    const int value = base64_value(c);
    if (value < 0) break;
    bits = bits << 6 | static_cast<std::uint32_t>(value);
    bit_count += 6;
    if (bit_count >= 8) {
      bit_count -= 8;
      out.push_back(static_cast<char>((bits >> bit_count) & 0xff));
    }
  }
  return out;
}

std::uint64_t header_word(std::string_view bytes, int width, bool big_endian) {
  std::uint64_t value = 0;
  for (int k = 0; k < width; ++k) {
    const auto byte = static_cast<unsigned char>(bytes[static_cast<std::size_t>(big_endian ? k : width - 1 - k)]);
    value = value << 8 | byte;
  }
  return value;
}

void check_vtu_declared_sizes(std::string_view text, const std::string& source) {
  const std::size_t file_tag = text.find("<VTKFile");
  if (file_tag == std::string_view::npos) return;  // CanReadFile refuses it
  const bool compressed = !attribute_in_tag(text, file_tag, "compressor").empty();
  const int word = attribute_in_tag(text, file_tag, "header_type") == "UInt64" ? 8 : 4;
  const bool big_endian = attribute_in_tag(text, file_tag, "byte_order") == "BigEndian";
  // zlib, the strongest of VTK's compressors on real data, shrinks at most about 1000 : 1.
  const std::uint64_t limit = text.size() * (compressed ? 1100 : 1);
  const auto byte_location = [](std::size_t offset) { return "byte " + std::to_string(offset); };

  std::uint64_t largest_count = 0;
  for (std::string_view name : {"NumberOfPoints", "NumberOfCells"}) {
    const std::string key = std::string(name) + "=\"";
    for (std::size_t at = text.find(key); at != std::string_view::npos; at = text.find(key, at + 1)) {
      const std::size_t start = at + key.size();
      const std::size_t end = text.find('"', start);
      std::uint64_t value = 0;
      if (end == std::string_view::npos || !parse_count(text.substr(start, end - start), value))
        throw InputError(source, byte_location(at), std::string(name) + " is not a count");
      if (value > limit)
        throw InputError(source, byte_location(at),
                         std::string(name) + " " + std::to_string(value) + " is more than the " +
                             std::to_string(text.size()) + " bytes of the file can hold");
      largest_count = std::max(largest_count, value);
    }
  }

  const std::size_t appended_tag = text.find("<AppendedData");
  const std::size_t appended_start =
      appended_tag == std::string_view::npos ? std::string_view::npos : text.find('_', appended_tag);
  const bool appended_base64 = appended_tag != std::string_view::npos &&
                               attribute_in_tag(text, appended_tag, "encoding") == "base64";
  for (std::size_t at = text.find("<DataArray"); at != std::string_view::npos;
       at = text.find("<DataArray", at + 1)) {
    const std::string_view components_text = attribute_in_tag(text, at, "NumberOfComponents");
    std::uint64_t components = 1;
    if (!components_text.empty() &&
        (!parse_count(components_text, components) || components == 0 ||
         (largest_count > 0 && components > limit / largest_count) || components > limit))
      throw InputError(source, byte_location(at),
                       "NumberOfComponents " + quoted(components_text) + " is more than the " +
                           std::to_string(text.size()) + " bytes of the file can hold");
    if (!compressed) continue;
    // A compressed array starts with its block count; the block table follows it.
    const std::string_view format = attribute_in_tag(text, at, "format");
    std::string header;
    std::uint64_t room = 0;
    if (format == "binary") {
      const std::size_t data = text.find('>', at);
      if (data == std::string_view::npos) continue;
      header = decode_base64_prefix(text, data + 1, static_cast<std::size_t>(word));
      const std::size_t data_end = text.find('<', data);
      room = (data_end == std::string_view::npos ? text.size() : data_end) - data;
    } else if (format == "appended" && appended_start != std::string_view::npos) {
      std::uint64_t offset = 0;
      if (!parse_count(attribute_in_tag(text, at, "offset"), offset)) continue;
      const std::uint64_t start = appended_start + 1 + offset;
      if (start >= text.size())
        throw InputError(source, byte_location(at),
                         "the array's offset " + std::to_string(offset) + " is past the end of the file");
      header = appended_base64
                   ? decode_base64_prefix(text, static_cast<std::size_t>(start), static_cast<std::size_t>(word))
                   : std::string(text.substr(static_cast<std::size_t>(start), static_cast<std::size_t>(word)));
      room = text.size() - start;
    } else {
      continue;
    }
    if (header.size() < static_cast<std::size_t>(word)) continue;  // VTK reports the short data
    const std::uint64_t blocks = header_word(header, word, big_endian);
    if (blocks > room / static_cast<std::uint64_t>(word))
      throw InputError(source, byte_location(at),
                       "compressed data declares " + std::to_string(blocks) +
                           " blocks, more than the rest of the file can hold");
  }
}

}  // namespace

MeshFileData read_vtk_legacy(const std::filesystem::path& file) {
  check_legacy_header_and_counts(read_file_bytes(file), file.string());
  return read_with_vtk<vtkUnstructuredGridReader>(file, "vtk legacy");
}

MeshFileData read_vtu(const std::filesystem::path& file) {
  // An unreadable file is an InputError before VTK sees it.
  check_vtu_declared_sizes(read_file_bytes(file), file.string());
  VtkOutputCapture console;
  vtkNew<vtkXMLUnstructuredGridReader> tester;
  if (!tester->CanReadFile(file.string().c_str()))
    throw InputError(file.string(), "", "not a VTK XML UnstructuredGrid (.vtu) file");
  return read_with_vtk<vtkXMLUnstructuredGridReader>(file, "vtu");
}

}  // namespace softcut::scenes::detail
