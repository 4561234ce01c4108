#pragma once
// Mesh generators for tests, benchmarks and scenes.

#include <array>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// An axis-aligned box [min, max] split into cells[0] x cells[1] x cells[2] cubes, each cube into
// six tets around its main diagonal (Freudenthal/Kuhn subdivision). Every cube is split the same
// way, so neighbouring cubes share their face diagonals and the mesh is conforming. All tets are
// positively oriented. With the default numbering (x_fastest) node (i, j, k) has id
// i + (cells[0]+1) * (j + (cells[1]+1) * k).

// The order of a box mesh's node ids (and of its cubes' tets). x_fastest: id = i + (nx + 1)
// (j + (ny + 1) k). longest_axis_slowest: the axis of the longest extent (ties: the first axis)
// varies slowest, the other two keep x-before-y-before-z order. That is the axis along which the
// threaded assembly gives each thread a slab (CorotationalAssembler), and a slab is then one
// contiguous range of rows and of tets; with near-cubic cells a node's neighbours are also within
// two cross-sections of ids (a banded matrix). On the 10 x 1 x 1 beam this made the two-thread
// assembly 1.1-1.4x faster than x_fastest (benchmarks/results/microbenchmarks/assembly-numbering.md).
enum class BoxNumbering { x_fastest, longest_axis_slowest };

struct BoxMeshSpec {
  Vec3 min_corner{0.0, 0.0, 0.0};
  Vec3 max_corner{1.0, 1.0, 1.0};
  std::array<int, 3> cells{1, 1, 1};
  BoxNumbering numbering = BoxNumbering::x_fastest;
};
TetMesh make_box_mesh(const BoxMeshSpec& spec);

// The 10 x 1 x 1 cantilever beam along x (from x = 0) with `cells_across` cubes across its
// 1 x 1 section and 10 * cells_across along its length: 60 * cells_across^3 tets, numbered
// with x (the length) slowest.
TetMesh make_beam_mesh(int cells_across);

}  // namespace softcut::fem
