#include "softcut/cutting/spatial_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "softcut/fem/mesh_generators.h"

namespace softcut::cutting {
namespace {

std::vector<fem::TetId> brute_force(const fem::TetMesh& mesh, const Eigen::AlignedBox3d& box) {
  std::vector<fem::TetId> found;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes& nodes) {
    if (SpatialGrid::tet_box(nodes, mesh.rest_positions()).intersects(box)) found.push_back(t);
  });
  return found;
}

TEST(SpatialGrid, QueriesEqualABruteForceScanBeforeAndAfterLocalEdits) {
  fem::BoxMeshSpec spec;
  spec.cells = {5, 4, 3};
  fem::TetMesh mesh = fem::make_box_mesh(spec);
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  EXPECT_EQ(grid.size(), mesh.num_tets());
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-0.2, 1.2), extent(0.0, 0.4);
  for (int sample = 0; sample < 500; ++sample) {
    const Eigen::Vector3d low(uniform(random), uniform(random), uniform(random));
    const Eigen::AlignedBox3d box(
        low, low + Eigen::Vector3d(extent(random), extent(random), extent(random)));
    ASSERT_EQ(grid.query(box), brute_force(mesh, box)) << "sample " << sample;
    if (sample % 50 == 49) {  // remove a tet from both, as a cut does
      const fem::TetId victim =
          mesh.live_tets()[static_cast<std::size_t>(sample) % mesh.num_tets()];
      grid.remove(victim);
      mesh.remove_tet(victim);
    }
  }
  // A box larger than the occupied grid takes the other path and agrees too.
  const Eigen::AlignedBox3d huge(Eigen::Vector3d::Constant(-100), Eigen::Vector3d::Constant(100));
  EXPECT_EQ(grid.query(huge), brute_force(mesh, huge));
}

TEST(SpatialGrid, BadUseThrows) {
  EXPECT_THROW(SpatialGrid(0.0), std::invalid_argument);
  EXPECT_THROW(SpatialGrid(std::nan("")), std::invalid_argument);
  SpatialGrid grid(0.5);
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  grid.insert(7, box);
  EXPECT_THROW(grid.insert(7, box), std::invalid_argument);
  EXPECT_THROW(grid.remove(8), std::invalid_argument);
  Eigen::AlignedBox3d empty;
  empty.setEmpty();
  EXPECT_THROW(grid.insert(9, empty), std::invalid_argument);
  EXPECT_EQ(grid.query(box), std::vector<fem::TetId>{7});
}

}  // namespace
}  // namespace softcut::cutting
