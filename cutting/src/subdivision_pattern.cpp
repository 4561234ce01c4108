#include "softcut/cutting/subdivision_pattern.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "softcut/cutting/canonical_form.h"

namespace softcut::cutting {
namespace {

void check_distinct(const fem::TetNodes& tet, const char* where) {
  for (std::size_t i = 0; i < tet.size(); ++i)
    for (std::size_t j = i + 1; j < tet.size(); ++j)
      if (tet[i] == tet[j])
        throw std::invalid_argument(std::string(where) + ": the tet repeats node " +
                                    std::to_string(tet[i]) + " (local vertices " +
                                    std::to_string(i) + " and " + std::to_string(j) + ")");
}

// The pattern in the tet's local labels when its local vertices' global ids rank as
// `local_rank` (0 = lowest): all the global ids decide is the quad diagonals.
SubdivisionPattern pattern_for_rank(PatternFamily family, const CutState& state,
                                    const std::array<int, 4>& local_rank, FaceRule faces,
                                    std::uint8_t bisected_faces) {
  const CanonicalForm canonical = canonicalize(state);
  // Canonical vertex u is the tet's local vertex from_canonical.vertex(u).
  const TetPermutation from_canonical = canonical.to_canonical.inverse();
  std::array<int, 4> rank{};
  for (int u = 0; u < kTetVertexCount; ++u)
    rank[static_cast<std::size_t>(u)] = local_rank[static_cast<std::size_t>(from_canonical.vertex(u))];
  // Face f is opposite vertex f, so faces permute as vertices do.
  std::uint8_t canonical_faces = 0;
  for (int u = 0; u < kTetVertexCount; ++u)
    if ((bisected_faces >> from_canonical.vertex(u) & 1u) != 0)
      canonical_faces = static_cast<std::uint8_t>(canonical_faces | 1u << u);
  SubdivisionPattern result = canonical_pattern(family, canonical.state, rank, faces, canonical_faces);
  for (auto& sub_tet : result.tets) {
    for (PatternNode& node : sub_tet) node = permuted(node, from_canonical);
    // A mirror turns every sub-tet inside out; swapping two nodes turns it back.
    if (canonical.mirrored) std::swap(sub_tet[2], sub_tet[3]);
  }
  for (DerivedNode& derived : result.derived) {
    derived.node = permuted(derived.node, from_canonical);
    for (PatternNode& parent : derived.parents) parent = permuted(parent, from_canonical);
  }
  return result;
}

// Key of a (bisected faces, face rule, family, labelled state, local rank) tuple: 4 + 1 + 1 + 15 + 8
// bits (the faces only under chord_midpoint).
std::uint32_t pattern_key(PatternFamily family, const CutState& state, const std::array<int, 4>& local_rank,
                          FaceRule faces, std::uint8_t bisected_faces) {
  std::uint32_t rank_bits = 0;
  for (int r : local_rank) rank_bits = rank_bits << 2 | static_cast<std::uint32_t>(r);
  const std::uint32_t face_bits =
      faces == FaceRule::chord_midpoint ? (1u << 24 | static_cast<std::uint32_t>(bisected_faces) << 25) : 0u;
  return face_bits | (family == PatternFamily::mes ? 1u << 23 : 0u) |
         static_cast<std::uint32_t>(state.code()) << 8 | rank_bits;
}

// The patterns made so far, shared by every cutter of the process (at most about 3000 per face
// rule and set of bisected faces: the 72 valid labelled states, MES for the end states only, times
// the 24 orders of a tet's ids). A cutter asks for one per tet it re-subdivides, and canonicalising the state and building
// the canonical pattern each time was a fifth of a hybrid step. Filled on demand rather than all
// at once, so the first cut does not pay for all of them (about 20 ms); readers share the lock.
class PatternCache {
 public:
  // A reference to the kept pattern: an unordered_map never moves its elements.
  template <class Make>
  const SubdivisionPattern& get(std::uint32_t key, Make&& make) {
    {
      std::shared_lock lock(mutex_);
      if (const auto found = patterns_.find(key); found != patterns_.end()) return found->second;
    }
    SubdivisionPattern made = make();  // throws for a state without a pattern: nothing is kept
    std::unique_lock lock(mutex_);
    return patterns_.emplace(key, std::move(made)).first->second;
  }

 private:
  std::shared_mutex mutex_;
  std::unordered_map<std::uint32_t, SubdivisionPattern> patterns_;
};

PatternCache& pattern_cache() {
  static PatternCache cache;
  return cache;
}

}  // namespace

std::vector<PatternNode> SubdivisionPattern::nodes() const {
  std::set<PatternNode> distinct;
  for (const auto& t : tets) distinct.insert(t.begin(), t.end());
  return {distinct.begin(), distinct.end()};
}

int SubdivisionPattern::new_node_count() const {
  const auto all = nodes();
  return static_cast<int>(std::count_if(all.begin(), all.end(), [](const PatternNode& n) {
    return n.kind != PatternNodeKind::vertex;
  }));
}

fem::NodeId quad_diagonal_vertex(fem::NodeId a, fem::NodeId b) {
  if (a == b)
    throw std::invalid_argument("quad_diagonal_vertex: both quad vertices are node " +
                                std::to_string(a));
  return std::min(a, b);
}

const SubdivisionPattern& pattern(PatternFamily family, const CutState& state, const fem::TetNodes& tet,
                                  FaceRule faces, std::uint8_t bisected_faces) {
  const char* where = family == PatternFamily::mes ? "mes_pattern" : "ss_pattern";
  check_distinct(tet, where);
  if ((bisected_faces & ~kAllFaces) != 0)
    throw std::invalid_argument(std::string(where) + ": bisected faces " + std::to_string(bisected_faces) +
                                " name a face beyond the tet's four");
  if (faces == FaceRule::quad_diagonal) bisected_faces = 0;  // not read: one cached pattern
  // The rank of each local vertex among the tet's global ids.
  std::array<int, 4> local_rank{};
  for (std::size_t v = 0; v < tet.size(); ++v)
    for (std::size_t w = 0; w < tet.size(); ++w)
      if (tet[w] < tet[v]) ++local_rank[v];
  return pattern_cache().get(pattern_key(family, state, local_rank, faces, bisected_faces), [&] {
    if (const CutDefect defect = find_defect(state); defect != CutDefect::none)
      throw std::invalid_argument(std::string(where) + ": state " + to_string(state) +
                                  " is invalid (" + std::string(to_string(defect)) + ")");
    return pattern_for_rank(family, state, local_rank, faces, bisected_faces);  // throws for MES of a cutting state
  });
}

const SubdivisionPattern& mes_pattern(const CutState& end_state, const fem::TetNodes& tet, FaceRule faces,
                                      std::uint8_t bisected_faces) {
  return pattern(PatternFamily::mes, end_state, tet, faces, bisected_faces);
}

const SubdivisionPattern& ss_pattern(const CutState& state, const fem::TetNodes& tet, FaceRule faces,
                                     std::uint8_t bisected_faces) {
  return pattern(PatternFamily::ss, state, tet, faces, bisected_faces);
}

std::string to_string(PatternFamily family) { return family == PatternFamily::mes ? "mes" : "ss"; }

std::string to_string(FaceRule faces) {
  return faces == FaceRule::quad_diagonal ? "quad-diagonal" : "chord-midpoint";
}

FaceRule parse_face_rule(std::string_view name) {
  if (name == "quad-diagonal") return FaceRule::quad_diagonal;
  if (name == "chord-midpoint") return FaceRule::chord_midpoint;
  throw std::invalid_argument("unknown face rule '" + std::string(name) +
                              "' (known: quad-diagonal, chord-midpoint)");
}

}  // namespace softcut::cutting
