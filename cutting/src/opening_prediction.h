#pragma once
// The local mesh the non-progressive cutter's next edit would give, predicted without editing,
// and the boundary defects validate() would report in it (NonProgressiveCutter, README
// "Non-progressive": the opening order).
//
// Why: a crack triangle is open (its two sides are separate boundary faces) as soon as one of its
// points is duplicated. Where the points that stay joined border open triangles on both sides of
// a crack segment, that segment becomes a boundary edge of four faces, and a joined point can end
// up between two open sheets (two fans of boundary faces at one node). Before edge points open,
// or a vertex snaps, the cutter asks this prediction whether that would happen.
//
// The prediction builds the sub-tets the tracked tets would get with the same patterns and the
// same node naming as the edit (NonProgressiveCutter::node_for without its side effects; nodes
// the edit would create get provisional ids from `first_new_id` on), and takes every other tet
// from the mesh as it is.

#include <array>
#include <map>
#include <set>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "softcut/cutting/non_progressive_cutter.h"

namespace softcut::cutting {

class NonProgressiveCutter::OpeningPrediction {
 public:
  enum class Pattern { cut, progressive, waiting_core };
  struct TrackedTet {
    fem::TetNodes nodes{};
    StateId state = -1;
    Pattern pattern = Pattern::cut;
    std::vector<fem::TetId> pieces;  // in the mesh now
    PatternFamily family = PatternFamily::mes;  // of a cut tet's end pattern (CutTet::family)
  };

  // The tets the step tracks (the tets cut now, the cut tets with points still joined, and the
  // waiting tets, the hull's progressive ones with their SS pattern) around those that cut one of
  // the `candidates` edges: enough for the defects of any subset of the candidates.
  OpeningPrediction(const NonProgressiveCutter& cutter, const std::vector<CutTet>& cut_now,
                    const std::set<fem::EdgeKey>& candidates);
  // Only `tracked`: the cut tets around vertex `snapping` about to snap, whose copy would be
  // `provisional_copy` (snapped_copy_ holds it while the prediction is used).
  OpeningPrediction(const NonProgressiveCutter& cutter, std::vector<TrackedTet> tracked,
                    fem::NodeId snapping, fem::NodeId provisional_copy);

  // Defects at the nodes of the sub-tets of the tracked tets that cut an edge of `region`, if the
  // edges in `opening` (and those opened before) were open. Every node is checked: joined points
  // and front nodes pinch most, but an opened copy or a vertex can too where the cut bends
  // inside a tet (a curved or turning blade).
  int defects(const std::set<fem::EdgeKey>& opening, const std::set<fem::EdgeKey>& region);
  // Defects at the given nodes only.
  int defects_at_nodes(const std::set<fem::EdgeKey>& opening, const std::vector<fem::NodeId>& nodes);

 private:
  // One prediction: the openings tried, the provisional ids of the nodes they would create, and
  // the sub-tets built so far.
  struct Trial {
    const std::set<fem::EdgeKey>& opening;
    std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> new_copies;
    std::map<fem::EdgeKey, fem::NodeId> new_joined;
    std::map<DerivedNodes::Key, fem::NodeId> new_derived;
    std::unordered_map<int, std::vector<fem::TetNodes>> pieces;  // per tracked tet
  };
  // Where a node the edit would create lies, to find the tracked tets around it: on an edge (an
  // edge point), a face (a face midpoint) or inside one tracked tet (a centre).
  struct NewNodePlace {
    fem::EdgeKey edge{{fem::kInvalidNode, fem::kInvalidNode}};
    fem::FaceKey face{{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode}};
    int tracked = -1;
  };

  void index(std::vector<TrackedTet> tracked);
  bool in_mesh(fem::NodeId node) const;
  fem::NodeId new_id(const NewNodePlace& place);
  fem::NodeId node_of(const MeshPatternNode& node, Trial& trial);
  // The derived node `key` over `parents` in tracked tet `index`'s prediction.
  fem::NodeId derived_node(const MeshPatternNode& key, std::span<const fem::NodeId> parents, int index,
                           Trial& trial);
  fem::NodeId joined_node(const fem::EdgeKey& edge, Trial& trial);
  bool has_joined_point_after(const fem::EdgeKey& edge) const;
  const std::vector<fem::TetNodes>& pieces_of(int tracked, Trial& trial);
  std::vector<int> tracked_around(fem::NodeId node) const;
  int defects_at(fem::NodeId node, Trial& trial);

  const NonProgressiveCutter& cutter_;
  fem::NodeId first_new_id_;
  std::vector<TrackedTet> tets_;
  // Cut edges of the tracked tets whose pattern splits them now (cut and progressive ones).
  std::unordered_set<fem::EdgeKey, fem::EdgeKeyHash> edges_split_by_patterns_;
  std::unordered_map<fem::TetId, int> owner_of_piece_;
  std::unordered_map<fem::NodeId, std::vector<int>> tets_of_vertex_;
  std::unordered_map<fem::EdgeKey, std::vector<int>, fem::EdgeKeyHash> tets_of_edge_;
  std::unordered_map<fem::FaceKey, std::vector<int>, fem::FaceKeyHash> tets_of_face_;
  std::unordered_map<fem::NodeId, fem::FaceKey> face_of_front_;
  std::vector<NewNodePlace> new_node_places_;  // of the provisional ids, from first_new_id_ on
  struct Scratch {  // defects_at's working vectors
    std::vector<std::pair<fem::NodeId, fem::NodeId>> faces, link;
    std::vector<fem::NodeId> link_nodes;
    std::vector<std::size_t> parent;
  } scratch_;
  fem::NodeId snapping_ = fem::kInvalidNode;
  fem::NodeId provisional_copy_ = fem::kInvalidNode;
};

}  // namespace softcut::cutting
