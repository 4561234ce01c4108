// .vtu and legacy .vtk through VTK's writers, into an AtomicFile's temporary.

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <stdexcept>
#include <string>

#include "softcut/scenes/atomic_file.h"
#include "softcut/scenes/mesh_writer.h"
#include "vtk_error_observer.h"

namespace softcut::scenes {
namespace {

constexpr const char* kTetIdArray = "tet_id";

vtkNew<vtkDoubleArray> make_array(const std::string& name, int components,
                                  const std::vector<double>& values, std::size_t tuples,
                                  const std::string& kind) {
  if (components < 1)
    throw std::invalid_argument(kind + " field '" + name + "' has " + std::to_string(components) +
                                " components");
  if (values.size() != static_cast<std::size_t>(components) * tuples)
    throw std::invalid_argument(kind + " field '" + name + "' has " +
                                std::to_string(values.size()) + " values, expected " +
                                std::to_string(components) + " x " + std::to_string(tuples));
  vtkNew<vtkDoubleArray> array;
  array->SetName(name.c_str());
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  return array;
}

// All nodes at `positions` (or rest positions) and the live tets, with the "tet_id" array.
vtkNew<vtkUnstructuredGrid> make_grid(const fem::TetMesh& mesh,
                                      std::span<const fem::Vec3> positions) {
  if (positions.empty()) positions = mesh.rest_positions();
  if (positions.size() != mesh.num_nodes())
    throw std::invalid_argument("write_vtu: " + std::to_string(positions.size()) +
                                " positions for " + std::to_string(mesh.num_nodes()) + " nodes");
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(positions.size()));
  for (std::size_t node = 0; node < positions.size(); ++node)
    points->SetPoint(static_cast<vtkIdType>(node), positions[node].data());

  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(mesh.num_tets()),
                       static_cast<vtkIdType>(4 * mesh.num_tets()));
  vtkNew<vtkIntArray> tet_ids;
  tet_ids->SetName(kTetIdArray);
  tet_ids->SetNumberOfComponents(1);
  tet_ids->Allocate(static_cast<vtkIdType>(mesh.num_tets()));
  mesh.for_each_tet([&](fem::TetId tet, const fem::TetNodes& nodes) {
    const vtkIdType ids[4] = {nodes[0], nodes[1], nodes[2], nodes[3]};
    cells->InsertNextCell(4, ids);
    tet_ids->InsertNextValue(tet);
  });
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_TETRA, cells);
  grid->GetCellData()->AddArray(tet_ids);
  return grid;
}

template <class Writer>
void run_writer(Writer* writer, vtkUnstructuredGrid* grid, const std::filesystem::path& file) {
  AtomicFile atomic(file);
  vtkNew<detail::VtkErrorObserver> observer;
  observer->watch(writer);
  writer->SetInputData(grid);
  writer->SetFileName(atomic.temporary().string().c_str());
  const int written = writer->Write();
  if (observer->has_error() || written == 0)
    throw std::runtime_error("cannot write " + file.string() + ": " +
                             (observer->has_error() ? observer->first_error() : "VTK writer failed"));
  atomic.commit();
}

}  // namespace

void write_vtu(const std::filesystem::path& file, const fem::TetMesh& mesh,
               std::span<const fem::Vec3> positions, const VtuFields& fields) {
  vtkNew<vtkUnstructuredGrid> grid = make_grid(mesh, positions);
  for (const PointField& field : fields.point_data)
    grid->GetPointData()->AddArray(
        make_array(field.name, field.components, field.values, mesh.num_nodes(), "point"));
  for (const CellField& field : fields.cell_data) {
    if (field.name == kTetIdArray)
      throw std::invalid_argument("cell field name 'tet_id' is reserved for the tet slot ids");
    grid->GetCellData()->AddArray(
        make_array(field.name, field.components, field.values, mesh.num_tets(), "cell"));
  }
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  // Appended raw binary: the doubles go to the file as they are, so reading back is bit-exact.
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetHeaderTypeToUInt64();
  run_writer(writer.Get(), grid, file);
}

void write_vtk_legacy(const std::filesystem::path& file, const fem::TetMesh& mesh) {
  vtkNew<vtkUnstructuredGrid> grid = make_grid(mesh, {});
  vtkNew<vtkUnstructuredGridWriter> writer;
  writer->SetFileTypeToBinary();
  run_writer(writer.Get(), grid, file);
}

}  // namespace softcut::scenes
