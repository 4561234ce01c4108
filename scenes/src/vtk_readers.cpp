// Legacy .vtk and XML .vtu unstructured grids, read by VTK's own readers. VTK readers report
// problems through error events and return what they could read; we observe those events and
// throw, so a bad file never yields a partial mesh. Before handing a legacy file to VTK, its
// declared counts are checked against the file size: VTK would otherwise allocate whatever a
// corrupt header asks for.

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <charconv>
#include <new>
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
  if (lines.size() < 4) throw InputError(source, "", "truncated legacy VTK header");
  const auto encoding = split_blanks(lines[2]);
  if (encoding.size() != 1 || (encoding[0] != "ASCII" && encoding[0] != "BINARY"))
    throw InputError(source, "line 3", "expected ASCII or BINARY, found " + quoted(lines[2]));
  std::size_t dataset_line = 3;
  while (dataset_line < lines.size() && split_blanks(lines[dataset_line]).empty()) ++dataset_line;
  const auto dataset = dataset_line < lines.size() ? split_blanks(lines[dataset_line])
                                                   : std::vector<std::string_view>{};
  if (dataset.size() != 2 || dataset[0] != "DATASET" || dataset[1] != "UNSTRUCTURED_GRID")
    throw InputError(source, line_location(dataset_line),
                     "expected DATASET UNSTRUCTURED_GRID, found " +
                         quoted(dataset_line < lines.size() ? lines[dataset_line] : ""));

  const std::uint64_t size = bytes.size();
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
  }
}

bool is_higher_order_tet(int cell_type) {
  return cell_type == VTK_QUADRATIC_TETRA || cell_type == VTK_HIGHER_ORDER_TETRAHEDRON ||
         cell_type == VTK_LAGRANGE_TETRAHEDRON || cell_type == VTK_BEZIER_TETRAHEDRON;
}

// Points and tets of a grid VTK has read without error.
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
  vtkDataArray* physical = grid->GetCellData()->GetArray("gmsh:physical");
  if (physical != nullptr &&
      (physical->GetNumberOfComponents() != 1 || physical->GetNumberOfTuples() != grid->GetNumberOfCells()))
    physical = nullptr;
  vtkNew<vtkIdList> cell_points;
  const vtkIdType cell_count = grid->GetNumberOfCells();
  for (vtkIdType cell = 0; cell < cell_count; ++cell) {
    const int type = grid->GetCellType(cell);
    if (is_higher_order_tet(type))
      throw InputError(source, "", "cell " + std::to_string(cell) +
                                       " is a second-order tetrahedron, which is not supported");
    if (type != VTK_TETRA) {
      builder.count_skipped_cells();
      continue;
    }
    grid->GetCellPoints(cell, cell_points);
    if (cell_points->GetNumberOfIds() != 4)
      throw InputError(source, "", "tetrahedron cell " + std::to_string(cell) + " has " +
                                       std::to_string(cell_points->GetNumberOfIds()) + " points");
    int tag = 0;
    if (physical != nullptr) {
      const double value = physical->GetTuple1(cell);
      if (value == static_cast<double>(static_cast<int>(value))) tag = static_cast<int>(value);
    }
    builder.add_tet(cell,
                    {cell_points->GetId(0), cell_points->GetId(1), cell_points->GetId(2),
                     cell_points->GetId(3)},
                    tag, {});
  }
  return builder.finish(format);
}

template <class Reader>
MeshFileData read_with_vtk(const std::filesystem::path& file, const std::string& format) {
  const std::string source = file.string();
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
  return convert_grid(reader->GetOutput(), source, format);
}

}  // namespace

MeshFileData read_vtk_legacy(const std::filesystem::path& file) {
  check_legacy_header_and_counts(read_file_bytes(file), file.string());
  return read_with_vtk<vtkUnstructuredGridReader>(file, "vtk legacy");
}

MeshFileData read_vtu(const std::filesystem::path& file) {
  read_file_bytes(file);  // an unreadable file is an InputError before VTK sees it
  vtkNew<vtkXMLUnstructuredGridReader> tester;
  if (!tester->CanReadFile(file.string().c_str()))
    throw InputError(file.string(), "", "not a VTK XML UnstructuredGrid (.vtu) file");
  return read_with_vtk<vtkXMLUnstructuredGridReader>(file, "vtu");
}

}  // namespace softcut::scenes::detail
