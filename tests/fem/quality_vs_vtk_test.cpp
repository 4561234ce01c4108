// The quality measures against VTK's vtkMeshQuality (Verdict) on the same cells: perturbed box
// meshes (both orientations) and the real meshes of ../shared/data.
//
// Tolerance. Both sides evaluate the same closed forms in double precision, in a different
// order of operations, on well-conditioned tets (no degenerate cell in these meshes). Measured
// worst relative differences: <= 5e-15 for the ratios; 4.6e-12 for the angles (bunny), because
// VTK takes acos of a normalised dot product, whose relative error grows like eps / theta^2 at
// small angles. kRelativeTolerance = 1e-10 leaves a factor 20 above that, while a wrong
// constant, power or edge is off by far more than 1e-6.

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/tet_quality.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::fem {
namespace {

constexpr double kRelativeTolerance = 1e-10;
// QAR is a mean of numbers in (0, 1]; its rounding error is ~ n eps.
constexpr double kQarTolerance = 1e-12;

// Which local corner of our tet becomes each VTK cell point.
using CornerOrder = std::array<int, 4>;
constexpr CornerOrder kSameOrder{0, 1, 2, 3};
// Verdict's TetMinAngle uses 180 - theta at the cell's local edges (0,2) and (1,3). These two
// orders move those positions to our edges (0,1), (2,3) and (0,3), (1,2), so across the three
// orders every edge is measured truly at least twice.
constexpr CornerOrder kSwap12{0, 2, 1, 3};
constexpr CornerOrder kSwap23{0, 1, 3, 2};

// One VTK tetra per live tet, in increasing tet id.
vtkSmartPointer<vtkUnstructuredGrid> to_vtk_grid(const TetMesh& mesh,
                                                 std::span<const Vec3> positions,
                                                 const CornerOrder& order) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.num_nodes()));
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
    points->SetPoint(static_cast<vtkIdType>(node), positions[node].data());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->Allocate(static_cast<vtkIdType>(mesh.num_tets()));
  mesh.for_each_tet([&](TetId, const TetNodes& nodes) {
    std::array<vtkIdType, 4> ids{};
    for (std::size_t i = 0; i < 4; ++i)
      ids[i] = nodes[static_cast<std::size_t>(order[i])];
    grid->InsertNextCell(VTK_TETRA, 4, ids.data());
  });
  return grid;
}

// vtkMeshQuality's per-cell "Quality" array for one tet measure (VTK_QUALITY_*).
std::vector<double> vtk_tet_measure(vtkUnstructuredGrid* grid, int measure) {
  vtkNew<vtkMeshQuality> filter;
  filter->SetInputData(grid);
  filter->SetTetQualityMeasure(measure);
  filter->Update();
  vtkDataArray* quality = filter->GetOutput()->GetCellData()->GetArray("Quality");
  std::vector<double> values(static_cast<std::size_t>(quality->GetNumberOfTuples()));
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = quality->GetTuple1(static_cast<vtkIdType>(i));
  return values;
}

double relative_error(double ours, double vtk) {
  return std::abs(ours - vtk) / std::max(std::abs(vtk), 1e-300);
}

// Largest relative error of one measure over all tets, with the tet where it occurs.
struct WorstError {
  double error = 0.0;
  std::size_t cell = 0;
  void add(std::size_t at, double ours, double vtk) {
    const double e = relative_error(ours, vtk);
    if (!(e <= error)) {  // also catches NaN
      error = e;
      cell = at;
    }
  }
};

void expect_within(const WorstError& worst, const std::string& what) {
  // Kept in the XML report (--gtest_output=xml) so the measured margin can be read off.
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.3g", worst.error);
  ::testing::Test::RecordProperty(what, text.data());
  EXPECT_LE(worst.error, kRelativeTolerance) << what << ": worst at VTK cell " << worst.cell;
}

// Compares every measure of every live tet against vtkMeshQuality, and QAR against the mean of
// 1 / TetEdgeRatio.
void expect_matches_vtk(const TetMesh& mesh, std::span<const Vec3> positions) {
  std::vector<TetQuality> ours;
  std::vector<std::array<double, 6>> dihedral;
  mesh.for_each_tet([&](TetId, const TetNodes& n) {
    const auto x = [&](std::size_t i) -> const Vec3& {
      return positions[static_cast<std::size_t>(n[i])];
    };
    ours.push_back(tet_quality(x(0), x(1), x(2), x(3)));
    dihedral.push_back(tet_dihedral_angles_deg(x(0), x(1), x(2), x(3)));
  });

  const auto grid = to_vtk_grid(mesh, positions, kSameOrder);
  const auto edge_ratio = vtk_tet_measure(grid, VTK_QUALITY_EDGE_RATIO);
  const auto radius_ratio = vtk_tet_measure(grid, VTK_QUALITY_RADIUS_RATIO);
  const auto aspect_ratio = vtk_tet_measure(grid, VTK_QUALITY_ASPECT_RATIO);
  const auto shape = vtk_tet_measure(grid, VTK_QUALITY_SHAPE);
  const auto aspect_frobenius = vtk_tet_measure(grid, VTK_QUALITY_ASPECT_FROBENIUS);
  const auto min_angle = vtk_tet_measure(grid, VTK_QUALITY_MIN_ANGLE);
  const auto min_angle_swap12 =
      vtk_tet_measure(to_vtk_grid(mesh, positions, kSwap12), VTK_QUALITY_MIN_ANGLE);
  const auto min_angle_swap23 =
      vtk_tet_measure(to_vtk_grid(mesh, positions, kSwap23), VTK_QUALITY_MIN_ANGLE);
  ASSERT_EQ(edge_ratio.size(), ours.size());

  WorstError edge, radius, aspect, mean_vs_shape, mean_vs_frobenius, verdict_angle, true_angle;
  double sum_inverse_edge_ratio = 0.0;
  for (std::size_t c = 0; c < ours.size(); ++c) {
    const TetQuality& q = ours[c];
    edge.add(c, q.edge_ratio, edge_ratio[c]);
    radius.add(c, q.radius_ratio, radius_ratio[c]);
    aspect.add(c, q.aspect_ratio, aspect_ratio[c]);
    // VTK 9.1 has no TetMeanRatio; TetShape is the same formula for V > 0 (0 for V <= 0), and
    // 1 / TetAspectFrobenius is its magnitude for any orientation.
    if (q.signed_volume > 0.0) mean_vs_shape.add(c, q.mean_ratio, shape[c]);
    mean_vs_frobenius.add(c, std::abs(q.mean_ratio), 1.0 / aspect_frobenius[c]);

    const auto& d = dihedral[c];
    const double verdict_form =
        std::min({d[0], 180.0 - d[1], d[2], d[3], 180.0 - d[4], d[5]});
    verdict_angle.add(c, verdict_form, min_angle[c]);
    // Over the three orders VTK sees every true angle and every supplement, so the smallest of
    // its three answers is min(theta_min, 180 - theta_max).
    const double vtk_over_orders = std::min({min_angle[c], min_angle_swap12[c], min_angle_swap23[c]});
    true_angle.add(c, std::min(q.min_dihedral_deg, 180.0 - q.max_dihedral_deg), vtk_over_orders);

    sum_inverse_edge_ratio += 1.0 / edge_ratio[c];
  }
  expect_within(edge, "edge ratio vs TetEdgeRatio");
  expect_within(radius, "radius ratio vs TetRadiusRatio");
  expect_within(aspect, "aspect ratio vs TetAspectRatio");
  expect_within(mean_vs_shape, "mean ratio vs TetShape");
  expect_within(mean_vs_frobenius, "|mean ratio| vs 1 / TetAspectFrobenius");
  expect_within(verdict_angle, "Verdict min-angle form vs TetMinAngle");
  expect_within(true_angle, "min(theta_min, 180 - theta_max) vs TetMinAngle over 3 orders");

  const MeshQualityReport report = measure_mesh_quality(mesh, positions);
  EXPECT_NEAR(report.qar, sum_inverse_edge_ratio / static_cast<double>(ours.size()), kQarTolerance);
}

// A box mesh whose nodes are moved by up to 0.1 cell in each coordinate (seeded): less than
// half the smallest Kuhn-tet height (1/sqrt(2) cell), so every tet stays positive.
TetMesh perturbed_box() {
  TetMesh mesh = make_box_mesh({.min_corner = Vec3(0, 0, 0),
                                .max_corner = Vec3(4, 3, 3),
                                .cells = {4, 3, 3}});
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> offset(-0.1, 0.1);
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    const auto id = static_cast<NodeId>(node);
    mesh.set_rest_position(id, mesh.rest_position(id) + Vec3(offset(rng), offset(rng), offset(rng)));
  }
  return mesh;
}

TEST(QualityVsVtk, PerturbedBoxMesh) {
  const TetMesh mesh = perturbed_box();
  for (TetId tet : mesh.live_tets()) ASSERT_GT(mesh.signed_volume(tet), 0.0);
  expect_matches_vtk(mesh, mesh.rest_positions());
}

TEST(QualityVsVtk, MixedOrientationsFollowVtkSignConventions) {
  // Every third tet with two nodes swapped: inverted cells, which VTK measures too.
  const TetMesh box = perturbed_box();
  TetMesh mesh;
  for (const Vec3& x : box.rest_positions()) mesh.add_node(x);
  int count = 0;
  box.for_each_tet([&](TetId, const TetNodes& n) {
    mesh.add_tet(count++ % 3 == 0 ? TetNodes{n[1], n[0], n[2], n[3]} : n);
  });
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.inverted, (box.num_tets() + 2) / 3);
  expect_matches_vtk(mesh, mesh.rest_positions());
}

TEST(QualityVsVtk, DeformedPositions) {
  // The same comparison on a sheared and stretched copy, passed as positions (not rest shape).
  const TetMesh mesh = perturbed_box();
  std::vector<Vec3> deformed;
  for (const Vec3& x : mesh.rest_positions())
    deformed.emplace_back(x.x() + 0.3 * x.y(), 1.5 * x.y(), 0.8 * x.z() + 0.1 * x.x());
  expect_matches_vtk(mesh, deformed);
}

class QualityVsVtkRealMesh : public ::testing::TestWithParam<const char*> {};

TEST_P(QualityVsVtkRealMesh, EveryTetMatches) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, GetParam());
  const scenes::MeshFileData data = scenes::read_mesh(path);
  ASSERT_GT(data.mesh.num_tets(), 0u);
  expect_matches_vtk(data.mesh, data.mesh.rest_positions());
}

INSTANTIATE_TEST_SUITE_P(SharedData, QualityVsVtkRealMesh,
                         ::testing::Values("sofa/liver.msh", "sofa/liver2.msh", "ipc/bunny.msh",
                                           "ipc/bar-2523.msh"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace softcut::fem
