#pragma once
// Mesh generators for tests, benchmarks and scenes.

#include <array>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// An axis-aligned box [min, max] split into cells[0] x cells[1] x cells[2] cubes, each cube into
// six tets around its main diagonal (Freudenthal/Kuhn subdivision). Every cube is split the same
// way, so neighbouring cubes share their face diagonals and the mesh is conforming. All tets are
// positively oriented. Node (i, j, k) has id i + (cells[0]+1) * (j + (cells[1]+1) * k).
struct BoxMeshSpec {
  Vec3 min_corner{0.0, 0.0, 0.0};
  Vec3 max_corner{1.0, 1.0, 1.0};
  std::array<int, 3> cells{1, 1, 1};
};
TetMesh make_box_mesh(const BoxMeshSpec& spec);

// The 10 x 1 x 1 cantilever beam along x (from x = 0) with `cells_across` cubes across its
// 1 x 1 section and 10 * cells_across along its length: 60 * cells_across^3 tets.
TetMesh make_beam_mesh(int cells_across);

}  // namespace softcut::fem
