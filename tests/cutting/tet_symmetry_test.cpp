#include "softcut/cutting/tet_symmetry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {
namespace {

TEST(TetSymmetry, TwentyFourDistinctPermutationsTwelveMirrors) {
  const auto& all = tet_symmetries();
  std::set<std::array<int, 4>> images;
  int mirrors = 0;
  for (const TetPermutation& p : all) {
    images.insert(p.image());
    if (p.is_mirror()) ++mirrors;
  }
  EXPECT_EQ(images.size(), 24u);
  EXPECT_EQ(mirrors, 12);
  EXPECT_EQ(all.front(), TetPermutation());
}

TEST(TetSymmetry, EdgeAndFaceActionFollowVertices) {
  for (const TetPermutation& p : tet_symmetries()) {
    for (int e = 0; e < kTetEdgeCount; ++e) {
      const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const auto& image_ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(p.edge(e))];
      std::set<int> expected{p.vertex(ends[0]), p.vertex(ends[1])};
      EXPECT_EQ(expected, (std::set<int>{image_ends[0], image_ends[1]}));
    }
    for (int f = 0; f < kTetFaceCount; ++f) {
      std::set<int> image_of_face;
      for (int v : fem::kLocalFaceVertices[static_cast<std::size_t>(f)]) image_of_face.insert(p.vertex(v));
      const auto& target = fem::kLocalFaceVertices[static_cast<std::size_t>(p.face(f))];
      EXPECT_EQ(image_of_face, (std::set<int>(target.begin(), target.end())));
    }
  }
}

TEST(TetSymmetry, InverseAndComposition) {
  for (const TetPermutation& p : tet_symmetries()) {
    EXPECT_EQ(p.then(p.inverse()), TetPermutation());
    EXPECT_EQ(p.inverse().is_mirror(), p.is_mirror());
    for (const TetPermutation& q : tet_symmetries()) {
      const TetPermutation pq = p.then(q);
      for (int v = 0; v < kTetVertexCount; ++v) EXPECT_EQ(pq.vertex(v), q.vertex(p.vertex(v)));
      EXPECT_EQ(pq.is_mirror(), p.is_mirror() != q.is_mirror());
    }
  }
}

TEST(TetSymmetry, IncidenceTablesAgreeWithMeshKeys) {
  for (int f = 0; f < kTetFaceCount; ++f) {
    const auto& corners = fem::kLocalFaceVertices[static_cast<std::size_t>(f)];
    for (int e : edges_of_face(f)) {
      const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      EXPECT_NE(std::find(corners.begin(), corners.end(), ends[0]), corners.end());
      EXPECT_NE(std::find(corners.begin(), corners.end(), ends[1]), corners.end());
      const auto faces = faces_of_edge(e);
      EXPECT_TRUE(faces[0] == f || faces[1] == f);
    }
  }
  for (int f = 0; f < kTetFaceCount; ++f)
    for (int g = 0; g < kTetFaceCount; ++g)
      if (f != g) {
        const auto faces = faces_of_edge(edge_between_faces(f, g));
        EXPECT_EQ((std::set<int>{faces[0], faces[1]}), (std::set<int>{f, g}));
      }
  EXPECT_EQ(local_edge_between(2, 1), 3);
  EXPECT_THROW(local_edge_between(1, 1), std::invalid_argument);
  EXPECT_THROW(faces_of_edge(6), std::invalid_argument);
  EXPECT_THROW(TetPermutation({0, 1, 1, 3}), std::invalid_argument);
}

// The 64 cut-edge masks are the labelled graphs on 4 vertices: 11 classes under S4 (the
// unlabelled graphs), 12 under rotations only (one graph, the 3-path, is chiral).
TEST(TetSymmetry, EdgeMaskClasses) {
  auto count_orbits = [](bool rotations_only) {
    std::set<int> canonical_masks;
    for (int mask = 0; mask < 64; ++mask) {
      int best = mask;
      for (const TetPermutation& p : tet_symmetries())
        if (!rotations_only || !p.is_mirror())
          best = std::min(best, static_cast<int>(p.edge_mask(static_cast<std::uint8_t>(mask))));
      canonical_masks.insert(best);
    }
    return canonical_masks.size();
  };
  EXPECT_EQ(count_orbits(false), 11u);
  EXPECT_EQ(count_orbits(true), 12u);
}

}  // namespace
}  // namespace softcut::cutting
