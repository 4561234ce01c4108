#pragma once
// Exact comparison of two meshes, for round-trip tests: written files must read back bit-exact.

#include <gtest/gtest.h>

#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::testing {

// Every node of `b` equals `a`'s bit for bit, and b's live tets, in increasing id order, equal
// a's live tets in increasing id order (files renumber tets and drop dead slots).
inline void expect_same_mesh(const fem::TetMesh& a, const fem::TetMesh& b) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_tets(), b.num_tets());
  for (std::size_t node = 0; node < a.num_nodes(); ++node)
    ASSERT_EQ(a.rest_position(static_cast<fem::NodeId>(node)),
              b.rest_position(static_cast<fem::NodeId>(node)))
        << "node " << node << " differs (round trips must be bit-exact)";
  const std::vector<fem::TetId> a_tets = a.live_tets();
  const std::vector<fem::TetId> b_tets = b.live_tets();
  for (std::size_t i = 0; i < a_tets.size(); ++i)
    ASSERT_EQ(a.tet(a_tets[i]), b.tet(b_tets[i])) << "tet " << i << " differs";
}

}  // namespace softcut::testing
