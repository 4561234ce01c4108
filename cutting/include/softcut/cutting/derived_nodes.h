#pragma once
// Nodes a cutter places at the mean of other nodes: the face midpoints and centres of symmetric
// subdivision (subdivision_pattern.h, FaceRule::chord_midpoint). A derived node keeps following
// its parents: when an edge point or a front node moves (the blade moves on, or
// cut_point_placement.h moves it inside its face or edge), the nodes derived from it move with
// it, in the rest shape and in the current one, and the FEM hears of it through the step's
// TopologyChange (a moved node listed after its parents).
//
// No derived node is a parent: a midpoint is the mean of two edge-point copies, a centre of two
// front nodes or of edge-point copies, so one pass in id order places them all.

#include <algorithm>
#include <array>
#include <map>
#include <span>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "softcut/cutting/pattern_node.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

class DerivedNodes {
 public:
  // The node of `key` (a face midpoint or a centre, its face or tet; the side in key.vertex is not
  // part of the name) over `parents`, or fem::kInvalidNode. A derived node is named by where it
  // lies and by its parents' node ids, not by its side: where the parents of two sides are the
  // same nodes (edge points the non-progressive cutter keeps joined while a tet around their edge
  // waits) the two sides share one node, and it parts when a parent is duplicated, as the edge
  // points do.
  fem::NodeId find(const MeshPatternNode& key, std::span<const fem::NodeId> parents) const;

  // The node of `key` over `parents` (2 or 3 existing nodes): found, or made at their mean in the
  // rest shape of `mesh` and the current shape of `grid` and listed in change.new_nodes. A new
  // centre takes, where it can, a node its tet released (release_centres): that node moves to the
  // new mean and is listed in change.moved_nodes, so a tet subdivided again leaves no unused
  // centre behind (not a node made in this change: a new node's parents must be older). Throws
  // std::invalid_argument for a key of another kind or a wrong parent count.
  fem::NodeId make(const MeshPatternNode& key, std::span<const fem::NodeId> parents,
                   fem::TetMesh& mesh, TrackingGrid& grid, TopologyChange& change);

  // The sub-tets of `pattern` on `tet` in mesh nodes: its derived nodes first (make, over parents
  // named by `node_for`), then every other corner through `node_for` (a callable taking a
  // MeshPatternNode of kind vertex, edge point or face point and returning its node).
  template <class NodeFor>
  std::vector<fem::TetNodes> sub_tets(const SubdivisionPattern& pattern, const fem::TetNodes& tet,
                                      NodeFor&& node_for, fem::TetMesh& mesh, TrackingGrid& grid,
                                      TopologyChange& change);

  // The tet (its nodes, any order) is subdivided again: its centres, whose sub-tets are gone,
  // follow nothing any more and may be taken by the next centres made for it.
  void release_centres(const fem::TetNodes& tet);

  // Places the nodes derived from `parent` at their parents' mean again; returns them.
  std::vector<fem::NodeId> follow(fem::NodeId parent, fem::TetMesh& mesh, TrackingGrid& grid) const;

  // The parents of `node`; empty if it is not a derived node.
  std::span<const fem::NodeId> parents_of(fem::NodeId node) const;

  // Places every node derived from a node made or moved in `change` again; with `record`, lists
  // each in change.moved_nodes where the FEM needs it: an older node, or one made in this change
  // whose parent is an older node that moves (the FEM places new nodes before it moves any).
  // Call with `record` once per change, last.
  void follow_change(TopologyChange& change, fem::TetMesh& mesh, TrackingGrid& grid, bool record) const;

  bool empty() const { return derivation_.empty(); }

  // The cut is finished (the blade withdrawn): its derived nodes are ordinary nodes from now on,
  // which follow nothing. A later cut may move their parents (a snap of a crossing second cut moves
  // an edge point of the first onto its cut), and the first cut's tets, finished, must not move with
  // it.
  void forget_all();

  // What names a derived node: kind, face (midpoint) or sorted tet (centre), sorted parents padded
  // with kInvalidNode. Public for whoever predicts the names an edit would make (the
  // non-progressive cutter's opening prediction).
  struct Key {
    PatternNodeKind kind = PatternNodeKind::centre;
    fem::FaceKey face{{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode}};
    fem::TetNodes tet{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode};
    std::array<fem::NodeId, 3> parents{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode};

    friend auto operator<=>(const Key&, const Key&) = default;
  };
  // Throws std::invalid_argument for a key of another kind or a wrong parent count.
  static Key key_of(const MeshPatternNode& node, std::span<const fem::NodeId> parents);

 private:
  struct Derivation {
    std::vector<fem::NodeId> parents;
    PatternNodeKind kind = PatternNodeKind::centre;
    fem::NodeId side = fem::kInvalidNode;
  };
  // The node's place and its CutNode record (equal weights over its parents).
  CutNode placed(fem::NodeId node, const Derivation& derivation, const fem::TetMesh& mesh,
                 std::span<const fem::Vec3> current, fem::Vec3& rest_out, fem::Vec3& current_out) const;
  void forget(fem::NodeId node);
  // Places `node` at its parents' mean (rest and current shape, only what changed); its record.
  CutNode place(fem::NodeId node, fem::TetMesh& mesh, TrackingGrid& grid) const;
  // A centre `sorted_tet` released that this change did not make, or kInvalidNode.
  fem::NodeId take_spare_centre(const fem::TetNodes& sorted_tet, const TopologyChange& change);

  std::map<Key, fem::NodeId> node_of_;
  std::unordered_map<fem::NodeId, Derivation> derivation_;
  std::unordered_multimap<fem::NodeId, fem::NodeId> derived_from_;  // parent -> derived node
  std::map<fem::TetNodes, std::vector<Key>> centres_of_tet_;  // keys in node_of_
  std::map<fem::TetNodes, std::vector<fem::NodeId>> spare_centres_;  // released, by sorted tet
};

// The sub-tets of `pattern` on `tet` in mesh nodes: each derived node through `derive` (a callable
// taking its MeshPatternNode key and its parents' nodes, named first by `node_for`), every other
// corner through `node_for` (a MeshPatternNode of kind vertex, edge point or face point -> its
// node). DerivedNodes::sub_tets makes the derived nodes; the non-progressive cutter's opening
// prediction gives them provisional ids with the same callables, so both name them alike.
template <class NodeFor, class Derive>
std::vector<fem::TetNodes> resolve_sub_tets(const SubdivisionPattern& pattern, const fem::TetNodes& tet,
                                            NodeFor&& node_for, Derive&& derive) {
  std::vector<std::pair<PatternNode, fem::NodeId>> derived;  // a handful: a linear search
  std::vector<fem::NodeId> parents;
  for (const DerivedNode& node : pattern.derived) {
    parents.clear();
    for (const PatternNode& parent : node.parents) parents.push_back(node_for(mesh_node(parent, tet)));
    derived.emplace_back(node.node, derive(mesh_node(node.node, tet), std::span<const fem::NodeId>(parents)));
  }
  std::vector<fem::TetNodes> result;
  result.reserve(pattern.tets.size());
  for (const auto& sub_tet : pattern.tets) {
    fem::TetNodes ids{};
    for (std::size_t k = 0; k < 4; ++k) {
      const PatternNode& corner = sub_tet[k];
      if (corner.kind == PatternNodeKind::face_midpoint || corner.kind == PatternNodeKind::centre) {
        const auto found = std::find_if(derived.begin(), derived.end(),
                                        [&](const auto& made) { return made.first == corner; });
        if (found == derived.end())
          throw std::logic_error("resolve_sub_tets: the pattern uses " + to_string(corner) + " without deriving it");
        ids[k] = found->second;
      } else {
        ids[k] = node_for(mesh_node(corner, tet));
      }
    }
    result.push_back(ids);
  }
  return result;
}

template <class NodeFor>
std::vector<fem::TetNodes> DerivedNodes::sub_tets(const SubdivisionPattern& pattern, const fem::TetNodes& tet,
                                                  NodeFor&& node_for, fem::TetMesh& mesh, TrackingGrid& grid,
                                                  TopologyChange& change) {
  return resolve_sub_tets(pattern, tet, node_for, [&](const MeshPatternNode& key, std::span<const fem::NodeId> parents) {
    return make(key, parents, mesh, grid, change);
  });
}

}  // namespace softcut::cutting
