#pragma once
// ElasticBody: a TetMesh plus its material and the per-tet rest data of the element kernel.
//
// Rest data is stored per tet slot (TetMesh::tet_slot_count()), so after a cut only the added
// tets need update_rest_data(); removed tets' slots keep stale data that nobody reads.

#include <span>
#include <vector>

#include "softcut/fem/material.h"
#include "softcut/fem/tet_mesh.h"
#include "softcut/fem/tet_rest_data.h"

namespace softcut::fem {

class ElasticBody {
 public:
  // Keeps a reference to `mesh`, which must outlive the body. Validates the material and computes
  // rest data for every live tet (throws std::invalid_argument naming a degenerate tet).
  ElasticBody(const TetMesh& mesh, const Material& material);

  const TetMesh& mesh() const { return *mesh_; }
  const Material& material() const { return material_; }
  const LameParameters& lame() const { return lame_; }
  std::size_t num_nodes() const { return mesh_->num_nodes(); }
  std::size_t num_dofs() const { return 3 * mesh_->num_nodes(); }

  const TetRestData& rest_data(TetId tet) const { return rest_data_[static_cast<std::size_t>(tet)]; }

  // Recomputes the rest data of the given live tets (e.g. those a cut added), growing the per-slot
  // array to the mesh's current slot count.
  void update_rest_data(std::span<const TetId> tets);

 private:
  TetRestData compute_for(TetId tet) const;

  const TetMesh* mesh_;
  Material material_;
  LameParameters lame_;
  std::vector<TetRestData> rest_data_;  // per tet slot
};

}  // namespace softcut::fem
