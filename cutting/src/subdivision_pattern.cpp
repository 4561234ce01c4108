#include "softcut/cutting/subdivision_pattern.h"

#include <algorithm>
#include <set>
#include <stdexcept>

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

SubdivisionPattern pattern(PatternFamily family, const CutState& state, const fem::TetNodes& tet) {
  const char* where = family == PatternFamily::mes ? "mes_pattern" : "ss_pattern";
  check_distinct(tet, where);
  if (const CutDefect defect = find_defect(state); defect != CutDefect::none)
    throw std::invalid_argument(std::string(where) + ": state " + to_string(state) +
                                " is invalid (" + std::string(to_string(defect)) + ")");
  const CanonicalForm canonical = canonicalize(state);
  // Canonical vertex u is the tet's local vertex from_canonical.vertex(u).
  const TetPermutation from_canonical = canonical.to_canonical.inverse();
  std::array<int, 4> rank{};
  for (int u = 0; u < kTetVertexCount; ++u)
    for (int w = 0; w < kTetVertexCount; ++w)
      if (tet[static_cast<std::size_t>(from_canonical.vertex(w))] <
          tet[static_cast<std::size_t>(from_canonical.vertex(u))])
        ++rank[static_cast<std::size_t>(u)];

  SubdivisionPattern result = canonical_pattern(family, canonical.state, rank);
  for (auto& sub_tet : result.tets) {
    for (PatternNode& node : sub_tet) node = permuted(node, from_canonical);
    // A mirror turns every sub-tet inside out; swapping two nodes turns it back.
    if (canonical.mirrored) std::swap(sub_tet[2], sub_tet[3]);
  }
  return result;
}

SubdivisionPattern mes_pattern(const CutState& end_state, const fem::TetNodes& tet) {
  return pattern(PatternFamily::mes, end_state, tet);
}

SubdivisionPattern ss_pattern(const CutState& state, const fem::TetNodes& tet) {
  return pattern(PatternFamily::ss, state, tet);
}

std::string to_string(PatternFamily family) { return family == PatternFamily::mes ? "mes" : "ss"; }

}  // namespace softcut::cutting
