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
// Symmetric subdivision (FaceRule::chord_midpoint, subdivision_pattern.h) is written once for
// every class instead (symmetric_pattern): each face is triangulated by its own cut data, chords
// bisected at their midpoints, and the triangles are coned from the centre (per side for a
// complete cut). MES patterns under that rule are the ones above with their chords bisected.
//
// Sub-tets are oriented on a reference geometry of the class (a planar cut realising the
// canonical state): a sub-tet's orientation is combinatorial, the same for every geometry in
// which the pattern is valid, so one evaluation per template decides it.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <set>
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
  int rank(int v) const { return rank_[static_cast<std::size_t>(v)]; }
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

  // Declares `node` the mean of `parents` (once; later calls for the same node are ignored).
  void derive(PatternNode node, std::vector<PatternNode> parents) {
    for (const DerivedNode& known : pattern_.derived)
      if (known.node == node) return;
    pattern_.derived.push_back({node, std::move(parents)});
  }

  // Every sub-tet holding the edge {a, b} is split in two at `middle` (a derived node), so the
  // edge is bisected the same way in all of them.
  void bisect(PatternNode a, PatternNode b, PatternNode middle) {
    std::vector<std::array<PatternNode, 4>> before;
    before.swap(pattern_.tets);
    for (const auto& t : before) {
      const auto* at_a = std::find(t.begin(), t.end(), a);
      const auto* at_b = std::find(t.begin(), t.end(), b);
      if (at_a == t.end() || at_b == t.end()) {
        pattern_.tets.push_back(t);
        continue;
      }
      for (const auto* replaced : {at_a, at_b}) {
        std::array<PatternNode, 4> half = t;
        half[static_cast<std::size_t>(replaced - t.begin())] = middle;
        tet(half[0], half[1], half[2], half[3]);
      }
    }
  }

  SubdivisionPattern take() { return std::move(pattern_); }

 private:
  Vec3 position(const PatternNode& node) const {
    switch (node.kind) {
      case PatternNodeKind::face_midpoint:
      case PatternNodeKind::centre:
        for (const DerivedNode& known : pattern_.derived)
          if (known.node == node) {
            Vec3 mean = Vec3::Zero();
            for (const PatternNode& parent : known.parents) mean += position(parent);
            return mean / static_cast<double>(known.parents.size());
          }
        throw std::logic_error("canonical_pattern: " + to_string(node) + " used before it is derived");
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

void pattern_a(CanonicalBuilder& b) {
  b.tet(V(0), X(0, 1), X(0, 2), X(0, 3));
  const PatternNode x1 = X(1, 0), x2 = X(2, 0), x3 = X(3, 0);
  std::vector<Triangle> prism{{V(1), V(2), V(3)}, {x1, x2, x3}};
  prism = joined(prism, b.face_quad(1, x1, 2, x2));  // on f3
  prism = joined(prism, b.face_quad(1, x1, 3, x3));  // on f2
  prism = joined(prism, b.face_quad(2, x2, 3, x3));  // on f1
  b.cone(V(b.lowest({1, 2, 3})), prism);
}

void pattern_b(CanonicalBuilder& b) {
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
}

void pattern_c(CanonicalBuilder& b) {
  const PatternNode p = F(2), q = F(3);
  b.tet(V(0), X(0, 1), p, q);
  b.tet(V(1), X(1, 0), p, q);
  // The quad p v3 v2 q, split by the diagonal through the lower of v2, v3.
  const std::vector<Triangle> quad = b.lower(2, 3) == 2
                                         ? std::vector<Triangle>{{p, V(3), V(2)}, {p, V(2), q}}
                                         : std::vector<Triangle>{{q, p, V(3)}, {q, V(3), V(2)}};
  b.cone(V(0), quad);
  b.cone(V(1), quad);
}

void pattern_d(CanonicalBuilder& b) {
  const PatternNode p = F(2), q = F(1);
  // The crack quad x01 P Q x02, split by the diagonal x01-Q on both sides.
  b.cone(V(0), {{X(0, 1), p, q}, {X(0, 1), q, X(0, 2)}});
  b.tet(V(0), V(3), p, q);
  const PatternNode x1 = X(1, 0), x2 = X(2, 0);
  std::vector<Triangle> rest{{V(1), V(2), V(3)}, {p, x1, V(1)}, {p, V(1), V(3)}, {q, V(3), V(2)},
                             {q, V(2), x2},      {x1, p, q},    {x1, q, x2},     {p, q, V(3)}};
  rest = joined(rest, b.face_quad(1, x1, 2, x2));  // on f3
  b.cone(V(b.lower(1, 2)), rest);
}

void pattern_e(CanonicalBuilder& b) {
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
}

// The reference geometry of a canonical state's class (its cut edges decide it).
ReferenceCut reference_for(const CutState& canonical_state) {
  switch (canonical_state.cut_edge_count()) {
    case 1:
      return reference_for_c();
    case 2:
      return reference_for_d();
    case 3:
      return canonical_state.front_point_count() == 0 ? half_way_cut() : reference_for_e();
    default:
      return half_way_cut();
  }
}

bool edge_is_cut(const CutState& state, int a, int b) {
  return (state.cut_edges >> local_edge_between(a, b) & 1u) != 0;
}

// A chord across a face: the two cut edges of a face without a front point meet at `corner`;
// `near_*` are the edge points' copies on the corner's side, `far_*` those on the other side,
// whose two tet vertices are `far_vertices`.
struct FaceChord {
  int face = -1;
  int corner = -1;
  std::array<int, 2> far_vertices{};
  std::array<PatternNode, 2> near_copies{};
  std::array<PatternNode, 2> far_copies{};
  PatternNode near_midpoint, far_midpoint;
};

// The face's chord, if it has one (two cut edges, no front point).
std::optional<FaceChord> chord_of(const CanonicalBuilder& b, const CutState& state, int face) {
  if (state.front_points[static_cast<std::size_t>(face)] != 0) return std::nullopt;
  const auto& v = fem::kLocalFaceVertices[static_cast<std::size_t>(face)];
  for (int k = 0; k < 3; ++k) {
    const int corner = v[static_cast<std::size_t>(k)];
    const int p = v[static_cast<std::size_t>((k + 1) % 3)], q = v[static_cast<std::size_t>((k + 2) % 3)];
    if (!edge_is_cut(state, corner, p) || !edge_is_cut(state, corner, q)) continue;
    if (edge_is_cut(state, p, q))
      throw std::logic_error("canonical_pattern: face " + std::to_string(face) + " has three cut edges");
    FaceChord chord;
    chord.face = face;
    chord.corner = corner;
    chord.far_vertices = {p, q};
    chord.near_copies = {X(corner, p), X(corner, q)};
    chord.far_copies = {X(p, corner), X(q, corner)};
    // Each copy is named by its side's lowest-id vertex on the face.
    chord.near_midpoint = PatternNode::face_midpoint(face, corner);
    chord.far_midpoint = PatternNode::face_midpoint(face, b.lower(p, q));
    return chord;
  }
  return std::nullopt;
}

// The chord's two midpoints: each the mean of its side's copies of the edge points.
void derive_midpoints(CanonicalBuilder& b, const FaceChord& chord) {
  b.derive(chord.near_midpoint, {chord.near_copies[0], chord.near_copies[1]});
  b.derive(chord.far_midpoint, {chord.far_copies[0], chord.far_copies[1]});
}

// MES under FaceRule::chord_midpoint: the chords of the bisected faces bisected on both sides (the
// face rule of an SS neighbour; the interior stays minimal).
void bisect_chords(CanonicalBuilder& b, const CutState& state, std::uint8_t bisected_faces) {
  for (int f = 0; f < kTetFaceCount; ++f) {
    if ((bisected_faces >> f & 1u) == 0) continue;
    const auto chord = chord_of(b, state, f);
    if (!chord) continue;
    derive_midpoints(b, *chord);
    b.bisect(chord->near_copies[0], chord->near_copies[1], chord->near_midpoint);
    b.bisect(chord->far_copies[0], chord->far_copies[1], chord->far_midpoint);
  }
}

// A face triangle, with a tet vertex on its side of the cut (for a complete cut's two cones).
struct SidedTriangle {
  Triangle corners;
  int side_vertex = -1;
};

// Face f triangulated by its own cut data (subdivision_pattern.h: a chord bisected if `bisect`, else
// the quad-diagonal rule alone); declares the midpoints it uses.
std::vector<SidedTriangle> symmetric_face(CanonicalBuilder& b, const CutState& state, int f, bool bisect) {
  const auto& v = fem::kLocalFaceVertices[static_cast<std::size_t>(f)];
  const int fronts = state.front_points[static_cast<std::size_t>(f)];
  int cut = 0;
  for (int k = 0; k < 3; ++k)
    cut += edge_is_cut(state, v[static_cast<std::size_t>(k)], v[static_cast<std::size_t>((k + 1) % 3)]) ? 1 : 0;
  if (cut == 0 && fronts == 0) return {{{V(v[0]), V(v[1]), V(v[2])}, v[0]}};
  if (cut == 1 && fronts == 1) {
    // The fan from the front point; the slit from it to the edge point separates the copies.
    for (int k = 0; k < 3; ++k) {
      const int u = v[static_cast<std::size_t>(k)], w = v[static_cast<std::size_t>((k + 1) % 3)];
      const int o = v[static_cast<std::size_t>((k + 2) % 3)];
      if (!edge_is_cut(state, u, w)) continue;
      const PatternNode p = F(f);
      return {{{p, V(u), X(u, w)}, u}, {{p, X(w, u), V(w)}, w}, {{p, V(w), V(o)}, w}, {{p, V(o), V(u)}, u}};
    }
  }
  if (const auto chord = chord_of(b, state, f)) {  // two cut edges and no front point
    const int a = chord->corner;
    const auto [p, q] = chord->far_vertices;
    const std::vector<Triangle> quad = b.face_quad(p, chord->far_copies[0], q, chord->far_copies[1]);
    if (!bisect)
      return {{{V(a), chord->near_copies[0], chord->near_copies[1]}, a}, {quad[0], p}, {quad[1], p}};
    derive_midpoints(b, *chord);
    std::vector<SidedTriangle> result{{{V(a), chord->near_copies[0], chord->near_midpoint}, a},
                                      {{V(a), chord->near_midpoint, chord->near_copies[1]}, a}};
    // The quad split by the lower-id diagonal (face_quad: its second triangle holds the chord),
    // then the chord bisected.
    result.push_back({quad[0], p});
    Triangle on_chord = quad[1];
    for (const PatternNode& end : chord->far_copies) {
      Triangle half = on_chord;
      *std::find(half.begin(), half.end(), end) = chord->far_midpoint;
      result.push_back({half, p});
    }
    return result;
  }
  throw std::logic_error("canonical_pattern: no symmetric face rule for face " + std::to_string(f) +
                         " of " + to_string(state));
}

// Symmetric subdivision of a canonical state: its faces coned from the centre.
void symmetric_pattern(CanonicalBuilder& b, const CutState& state, std::uint8_t bisected_faces) {
  std::vector<SidedTriangle> boundary;
  for (int f = 0; f < kTetFaceCount; ++f) {
    const auto face = symmetric_face(b, state, f, (bisected_faces >> f & 1u) != 0);
    boundary.insert(boundary.end(), face.begin(), face.end());
  }
  if (state.front_point_count() > 0) {
    // One centre, the middle of the front segment: the crack closes at the front.
    std::vector<PatternNode> fronts;
    for (int f = 0; f < kTetFaceCount; ++f)
      if (state.front_points[static_cast<std::size_t>(f)] != 0) fronts.push_back(F(f));
    if (fronts.size() != 2)
      throw std::logic_error("canonical_pattern: no symmetric pattern for " + to_string(state));
    const PatternNode centre = PatternNode::centre();
    b.derive(centre, fronts);
    std::vector<Triangle> all;
    for (const SidedTriangle& t : boundary) all.push_back(t.corners);
    b.cone(centre, all);
    return;
  }
  // A complete cut: a centre per side (connected by uncut edges), the mean of that side's copies
  // of the edge points (for class B of two opposite ones: its crack is a quad).
  std::array<int, 4> side_of{0, 1, 2, 3};
  for (int e = 0; e < 6; ++e)
    if ((state.cut_edges >> e & 1u) == 0) {
      const auto [p, q] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const int from = side_of[static_cast<std::size_t>(q)], to = side_of[static_cast<std::size_t>(p)];
      for (int& s : side_of) s = s == from ? to : s;
    }
  std::vector<int> cut_edges;
  for (int e = 0; e < 6; ++e)
    if ((state.cut_edges >> e & 1u) != 0) cut_edges.push_back(e);
  if (cut_edges.size() == 4) {
    // Keep the cut edge of lowest-ranked ends and the one opposite it (edge 5 - e).
    const auto ends_rank = [&](int e) {
      const auto [p, q] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const int low = b.lower(p, q);
      return std::pair{b.rank(low), b.rank(low == p ? q : p)};
    };
    const int first = *std::min_element(cut_edges.begin(), cut_edges.end(),
                                        [&](int x, int y) { return ends_rank(x) < ends_rank(y); });
    cut_edges = {first, 5 - first};
  }
  for (int side : std::set<int>(side_of.begin(), side_of.end())) {
    std::vector<int> members;
    for (int u = 0; u < kTetVertexCount; ++u)
      if (side_of[static_cast<std::size_t>(u)] == side) members.push_back(u);
    int name = members.front();
    for (int u : members) name = b.lower(name, u);
    std::vector<PatternNode> parents;
    for (int e : cut_edges) {
      const auto [p, q] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      parents.push_back(side_of[static_cast<std::size_t>(p)] == side ? X(p, q) : X(q, p));
    }
    const PatternNode centre = PatternNode::centre(name);
    b.derive(centre, parents);
    std::vector<Triangle> own;
    for (const SidedTriangle& t : boundary)
      if (side_of[static_cast<std::size_t>(t.side_vertex)] == side) own.push_back(t.corners);
    b.cone(centre, own);
  }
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
                                     const std::array<int, 4>& vertex_rank, FaceRule faces,
                                     std::uint8_t bisected_faces) {
  check_rank(vertex_rank);
  if ((bisected_faces & ~kAllFaces) != 0)
    throw std::invalid_argument("canonical_pattern: bisected faces " + std::to_string(bisected_faces) +
                                " name a face beyond the tet's four");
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
  // The start state, and 0x01: the tip's notch lies in one face.
  if (phase == CutPhase::start || canonical_state.cut_edge_count() == 0) return whole_tet();

  CanonicalBuilder b(reference_for(canonical_state), vertex_rank);
  if (family == PatternFamily::ss && faces == FaceRule::chord_midpoint) {
    symmetric_pattern(b, canonical_state, bisected_faces);
    return b.take();
  }
  // The minimal patterns; the minimal SS patterns share the MES topology of the class the state
  // freezes into (see README).
  switch (canonical_state.cut_edge_count()) {
    case 1:
      expect_canonical(canonical_state, 0b000001, {0, 0, 1, 1});
      pattern_c(b);
      break;
    case 2:
      expect_canonical(canonical_state, 0b000011, {0, 1, 1, 0});
      pattern_d(b);
      break;
    case 3:
      if (phase == CutPhase::complete) {
        expect_canonical(canonical_state, 0b000111, {0, 0, 0, 0});
        pattern_a(b);
      } else {
        expect_canonical(canonical_state, 0b001101, {1, 1, 0, 0});
        pattern_e(b);
      }
      break;
    case 4:
      expect_canonical(canonical_state, 0b011110, {0, 0, 0, 0});
      pattern_b(b);
      break;
    default:
      throw std::logic_error("canonical_pattern: no template for " + to_string(canonical_state));
  }
  if (faces == FaceRule::chord_midpoint) bisect_chords(b, canonical_state, bisected_faces);
  return b.take();
}

}  // namespace softcut::cutting
