// NonProgressiveCutter::OpeningPrediction (opening_prediction.h). The choice it serves is in
// opening_order.cpp.

#include "opening_prediction.h"

#include <algorithm>

#include "cut_pieces.h"
#include "softcut/cutting/edge_refinement.h"
#include "softcut/cutting/subdivision_pattern.h"

namespace softcut::cutting {

NonProgressiveCutter::OpeningPrediction::OpeningPrediction(const NonProgressiveCutter& cutter,
                                                           const std::vector<CutTet>& cut_now,
                                                           const std::set<fem::EdgeKey>& candidates)
    : cutter_(cutter), first_new_id_(static_cast<fem::NodeId>(cutter.mesh_.num_nodes())) {
  const StateCatalog& catalog = cutter.machine_.catalog();
  // Only the tracked tets that share a vertex with a tet the candidates change: every node whose
  // star an opening changes lies in a changed tet, and its star in tets sharing that vertex.
  // (A long blade leaves thousands of tets waiting; a step changes the few dozen behind it.)
  std::set<fem::NodeId> near;
  const auto note_if_changed = [&](const fem::TetNodes& nodes, StateId id) {
    const CutState& state = catalog.at(id).state;
    for (int e = 0; e < 6; ++e)
      if (state.edge_is_cut(e) && candidates.count(fem::edge_key_of(nodes, e))) {
        near.insert(nodes.begin(), nodes.end());
        return;
      }
  };
  for (const CutTet& tet : cut_now) note_if_changed(tet.nodes, tet.state);
  for (const auto& [key, tet] : cutter.unopened_) note_if_changed(tet.nodes, tet.state);
  for (const auto& [key, tet] : cutter.waiting_)
    if (tet.progressive) note_if_changed(tet.nodes, tet.state);
  const auto is_near = [&](const fem::TetNodes& nodes) {
    return std::any_of(nodes.begin(), nodes.end(), [&](fem::NodeId n) { return near.count(n) > 0; });
  };
  std::vector<TrackedTet> tracked;
  for (const CutTet& tet : cut_now)
    if (is_near(tet.nodes)) tracked.push_back({tet.nodes, tet.state, Pattern::cut, tet.pieces, tet.family});
  for (const auto& [key, tet] : cutter.unopened_)
    if (is_near(tet.nodes)) tracked.push_back({tet.nodes, tet.state, Pattern::cut, tet.pieces, tet.family});
  for (const auto& [key, tet] : cutter.waiting_)
    if (is_near(tet.nodes))
      tracked.push_back({tet.nodes, tet.state, tet.progressive ? Pattern::progressive : Pattern::waiting_core,
                         tet.pieces});
  index(std::move(tracked));
}

NonProgressiveCutter::OpeningPrediction::OpeningPrediction(const NonProgressiveCutter& cutter,
                                                           std::vector<TrackedTet> tracked,
                                                           fem::NodeId snapping, fem::NodeId provisional_copy)
    : cutter_(cutter), first_new_id_(provisional_copy + 1), snapping_(snapping), provisional_copy_(provisional_copy) {
  index(std::move(tracked));
}

void NonProgressiveCutter::OpeningPrediction::index(std::vector<TrackedTet> tracked) {
  const StateCatalog& catalog = cutter_.machine_.catalog();
  tets_ = std::move(tracked);
  for (std::size_t index = 0; index < tets_.size(); ++index) {
    const TrackedTet& tet = tets_[index];
    const int i = static_cast<int>(index);
    for (fem::TetId t : tet.pieces) owner_of_piece_[t] = i;
    for (fem::NodeId n : tet.nodes) tets_of_vertex_[n].push_back(i);
    const CutState& cut = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      tets_of_edge_[edge].push_back(i);
      if (cut.edge_is_cut(e) && tet.pattern != Pattern::waiting_core) edges_split_by_patterns_.insert(edge);
    }
    for (int f = 0; f < 4; ++f) tets_of_face_[fem::face_key_of(tet.nodes, f)].push_back(i);
  }
  // A front node made this step is in no tet of the mesh yet: its star is found by its face.
  for (const auto& [face, node] : cutter_.front_nodes_) face_of_front_.emplace(node, face);
}

bool NonProgressiveCutter::OpeningPrediction::in_mesh(fem::NodeId node) const {
  return node < static_cast<fem::NodeId>(cutter_.mesh_.num_nodes());
}

fem::NodeId NonProgressiveCutter::OpeningPrediction::new_id(const NewNodePlace& place) {
  const fem::NodeId id = first_new_id_ + static_cast<fem::NodeId>(new_node_places_.size());
  new_node_places_.push_back(place);
  return id;
}

// NonProgressiveCutter::node_for() without its side effects.
fem::NodeId NonProgressiveCutter::OpeningPrediction::node_of(const MeshPatternNode& node, Trial& trial) {
  switch (node.kind) {
    case PatternNodeKind::vertex:
      return node.vertex;
    case PatternNodeKind::face_point:
      return cutter_.front_nodes_.at(node.face);
    case PatternNodeKind::edge_point:
      break;
    case PatternNodeKind::face_midpoint:
    case PatternNodeKind::centre:
      throw std::logic_error("OpeningPrediction::node_of: derived nodes are named by derived_node()");
  }
  const fem::EdgeKey& edge = node.edge;
  if (!cutter_.opened_.count(edge) && !trial.opening.count(edge)) return joined_node(edge, trial);
  if (const auto copy = cutter_.edge_copies_.find({edge, node.vertex}); copy != cutter_.edge_copies_.end())
    return copy->second;
  // Opening now: the joined node stays on the side of the edge's first node.
  if (const auto joined = cutter_.joined_.find(edge); joined != cutter_.joined_.end() && node.vertex == edge.nodes[0])
    return joined->second;
  const auto [it, made] = trial.new_copies.try_emplace({edge, node.vertex}, 0);
  if (made) it->second = new_id({edge});
  return it->second;
}

fem::NodeId NonProgressiveCutter::OpeningPrediction::joined_node(const fem::EdgeKey& edge, Trial& trial) {
  if (const auto joined = cutter_.joined_.find(edge); joined != cutter_.joined_.end()) return joined->second;
  const auto [it, made] = trial.new_joined.try_emplace(edge, 0);
  if (made) it->second = new_id({edge});
  return it->second;
}

// A derived node is the one the cutter has over the same parents, or a new one (a provisional id
// per name).
fem::NodeId NonProgressiveCutter::OpeningPrediction::derived_node(const MeshPatternNode& key,
                                                                  std::span<const fem::NodeId> parents, int index,
                                                                  Trial& trial) {
  if (const fem::NodeId id = cutter_.derived_.find(key, parents); id != fem::kInvalidNode) return id;
  const auto [it, made] = trial.new_derived.try_emplace(DerivedNodes::key_of(key, parents), 0);
  if (made) {
    NewNodePlace place;
    if (key.kind == PatternNodeKind::face_midpoint)
      place.face = key.face;
    else
      place.tracked = index;
    it->second = new_id(place);
  }
  return it->second;
}

// A waiting core tet is refined at the joined points of its cut edges that exist after the step
// (made by a cut or progressive neighbour), as refine_waiting_tets() does.
bool NonProgressiveCutter::OpeningPrediction::has_joined_point_after(const fem::EdgeKey& edge) const {
  return cutter_.joined_.count(edge) > 0 || edges_split_by_patterns_.count(edge) > 0;
}

const std::vector<fem::TetNodes>& NonProgressiveCutter::OpeningPrediction::pieces_of(int index, Trial& trial) {
  if (const auto cached = trial.pieces.find(index); cached != trial.pieces.end()) return cached->second;
  const TrackedTet& tet = tets_[static_cast<std::size_t>(index)];
  std::vector<fem::TetNodes> pieces;
  const CutState& state = cutter_.machine_.catalog().at(tet.state).state;
  // Corners and derived nodes as the edit would name them (provisional ids for new ones).
  const auto node_for = [&](const MeshPatternNode& node) { return node_of(node, trial); };
  const auto derive = [&](const MeshPatternNode& key, std::span<const fem::NodeId> parents) {
    return derived_node(key, parents, index, trial);
  };
  switch (tet.pattern) {
    case Pattern::cut:
      pieces = cutter_.resolve_cut_pieces(tet.nodes, tet.state, tet.family, node_for, derive);
      break;
    case Pattern::progressive:
      pieces = resolve_sub_tets(cutter_.progressive_pattern(tet.nodes, tet.state), tet.nodes, node_for, derive);
      break;
    case Pattern::waiting_core: {
      std::vector<EdgeSplit> splits;
      std::vector<FaceSplit> face_splits;
      for (int e = 0; e < 6; ++e) {
        const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
        if (state.edge_is_cut(e) && has_joined_point_after(edge)) splits.push_back({edge, joined_node(edge, trial)});
      }
      for (int f = 0; f < 4; ++f) {
        const fem::FaceKey face = fem::face_key_of(tet.nodes, f);
        if (const auto front = cutter_.front_nodes_.find(face); front != cutter_.front_nodes_.end())
          face_splits.push_back({face, front->second});
      }
      pieces = refine_at_points(tet.nodes, face_splits, splits);
      break;
    }
  }
  return trial.pieces.emplace(index, std::move(pieces)).first->second;
}

// The tracked tets whose sub-tets may hold `node` after the edit.
std::vector<int> NonProgressiveCutter::OpeningPrediction::tracked_around(fem::NodeId node) const {
  std::vector<int> around;
  const auto add_all = [&](const auto& map, const auto& key) {
    if (const auto found = map.find(key); found != map.end())
      around.insert(around.end(), found->second.begin(), found->second.end());
  };
  if (node >= first_new_id_) {
    const NewNodePlace& place = new_node_places_[static_cast<std::size_t>(node - first_new_id_)];
    if (place.tracked >= 0)
      around.push_back(place.tracked);
    else if (place.face.nodes[0] != fem::kInvalidNode)
      add_all(tets_of_face_, place.face);
    else
      add_all(tets_of_edge_, place.edge);
  } else if (node == provisional_copy_) {
    add_all(tets_of_vertex_, snapping_);
  } else {
    // A node in the mesh is in a current piece of every tracked tet it will be in (a joined
    // point or copy is in every piece around its edge: conformity), or is one of its vertices.
    for (fem::TetId t : cutter_.mesh_.tets_of_node(node))
      if (const auto owner = owner_of_piece_.find(t); owner != owner_of_piece_.end()) around.push_back(owner->second);
    add_all(tets_of_vertex_, node);
    if (const auto face = face_of_front_.find(node); face != face_of_front_.end()) add_all(tets_of_face_, face->second);
  }
  std::sort(around.begin(), around.end());
  around.erase(std::unique(around.begin(), around.end()), around.end());
  return around;
}

// validate()'s two boundary checks at one node of the predicted mesh: its boundary faces must
// form one fan (their opposite edges one connected link), and no edge at it may have more than
// two boundary faces.
int NonProgressiveCutter::OpeningPrediction::defects_at(fem::NodeId node, Trial& trial) {
  // The faces at `node`, each as its other two nodes (sorted); a boundary face is held once.
  // (Scratch vectors kept across calls: this runs for every node near the openings each step.)
  std::vector<std::pair<fem::NodeId, fem::NodeId>>& faces = scratch_.faces;
  faces.clear();
  const auto add_faces = [&](const fem::TetNodes& tet) {
    if (std::find(tet.begin(), tet.end(), node) == tet.end()) return;
    std::array<fem::NodeId, 3> others{};
    std::size_t m = 0;
    for (fem::NodeId n : tet)
      if (n != node) others[m++] = n;
    for (std::size_t skip = 0; skip < 3; ++skip) {
      const fem::NodeId a = others[(skip + 1) % 3], b = others[(skip + 2) % 3];
      faces.emplace_back(std::min(a, b), std::max(a, b));
    }
  };
  if (in_mesh(node))
    for (fem::TetId t : cutter_.mesh_.tets_of_node(node))
      if (!owner_of_piece_.count(t)) add_faces(cutter_.mesh_.tet(t));
  for (int index : tracked_around(node))
    for (const fem::TetNodes& piece : pieces_of(index, trial)) add_faces(piece);
  std::sort(faces.begin(), faces.end());
  std::vector<std::pair<fem::NodeId, fem::NodeId>>& link = scratch_.link;  // the boundary faces' opposite edges
  link.clear();
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j] == faces[i]) ++j;
    if (j - i == 1) link.push_back(faces[i]);
    i = j;
  }
  // Boundary faces per edge at `node` (= link edges per link node), and link components.
  std::vector<fem::NodeId>& link_nodes = scratch_.link_nodes;
  link_nodes.clear();
  for (const auto& [a, b] : link) link_nodes.insert(link_nodes.end(), {a, b});
  std::sort(link_nodes.begin(), link_nodes.end());
  int count = 0;
  for (std::size_t i = 0; i < link_nodes.size();) {
    std::size_t j = i;
    while (j < link_nodes.size() && link_nodes[j] == link_nodes[i]) ++j;
    count += j - i > 2 ? 1 : 0;
    i = j;
  }
  link_nodes.erase(std::unique(link_nodes.begin(), link_nodes.end()), link_nodes.end());
  std::vector<std::size_t>& parent = scratch_.parent;
  parent.resize(link_nodes.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto root = [&](fem::NodeId n) {
    std::size_t i = static_cast<std::size_t>(std::lower_bound(link_nodes.begin(), link_nodes.end(), n) - link_nodes.begin());
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::size_t fans = link_nodes.size();
  for (const auto& [a, b] : link) {
    const std::size_t ra = root(a), rb = root(b);
    if (ra != rb) {
      parent[ra] = rb;
      --fans;
    }
  }
  return count + (fans > 1 ? 1 : 0);
}

int NonProgressiveCutter::OpeningPrediction::defects(const std::set<fem::EdgeKey>& opening,
                                                     const std::set<fem::EdgeKey>& region) {
  Trial trial{opening, {}, {}, {}, {}};
  std::vector<fem::NodeId> nodes;
  for (const fem::EdgeKey& edge : region) {
    const auto around = tets_of_edge_.find(edge);
    if (around == tets_of_edge_.end()) continue;
    for (int index : around->second) {
      if (tets_[static_cast<std::size_t>(index)].pattern == Pattern::waiting_core) continue;
      for (const fem::TetNodes& piece : pieces_of(index, trial)) nodes.insert(nodes.end(), piece.begin(), piece.end());
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  int count = 0;
  for (fem::NodeId node : nodes) count += defects_at(node, trial);
  return count;
}

int NonProgressiveCutter::OpeningPrediction::defects_at_nodes(const std::set<fem::EdgeKey>& opening,
                                                              const std::vector<fem::NodeId>& nodes) {
  Trial trial{opening, {}, {}, {}, {}};
  int count = 0;
  for (fem::NodeId node : nodes) count += defects_at(node, trial);
  return count;
}

}  // namespace softcut::cutting
