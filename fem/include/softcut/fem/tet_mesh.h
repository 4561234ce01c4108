#pragma once
// TetMesh: topology and rest geometry of a tetrahedral mesh that cutting edits in place.
//
// What stays valid across edits (DESIGN.md, "The mesh"):
//  - Nodes are append-only: add_node() returns the next id; no node is ever renumbered or removed.
//    A node that no tet references any more simply stays (a cut may orphan temporary nodes).
//  - Tets live in slots. add_tet() reuses the most recently freed slot, otherwise appends; a tet id
//    stays valid until remove_tet() frees that slot. Arrays indexed by tet id must be sized by
//    tet_slot_count(), not num_tets().
//  - Face adjacency and node-to-tet incidence are maintained incrementally by add_tet/remove_tet,
//    so neighbourhood queries after a local edit cost O(local), never a rebuild.
//
// The mesh never checks orientation or quality on insertion (a cutter may build a tet before it
// knows which side it is on); validate() reports every violated invariant.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "softcut/fem/mesh_keys.h"

namespace softcut::fem {

using Vec3 = Eigen::Vector3d;

// A boundary triangle: `local_face` of `tet`, with `nodes` ordered so the normal points outward.
struct BoundaryFace {
  TetId tet = kInvalidTet;
  int local_face = -1;
  std::array<NodeId, 3> nodes{};
};

// One violated invariant found by TetMesh::validate().
struct MeshViolation {
  enum class Kind {
    non_finite_position,     // a node's rest position has a NaN or Inf coordinate
    bad_node_reference,      // a tet refers to a node id that does not exist
    repeated_node,           // a tet uses the same node twice
    non_positive_volume,     // signed volume <= 0 (inverted or degenerate)
    overfull_face,           // a face shared by more than two tets
    inconsistent_face_orientation,  // two tets induce the same orientation on their shared face
    open_boundary_edge,      // a boundary half-edge with no opposite half-edge (hole, T-junction)
    non_manifold_boundary_edge,     // a boundary edge used by more than two boundary faces
    non_manifold_boundary_vertex,   // boundary faces around a vertex form more than one fan
    incidence_mismatch,      // internal adjacency out of sync with the tets (a bug, not bad input)
  };
  Kind kind;
  std::vector<TetId> tets;    // tets involved, if any
  std::vector<NodeId> nodes;  // nodes involved (a face, an edge, a vertex), if any
  std::string message;        // human-readable, names the ids
};

std::string to_string(MeshViolation::Kind kind);

class TetMesh {
 public:
  TetMesh() = default;

  // ---- Nodes (append-only) ----
  NodeId add_node(const Vec3& rest_position);
  std::size_t num_nodes() const { return rest_positions_.size(); }
  const Vec3& rest_position(NodeId node) const;
  std::span<const Vec3> rest_positions() const { return rest_positions_; }
  // Moves a node's rest position (node snapping); topology is unchanged.
  void set_rest_position(NodeId node, const Vec3& rest_position);

  // ---- Tets (slots with a free list) ----
  // Throws std::invalid_argument if a node id is out of range or repeated.
  TetId add_tet(const TetNodes& nodes);
  // Throws std::invalid_argument if `tet` is not a live tet.
  void remove_tet(TetId tet);
  bool is_live(TetId tet) const;
  std::size_t num_tets() const { return num_live_tets_; }
  std::size_t tet_slot_count() const { return tets_.size(); }
  const TetNodes& tet(TetId tet) const;
  // Live tet ids in increasing order.
  std::vector<TetId> live_tets() const;
  template <class Visitor>
  void for_each_tet(Visitor&& visit) const {
    for (std::size_t slot = 0; slot < tets_.size(); ++slot)
      if (live_[slot]) visit(static_cast<TetId>(slot), tets_[slot]);
  }

  // ---- Adjacency (maintained incrementally) ----
  std::span<const TetId> tets_of_node(NodeId node) const;
  // The other tet sharing `local_face` of `tet`, or kInvalidTet on the boundary
  // (or if the face is overfull, which validate() reports).
  TetId neighbor_across_face(TetId tet, int local_face) const;
  // Tets holding this face (0, 1, 2, or more for an invalid mesh).
  std::vector<TetId> tets_of_face(const FaceKey& face) const;
  // Live tets containing both nodes of the edge.
  std::vector<TetId> tets_of_edge(const EdgeKey& edge) const;
  bool is_boundary_face(TetId tet, int local_face) const;
  std::vector<BoundaryFace> boundary_faces() const;
  std::size_t num_boundary_faces() const;

  // ---- Derived classifications ----
  // Per node: true if the node lies on a boundary face.
  std::vector<bool> surface_node_flags() const;
  bool is_surface_node(NodeId node) const;
  // Hull tet (Zhang et al. 2009, Fig. 4): a tet with at least one surface vertex. Core: the rest.
  bool is_hull_tet(TetId tet) const;
  // Per tet slot: true for hull tets (false for dead slots).
  std::vector<bool> hull_tet_flags() const;

  // Face-connected components: two tets are connected if they share a face.
  // Returns a label per tet slot (-1 for dead slots), labels 0..count-1 in order of first tet.
  struct Components {
    std::vector<int> label_of_tet;
    int count = 0;
  };
  Components connected_components() const;

  // ---- Geometry (rest configuration) ----
  double signed_volume(TetId tet) const;
  double total_volume() const;

  // Every violated invariant (empty = valid). See MeshViolation::Kind for the list.
  std::vector<MeshViolation> validate() const;

 private:
  // Tets holding a face. Only two fit in the entry; further ones (an invalid mesh) go to
  // overfull_faces_ so that validate() can name them and remove_tet() stays exact.
  struct FaceUse {
    std::array<TetId, 2> tets{kInvalidTet, kInvalidTet};
  };

  void check_node(NodeId node, const char* where) const;
  void check_live(TetId tet, const char* where) const;
  void attach_face(const FaceKey& face, TetId tet);
  void detach_face(const FaceKey& face, TetId tet);

  std::vector<Vec3> rest_positions_;
  std::vector<TetNodes> tets_;
  std::vector<char> live_;  // per slot; char, not vector<bool>, for cheap access
  std::vector<TetId> free_slots_;
  std::size_t num_live_tets_ = 0;
  std::vector<std::vector<TetId>> tets_of_node_;
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> face_uses_;
  std::unordered_multimap<FaceKey, TetId, FaceKeyHash> overfull_faces_;
};

// Signed volume of the tet (p0, p1, p2, p3): det(p1 - p0, p2 - p0, p3 - p0) / 6.
double signed_tet_volume(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3);

}  // namespace softcut::fem
