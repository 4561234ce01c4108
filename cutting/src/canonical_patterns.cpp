// The subdivision templates, written once per canonical class (state_catalog.h):
//
//   A  e0 e1 e2 (star of v0), complete: the corner tet at v0 + the prism v1 v2 v3 | edge points,
//      split from its lowest vertex: 4 tets.
//   B  e1 e2 e3 e4 (4-cycle), complete, sides {v0,v1} | {v2,v3}: two prisms, each split from its
//      lowest vertex: 6 tets.
//   C  e0, front on f2 f3 (crack triangle x01 P Q, front P-Q): a tet at each end of e0 against
//      the crack, and the bipyramid over the quad P v3 v2 Q with apexes v0, v1: 6 tets.
//   D  e0 e1, front on f2 (P) f1 (Q): pattern A not finished, the front P-Q standing short of e2.
//      The pyramid v0 over the crack quad x01 P Q x02, the tet v0 v3 P Q around the uncut e2, and
//      the rest split from the lower of v1, v2: 8 tets.
//   E  e0 e2 e3 (path 3-0-1-2), front on f0 (P) f1 (Q), sides {v0,v2} | {v1,v3}: pattern B not
//      finished, the front standing short of e5. The tet v2 v3 P Q around the uncut e5, and each
//      side (7 nodes, crack pentagon x03 x01 x12 P Q) split from one of its nodes: 9 or 10 tets
//      depending on the id order (see pattern_e).
//
// "Split from node m" is the pulling triangulation: a cone from m over every boundary triangle
// of the piece that does not contain m. It needs every face of the piece whose plane holds m to
// be a fan from m (else a cone tet would be flat), which the lower-id quad rule gives for the
// tet vertices chosen (subdivision_pattern.h); CanonicalBuilder::tet throws on a flat tet. Faces
// inside the tet (crack polygons, the bipyramid's quad) are split by fixed local rules, the same
// for both sides of the crack so the two crack surfaces coincide.
//
// Sub-tets are oriented on a reference geometry of the class (a planar cut realising the
// canonical state): a sub-tet's orientation is combinatorial, the same for every geometry in
// which the pattern is valid, so one evaluation per template decides it.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "softcut/cutting/canonical_form.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {
namespace {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<PatternNode, 3>;

PatternNode V(int v) { return PatternNode::vertex(v); }
// The copy of the point on edge {side, other} on the side of `side`.
PatternNode X(int side, int other) { return PatternNode::edge_point(side, other); }
PatternNode F(int f) { return PatternNode::face_point(f); }

// A planar cut realising one canonical state on the unit corner tet.
struct ReferenceCut {
  std::array<double, kTetEdgeCount> edge_parameter{};  // from the edge's lower local vertex
  std::array<Vec3, kTetFaceCount> face_point{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                                             Vec3::Zero()};
};

const std::array<Vec3, kTetVertexCount> kReferenceVertices{Vec3(0, 0, 0), Vec3(1, 0, 0),
                                                           Vec3(0, 1, 0), Vec3(0, 0, 1)};

ReferenceCut half_way_cut() {
  ReferenceCut cut;
  cut.edge_parameter.fill(0.5);
  return cut;
}

// C: the plane x = 1/2 with the front line crossing f2 and f3 half way along their sections.
ReferenceCut reference_for_c() {
  ReferenceCut cut = half_way_cut();
  cut.face_point[2] = Vec3(0.5, 0.0, 0.25);
  cut.face_point[3] = Vec3(0.5, 0.25, 0.0);
  return cut;
}

// D: the plane x + y + z = 1/2 (pattern A's), front short of e2.
ReferenceCut reference_for_d() {
  ReferenceCut cut = half_way_cut();
  cut.face_point[2] = Vec3(0.25, 0.0, 0.25);
  cut.face_point[1] = Vec3(0.0, 0.25, 0.25);
  return cut;
}

// E: the plane x - y + z = 1/2 separating {v0, v2} from {v1, v3}, front short of e5.
ReferenceCut reference_for_e() {
  ReferenceCut cut = half_way_cut();
  cut.edge_parameter[3] = 0.25;  // e3 = (1,2) at (0.75, 0.25, 0)
  cut.face_point[0] = Vec3(0.375, 0.25, 0.375);
  cut.face_point[1] = Vec3(0.0, 0.125, 0.625);
  return cut;
}

class CanonicalBuilder {
 public:
  CanonicalBuilder(const ReferenceCut& reference, const std::array<int, 4>& vertex_rank)
      : reference_(reference), rank_(vertex_rank) {}

  // The one of canonical vertices a, b with the lower global id.
  int lower(int a, int b) const {
    return rank_[static_cast<std::size_t>(a)] < rank_[static_cast<std::size_t>(b)] ? a : b;
  }
  int lowest(std::initializer_list<int> vertices) const {
    int best = *vertices.begin();
    for (int v : vertices) best = lower(best, v);
    return best;
  }

  void tet(PatternNode p, PatternNode q, PatternNode r, PatternNode s) {
    const double volume =
        fem::signed_tet_volume(position(p), position(q), position(r), position(s));
    if (std::abs(volume) < 1e-9)
      throw std::logic_error("canonical_pattern: degenerate template tet (" + to_string(p) + " " +
                             to_string(q) + " " + to_string(r) + " " + to_string(s) + ")");
    if (volume < 0) std::swap(r, s);
    pattern_.tets.push_back({p, q, r, s});
  }

  // The pulling triangulation from `apex` of a piece bounded by `boundary`.
  void cone(PatternNode apex, const std::vector<Triangle>& boundary) {
    for (const Triangle& t : boundary)
      if (std::find(t.begin(), t.end(), apex) == t.end()) tet(apex, t[0], t[1], t[2]);
  }

  // A face quad with tet vertices va, vb and the edge-point copies xa (next to va) and xb (next
  // to vb): split by the diagonal through the lower of va, vb.
  std::vector<Triangle> face_quad(int va, PatternNode xa, int vb, PatternNode xb) const {
    if (lower(va, vb) == va) return {{V(va), V(vb), xb}, {V(va), xb, xa}};
    return {{V(vb), xa, V(va)}, {V(vb), xb, xa}};
  }

  SubdivisionPattern take() { return std::move(pattern_); }

 private:
  Vec3 position(const PatternNode& node) const {
    switch (node.kind) {
      case PatternNodeKind::vertex:
        return kReferenceVertices[static_cast<std::size_t>(node.a)];
      case PatternNodeKind::edge_point: {
        const int e = node.edge();
        const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
        const Vec3& from = kReferenceVertices[static_cast<std::size_t>(ends[0])];
        const Vec3& to = kReferenceVertices[static_cast<std::size_t>(ends[1])];
        return from + reference_.edge_parameter[static_cast<std::size_t>(e)] * (to - from);
      }
      case PatternNodeKind::face_point:
        return reference_.face_point[static_cast<std::size_t>(node.a)];
    }
    throw std::logic_error("canonical_pattern: unknown node kind");
  }

  ReferenceCut reference_;
  std::array<int, 4> rank_;
  SubdivisionPattern pattern_;
};

std::vector<Triangle> joined(std::vector<Triangle> a, const std::vector<Triangle>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

SubdivisionPattern whole_tet() {
  SubdivisionPattern pattern;
  pattern.tets.push_back({V(0), V(1), V(2), V(3)});
  return pattern;
}

SubdivisionPattern pattern_a(const std::array<int, 4>& rank) {
  CanonicalBuilder b(half_way_cut(), rank);
  b.tet(V(0), X(0, 1), X(0, 2), X(0, 3));
  const PatternNode x1 = X(1, 0), x2 = X(2, 0), x3 = X(3, 0);
  std::vector<Triangle> prism{{V(1), V(2), V(3)}, {x1, x2, x3}};
  prism = joined(prism, b.face_quad(1, x1, 2, x2));  // on f3
  prism = joined(prism, b.face_quad(1, x1, 3, x3));  // on f2
  prism = joined(prism, b.face_quad(2, x2, 3, x3));  // on f1
  b.cone(V(b.lowest({1, 2, 3})), prism);
  return b.take();
}

SubdivisionPattern pattern_b(const std::array<int, 4>& rank) {
  CanonicalBuilder b(half_way_cut(), rank);
  for (const auto& [p, q, r, s] :
       {std::array<int, 4>{0, 1, 2, 3}, std::array<int, 4>{2, 3, 0, 1}}) {
    // Side {p, q}; the cut edges join p and q to r and s.
    const PatternNode pr = X(p, r), ps = X(p, s), qr = X(q, r), qs = X(q, s);
    std::vector<Triangle> prism{{V(p), pr, ps}, {V(q), qr, qs}};
    prism = joined(prism, b.face_quad(p, pr, q, qr));
    prism = joined(prism, b.face_quad(p, ps, q, qs));
    // The crack quad is the cycle pr ps qs qr on both sides; its diagonal pr-qs joins the
    // points of edges {0,2} and {1,3} on both sides, so the two crack surfaces coincide.
    prism.push_back({pr, ps, qs});
    prism.push_back({pr, qs, qr});
    b.cone(V(b.lower(p, q)), prism);
  }
  return b.take();
}

SubdivisionPattern pattern_c(const std::array<int, 4>& rank) {
  CanonicalBuilder b(reference_for_c(), rank);
  const PatternNode p = F(2), q = F(3);
  b.tet(V(0), X(0, 1), p, q);
  b.tet(V(1), X(1, 0), p, q);
  // The quad p v3 v2 q, split by the diagonal through the lower of v2, v3.
  const std::vector<Triangle> quad = b.lower(2, 3) == 2
                                         ? std::vector<Triangle>{{p, V(3), V(2)}, {p, V(2), q}}
                                         : std::vector<Triangle>{{q, p, V(3)}, {q, V(3), V(2)}};
  b.cone(V(0), quad);
  b.cone(V(1), quad);
  return b.take();
}

SubdivisionPattern pattern_d(const std::array<int, 4>& rank) {
  CanonicalBuilder b(reference_for_d(), rank);
  const PatternNode p = F(2), q = F(1);
  // The crack quad x01 P Q x02, split by the diagonal x01-Q on both sides.
  b.cone(V(0), {{X(0, 1), p, q}, {X(0, 1), q, X(0, 2)}});
  b.tet(V(0), V(3), p, q);
  const PatternNode x1 = X(1, 0), x2 = X(2, 0);
  std::vector<Triangle> rest{{V(1), V(2), V(3)}, {p, x1, V(1)}, {p, V(1), V(3)}, {q, V(3), V(2)},
                             {q, V(2), x2},      {x1, p, q},    {x1, q, x2},     {p, q, V(3)}};
  rest = joined(rest, b.face_quad(1, x1, 2, x2));  // on f3
  b.cone(V(b.lower(1, 2)), rest);
  return b.take();
}

SubdivisionPattern pattern_e(const std::array<int, 4>& rank) {
  CanonicalBuilder b(reference_for_e(), rank);
  const PatternNode p = F(0), q = F(1);
  b.tet(V(2), V(3), p, q);
  // Each side is split from a node whose faces are all fans from it: its lower tet vertex when
  // that vertex takes the face quad's diagonal, else the edge point of e0 on that side (whose
  // faces are the corner triangle, the quad and the crack). The crack pentagon x03 x01 x12 P Q
  // is fanned from x01, except when both sides use their tet vertex: then from x12, which
  // lets side {0,2} use x12 instead. 9 tets when v2 < v0 and v3 < v1, else 10.
  const bool side02_takes_v0 = b.lower(0, 2) == 0;
  const bool side13_takes_v1 = b.lower(1, 3) == 1;
  const bool fan_from_12 = side02_takes_v0 && side13_takes_v1;
  auto crack = [&](PatternNode x03, PatternNode x01, PatternNode x12) -> std::vector<Triangle> {
    if (fan_from_12) return {{x12, p, q}, {x12, q, x03}, {x12, x03, x01}};
    return {{x01, x12, p}, {x01, p, q}, {x01, q, x03}};
  };
  {
    const PatternNode x01 = X(0, 1), x03 = X(0, 3), x21 = X(2, 1);
    std::vector<Triangle> side{
        {V(0), x01, x03}, {p, x21, V(2)}, {q, V(0), x03}, {q, V(2), V(0)}, {p, q, V(2)}};
    side = joined(side, b.face_quad(0, x01, 2, x21));  // on f3
    side = joined(side, crack(x03, x01, x21));
    b.cone(side02_takes_v0 ? (fan_from_12 ? x21 : V(0)) : x01, side);
  }
  {
    const PatternNode x10 = X(1, 0), x30 = X(3, 0), x12 = X(1, 2);
    std::vector<Triangle> side{
        {V(1), x12, x10}, {p, V(1), x12}, {p, V(3), V(1)}, {q, x30, V(3)}, {p, q, V(3)}};
    side = joined(side, b.face_quad(1, x10, 3, x30));  // on f2
    side = joined(side, crack(x30, x10, x12));
    b.cone(side13_takes_v1 ? V(1) : x10, side);
  }
  return b.take();
}

void check_rank(const std::array<int, 4>& rank) {
  std::array<int, 4> sorted = rank;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != std::array<int, 4>{0, 1, 2, 3})
    throw std::invalid_argument("canonical_pattern: vertex_rank must be a permutation of 0..3");
}

// The template expects the catalog's canonical representatives; a change there must show up
// here as an error, not as wrong sub-tets.
void expect_canonical(const CutState& state, std::uint8_t cut_edges,
                      std::array<std::uint8_t, 4> front_points) {
  if (state.cut_edges != cut_edges || state.front_points != front_points)
    throw std::logic_error("canonical_pattern: no template for " + to_string(state) +
                           " (not a canonical representative)");
}

}  // namespace

SubdivisionPattern canonical_pattern(PatternFamily family, const CutState& canonical_state,
                                     const std::array<int, 4>& vertex_rank) {
  check_rank(vertex_rank);
  if (const CutDefect defect = find_defect(canonical_state); defect != CutDefect::none)
    throw std::invalid_argument("canonical_pattern: state " + to_string(canonical_state) +
                                " is invalid (" + std::string(to_string(defect)) + ")");
  const CutPhase phase = phase_of(canonical_state);
  if (family == PatternFamily::mes && (phase == CutPhase::start || phase == CutPhase::cutting))
    throw std::invalid_argument("canonical_pattern: MES patterns exist for end states only, not " +
                                std::string(to_string(phase)) + " state " +
                                to_string(canonical_state));
  if (canonical_state != canonicalize(canonical_state).state)
    throw std::invalid_argument("canonical_pattern: " + to_string(canonical_state) +
                                " is not a canonical representative");
  if (phase == CutPhase::start) return whole_tet();

  // The SS patterns share the MES topology of the class the state freezes into (see README).
  switch (canonical_state.cut_edge_count()) {
    case 0:
      return whole_tet();  // 0x01: the tip's notch lies in one face
    case 1:
      expect_canonical(canonical_state, 0b000001, {0, 0, 1, 1});
      return pattern_c(vertex_rank);
    case 2:
      expect_canonical(canonical_state, 0b000011, {0, 1, 1, 0});
      return pattern_d(vertex_rank);
    case 3:
      if (phase == CutPhase::complete) {
        expect_canonical(canonical_state, 0b000111, {0, 0, 0, 0});
        return pattern_a(vertex_rank);
      }
      expect_canonical(canonical_state, 0b001101, {1, 1, 0, 0});
      return pattern_e(vertex_rank);
    case 4:
      expect_canonical(canonical_state, 0b011110, {0, 0, 0, 0});
      return pattern_b(vertex_rank);
    default:
      break;
  }
  throw std::logic_error("canonical_pattern: no template for " + to_string(canonical_state));
}

}  // namespace softcut::cutting
