#include "softcut/fem/elastic_body.h"

#include <stdexcept>
#include <string>

namespace softcut::fem {

ElasticBody::ElasticBody(const TetMesh& mesh, const Material& material)
    : mesh_(&mesh), material_(material), lame_(lame_parameters(material)) {
  // A quarter of spare slots, so that the first cuts append without re-allocating every slot.
  rest_data_.reserve(mesh.tet_slot_count() + mesh.tet_slot_count() / 4 + 64);
  rest_data_.resize(mesh.tet_slot_count());
  mesh.for_each_tet([&](TetId tet, const TetNodes&) {
    rest_data_[static_cast<std::size_t>(tet)] = compute_for(tet);
  });
}

void ElasticBody::update_rest_data(std::span<const TetId> tets) {
  const std::size_t slots = mesh_->tet_slot_count();
  if (slots > rest_data_.capacity()) rest_data_.reserve(slots + slots / 4 + 64);
  rest_data_.resize(slots);
  for (TetId tet : tets) {
    if (!mesh_->is_live(tet))
      throw std::invalid_argument("ElasticBody::update_rest_data: tet " + std::to_string(tet) +
                                  " is not live");
    rest_data_[static_cast<std::size_t>(tet)] = compute_for(tet);
  }
}

TetRestData ElasticBody::compute_for(TetId tet) const {
  const TetNodes& nodes = mesh_->tet(tet);
  std::array<Vec3, 4> rest_positions;
  for (int a = 0; a < 4; ++a) rest_positions[a] = mesh_->rest_position(nodes[a]);
  try {
    return compute_tet_rest_data(rest_positions, lame_);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("ElasticBody: tet " + std::to_string(tet) + ": " + error.what());
  }
}

}  // namespace softcut::fem
