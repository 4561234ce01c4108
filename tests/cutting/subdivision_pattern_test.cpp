#include "softcut/cutting/subdivision_pattern.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "planar_cut.h"
#include "softcut/cutting/canonical_form.h"
#include "softcut/cutting/state_catalog.h"

namespace softcut::cutting {
namespace {

using testing::HalfPlaneCut;
using testing::PlanarCutData;
using testing::SubdividedMesh;

// Documented in cutting/README.md ("Patterns"): fewest and most sub-tets over the id orders,
// and new nodes, per class.
struct ExpectedCounts {
  int fewest_tets;
  int most_tets;
  int new_nodes;
};
const std::map<std::string, ExpectedCounts> kExpectedCounts{
    {"0x01", {1, 1, 0}},  {"0xC1", {6, 6, 4}}, {"0xD1", {8, 8, 6}},
    {"0xE1", {9, 10, 8}}, {"0xA3", {4, 4, 6}}, {"0xB3", {6, 6, 8}},
    {"0xC3", {6, 6, 4}},  {"0xD3", {8, 8, 6}}, {"0xE3", {9, 10, 8}}};

// The same for symmetric subdivision (SS, FaceRule::chord_midpoint; README "Symmetric
// subdivision"): a cone over the faces' triangles, so no id order changes the count.
const std::map<std::string, ExpectedCounts> kSymmetricCounts{
    {"0x01", {1, 1, 0}},    {"0xC1", {10, 10, 5}}, {"0xD1", {14, 14, 9}},
    {"0xE1", {18, 18, 13}}, {"0xA3", {16, 16, 14}}, {"0xB3", {20, 20, 18}},
    {"0xC3", {10, 10, 5}},  {"0xD3", {14, 14, 9}}, {"0xE3", {18, 18, 13}}};

// The documented counts of a family under a face rule; MES under chord midpoints has no table
// (its bisections depend on the id order), nullptr.
const ExpectedCounts* expected_counts(PatternFamily family, FaceRule faces, const std::string& code) {
  if (faces == FaceRule::quad_diagonal) return &kExpectedCounts.at(code);
  return family == PatternFamily::ss ? &kSymmetricCounts.at(code) : nullptr;
}

constexpr std::array<FaceRule, 2> kFaceRules{FaceRule::quad_diagonal, FaceRule::chord_midpoint};

// The 24 orders of four global ids.
std::vector<fem::TetNodes> all_id_orders() {
  std::vector<fem::TetNodes> orders;
  fem::TetNodes ids{10, 11, 12, 13};
  do {
    orders.push_back(ids);
  } while (std::next_permutation(ids.begin(), ids.end()));
  return orders;
}

bool node_on_face(const PatternNode& node, int face) {
  switch (node.kind) {
    case PatternNodeKind::vertex:
      return node.a != face;
    case PatternNodeKind::edge_point:
      return node.a != face && node.b != face;
    case PatternNodeKind::face_point:
    case PatternNodeKind::face_midpoint:
      return node.a == face;
    case PatternNodeKind::centre:
      return false;  // inside the tet
  }
  return false;
}

TEST(SubdivisionPattern, TetAndNodeCountsPerClassForEveryStateAndIdOrder) {
  const StateCatalog catalog;
  std::set<std::string> seen;
  std::map<std::string, int> fewest, most;
  for (const LabelledState& labelled : catalog.states()) {
    const StateClass& c = catalog.classes()[static_cast<std::size_t>(labelled.class_index)];
    if (c.phase == CutPhase::start) continue;
    const bool end = c.phase == CutPhase::complete || c.phase == CutPhase::partial;
    for (const fem::TetNodes& ids : all_id_orders())
      for (PatternFamily family : {PatternFamily::mes, PatternFamily::ss}) {
        if (family == PatternFamily::mes && !end) continue;
        const SubdivisionPattern p = pattern(family, labelled.state, ids);
        const ExpectedCounts expected = kExpectedCounts.at(c.code);
        ASSERT_GE(static_cast<int>(p.tets.size()), expected.fewest_tets)
            << c.code << " " << to_string(labelled.state);
        ASSERT_LE(static_cast<int>(p.tets.size()), expected.most_tets)
            << c.code << " " << to_string(labelled.state);
        ASSERT_EQ(p.new_node_count(), expected.new_nodes)
            << c.code << " " << to_string(labelled.state);
        fewest[c.code] =
            std::min(fewest.count(c.code) ? fewest[c.code] : 1000, static_cast<int>(p.tets.size()));
        most[c.code] = std::max(most[c.code], static_cast<int>(p.tets.size()));
        for (const PatternNode& n : p.nodes()) {
          // Edge points only on cut edges, face points only on faces with front points.
          if (n.kind == PatternNodeKind::edge_point) {
            EXPECT_TRUE(labelled.state.edge_is_cut(n.edge())) << to_string(n);
          }
          if (n.kind == PatternNodeKind::face_point) {
            EXPECT_GT(labelled.state.front_points[static_cast<std::size_t>(n.a)], 0)
                << to_string(n);
          }
        }
        for (const auto& t : p.tets) {
          const std::set<PatternNode> distinct(t.begin(), t.end());
          EXPECT_EQ(distinct.size(), 4u);
          // No sub-tet lies flat in a face of the tet.
          for (int f = 0; f < kTetFaceCount; ++f)
            EXPECT_LT(std::count_if(t.begin(), t.end(),
                                    [f](const PatternNode& n) { return node_on_face(n, f); }),
                      4);
        }
        seen.insert(c.code);
      }
  }
  EXPECT_EQ(seen.size(), kExpectedCounts.size());
  // The bounds are attained: the documented range is exact.
  for (const auto& [code, expected] : kExpectedCounts) {
    EXPECT_EQ(fewest[code], expected.fewest_tets) << code;
    EXPECT_EQ(most[code], expected.most_tets) << code;
  }
}

// The faces with a chord (two cut edges, no front point): the paper's "incised faces".
int chord_faces(const CutState& state) {
  int count = 0;
  for (int f = 0; f < kTetFaceCount; ++f) {
    int cut = 0;
    for (int e : edges_of_face(f)) cut += state.edge_is_cut(e) ? 1 : 0;
    count += cut == 2 && state.front_points[static_cast<std::size_t>(f)] == 0 ? 1 : 0;
  }
  return count;
}

std::set<std::array<MeshPatternNode, 3>> triangles_on_face(const SubdivisionPattern& p,
                                                           const fem::TetNodes& tet, int face);

TEST(SubdivisionPattern, SymmetricSubdivisionConesTheSplitFacesFromTheCentreForEveryStateAndIdOrder) {
  const StateCatalog catalog;
  std::set<std::string> seen;
  for (const LabelledState& labelled : catalog.states()) {
    const StateClass& c = catalog.classes()[static_cast<std::size_t>(labelled.class_index)];
    if (c.phase == CutPhase::start || labelled.state.cut_edge_count() == 0) continue;
    const bool end = c.phase == CutPhase::complete || c.phase == CutPhase::partial;
    for (const fem::TetNodes& ids : all_id_orders()) {
      const std::string context = c.code + " " + to_string(labelled.state);
      const SubdivisionPattern p = ss_pattern(labelled.state, ids, FaceRule::chord_midpoint);
      seen.insert(c.code);
      EXPECT_EQ(static_cast<int>(p.tets.size()), kSymmetricCounts.at(c.code).most_tets) << context;
      EXPECT_EQ(p.new_node_count(), kSymmetricCounts.at(c.code).new_nodes) << context;
      // A cone: one sub-tet per face triangle, each with exactly one centre as its apex.
      std::size_t face_triangles = 0;
      for (int f = 0; f < kTetFaceCount; ++f) face_triangles += triangles_on_face(p, ids, f).size();
      EXPECT_EQ(p.tets.size(), face_triangles) << context;
      for (const auto& t : p.tets)
        EXPECT_EQ(std::count_if(t.begin(), t.end(),
                                [](const PatternNode& n) { return n.kind == PatternNodeKind::centre; }),
                  1)
            << context;
      // Two midpoints per incised face, one centre for a cut with a front, one per side for a
      // complete one; each midpoint the mean of two edge points of its face.
      int midpoints = 0, centres = 0;
      for (const DerivedNode& d : p.derived) {
        if (d.node.kind == PatternNodeKind::face_midpoint) {
          ++midpoints;
          ASSERT_EQ(d.parents.size(), 2u) << context;
          for (const PatternNode& parent : d.parents) {
            ASSERT_EQ(parent.kind, PatternNodeKind::edge_point) << context;
            EXPECT_TRUE(node_on_face(parent, d.node.a)) << context << " " << to_string(parent);
          }
        } else {
          ASSERT_EQ(d.node.kind, PatternNodeKind::centre) << context;
          ++centres;
        }
      }
      EXPECT_EQ(midpoints, 2 * chord_faces(labelled.state)) << context;
      EXPECT_EQ(centres, labelled.state.front_point_count() > 0 ? 1 : 2) << context;
      if (!end) continue;
      // More sub-tets than MES under the same face rule, which bisects its chords: more than MES.
      const SubdivisionPattern mes_minimal = mes_pattern(labelled.state, ids);
      const SubdivisionPattern mes_bisected = mes_pattern(labelled.state, ids, FaceRule::chord_midpoint);
      EXPECT_GT(p.tets.size(), mes_bisected.tets.size()) << context;
      if (chord_faces(labelled.state) > 0)
        EXPECT_GT(mes_bisected.tets.size(), mes_minimal.tets.size()) << context;
      else
        EXPECT_EQ(mes_bisected.tets, mes_minimal.tets) << context;
    }
  }
  EXPECT_EQ(seen.size(), kSymmetricCounts.size() - 1);  // all classes but the notch 0x01
}

// The face rule, stated independently: the triangles a pattern puts on one face of the tet, as
// global (mesh) nodes, depend only on that face's cut data and ids. Two tets sharing the face
// with the same cut data therefore split it identically.
std::set<std::array<MeshPatternNode, 3>> triangles_on_face(const SubdivisionPattern& p,
                                                           const fem::TetNodes& tet, int face) {
  std::set<std::array<MeshPatternNode, 3>> triangles;
  for (const auto& sub_tet : p.tets)
    for (int drop = 0; drop < 4; ++drop) {
      std::vector<PatternNode> corners;
      for (int k = 0; k < 4; ++k)
        if (k != drop) corners.push_back(sub_tet[static_cast<std::size_t>(k)]);
      if (!std::all_of(corners.begin(), corners.end(),
                       [face](const PatternNode& n) { return node_on_face(n, face); }))
        continue;
      std::array<MeshPatternNode, 3> global{};
      for (std::size_t k = 0; k < 3; ++k) global[k] = mesh_node(corners[k], tet);
      std::sort(global.begin(), global.end());
      triangles.insert(global);
    }
  return triangles;
}

TEST(SubdivisionPattern, FaceSplitDependsOnlyOnTheFaceForEveryStatePairIdOrderAndFaceRule) {
  const StateCatalog catalog;
  // Key: face rule, whether the face bisects its chord, global face data (sorted ids, cut edges
  // as global keys, front point present); value: the triangles seen for it. Every tet of every
  // state, family, id order and set of bisected faces (the other faces' choice) must agree (MES
  // and SS tets under one rule conform, also where a cutter bisects some faces only: the hybrid).
  std::map<std::tuple<FaceRule, bool, fem::FaceKey, std::set<fem::EdgeKey>, bool>,
           std::set<std::array<MeshPatternNode, 3>>>
      split_of_face;
  std::vector<std::pair<FaceRule, std::uint8_t>> rules{{FaceRule::quad_diagonal, 0}};
  for (std::uint8_t bisected = 0; bisected <= kAllFaces; ++bisected)
    rules.emplace_back(FaceRule::chord_midpoint, bisected);
  int comparisons = 0;
  for (const LabelledState& labelled : catalog.states()) {
    if (phase_of(labelled.state) == CutPhase::start) continue;
    if (labelled.state.cut_edge_count() == 0) continue;  // 0x01 keeps the tet whole
    for (const fem::TetNodes& ids : all_id_orders())
      for (const auto& [faces, bisected_faces] : rules)
      for (PatternFamily family : {PatternFamily::mes, PatternFamily::ss}) {
        if (family == PatternFamily::mes && phase_of(labelled.state) == CutPhase::cutting) continue;
        const SubdivisionPattern& p = pattern(family, labelled.state, ids, faces, bisected_faces);
        for (int f = 0; f < kTetFaceCount; ++f) {
          std::set<fem::EdgeKey> cut;
          for (int e : edges_of_face(f))
            if (labelled.state.edge_is_cut(e)) cut.insert(fem::edge_key_of(ids, e));
          const bool bisected = faces == FaceRule::chord_midpoint && (bisected_faces >> f & 1u) != 0;
          const auto key = std::tuple(faces, bisected, fem::face_key_of(ids, f), cut,
                                      labelled.state.front_points[static_cast<std::size_t>(f)] > 0);
          const auto triangles = triangles_on_face(p, ids, f);
          const auto [it, inserted] = split_of_face.emplace(key, triangles);
          if (!inserted) {
            ++comparisons;
            ASSERT_EQ(it->second, triangles) << "face " << f << " of " << to_string(labelled.state);
          }
          // Whole; a triangle and a quad (its chord bisected: 2 + 3); a fan of 4.
          const std::size_t chord = bisected ? 5 : 3;
          const std::size_t expected = cut.empty() ? 1 : cut.size() == 2 ? chord : 4;
          EXPECT_EQ(triangles.size(), expected)
              << "face " << f << " of " << to_string(labelled.state);
        }
      }
  }
  EXPECT_GT(comparisons, 30000);
}

// Nodes added in a shuffled order, so the global ids rank the corners in every possible way.
fem::TetMesh mesh_with_shuffled_ids(std::mt19937& random, std::vector<fem::Vec3> positions,
                                    std::vector<std::array<int, 4>> tets_by_position) {
  std::vector<int> order(positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), random);
  fem::TetMesh mesh;
  std::vector<fem::NodeId> id_of(positions.size());
  for (int k : order)
    id_of[static_cast<std::size_t>(k)] = mesh.add_node(positions[static_cast<std::size_t>(k)]);
  for (const auto& t : tets_by_position) {
    fem::TetNodes nodes{};
    for (std::size_t k = 0; k < 4; ++k) nodes[k] = id_of[static_cast<std::size_t>(t[k])];
    const auto p = [&](std::size_t k) { return mesh.rest_position(nodes[k]); };
    if (fem::signed_tet_volume(p(0), p(1), p(2), p(3)) < 0) std::swap(nodes[2], nodes[3]);
    mesh.add_tet(nodes);
  }
  return mesh;
}

fem::Vec3 jittered(std::mt19937& random, const fem::Vec3& x, double amount) {
  std::uniform_real_distribution<double> uniform(-amount, amount);
  return x + fem::Vec3(uniform(random), uniform(random), uniform(random));
}

// Checks shared by the single-tet and pair tests. Tolerances: the sub-tet volumes are sums of a
// dozen determinants of O(1) coordinates, so their total matches the original to ~1e-15
// relative; 1e-12 leaves room without hiding a missing or doubled sub-tet (>= 1e-3 relative for
// the well-separated cuts generated here).
void expect_valid_subdivision(const fem::TetMesh& original, const SubdividedMesh& cut,
                              const std::string& context) {
  const auto violations = cut.mesh.validate();
  EXPECT_TRUE(violations.empty()) << context << ": " << violations.size() << " violations, first: "
                                  << (violations.empty() ? "" : violations.front().message);
  cut.mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    EXPECT_GT(cut.mesh.signed_volume(t), 0.0) << context << " sub-tet " << t;
  });
  EXPECT_NEAR(cut.mesh.total_volume(), original.total_volume(), 1e-12 * original.total_volume())
      << context;
}

TEST(SubdivisionPattern, SingleTetPlanarCutsGiveValidConformingSubdivisions) {
  const StateCatalog catalog;
  std::mt19937 random(1234);
  std::map<std::string, int> seen;  // class code -> samples
  int samples = 0;
  for (int trial = 0; trial < 6000 && samples < 3000; ++trial) {
    const fem::TetMesh mesh =
        mesh_with_shuffled_ids(random,
                               {jittered(random, {0, 0, 0}, 0.2), jittered(random, {1, 0, 0}, 0.2),
                                jittered(random, {0, 1, 0}, 0.2), jittered(random, {0, 0, 1}, 0.2)},
                               {{0, 1, 2, 3}});
    const HalfPlaneCut cut = testing::random_half_plane(random, mesh, 0, 0.4);
    const PlanarCutData data = testing::planar_cut_data(mesh, {0}, cut, 0.03);
    if (!data.well_separated || data.edge_parameter.empty()) continue;
    ++samples;
    for (const FaceRule faces : kFaceRules)
    for (const auto& [family, tool_inside] :
         {std::pair{PatternFamily::mes, false}, std::pair{PatternFamily::ss, false},
          std::pair{PatternFamily::ss, true}}) {
      const SubdividedMesh result = testing::subdivide(mesh, {0}, data, family, tool_inside, faces);
      const CutState& state = result.states.front();
      const std::string code = catalog.class_of(*catalog.find(state)).code;
      const std::string context = to_string(family) + " " + to_string(faces) + " " + code + " " +
                                  to_string(state) + " trial " + std::to_string(trial);
      ++seen[code];
      if (const ExpectedCounts* expected = expected_counts(family, faces, code)) {
        EXPECT_GE(result.sub_tet_counts.front(), expected->fewest_tets) << context;
        EXPECT_LE(result.sub_tet_counts.front(), expected->most_tets) << context;
      }
      expect_valid_subdivision(mesh, result, context);
      // A complete cut separates the tet into two pieces; a partial one leaves it whole.
      const int pieces = phase_of(state) == CutPhase::complete ? 2 : 1;
      EXPECT_EQ(result.mesh.connected_components().count, pieces) << context;
    }
  }
  RecordProperty("samples", samples);
  EXPECT_GE(samples, 2000);
  // Every end class and every SS cutting state with a pattern, each many times.
  for (const auto& [code, counts] : kExpectedCounts) {
    if (code == "0x01") continue;  // planar cuts never leave a tip notch
    EXPECT_GE(seen[code], 20) << code;
  }
}

// Two tets sharing a face (a b c with apexes d, e on either side), cut by one half-plane; each
// tet takes the pattern of its own state, in any mix of families (MES core next to SS hull).
TEST(SubdivisionPattern, FaceSharingPairPlanarCutsConform) {
  const StateCatalog catalog;
  std::mt19937 random(98765);
  std::map<std::string, int> seen_sharing;  // class code of a tet whose shared face is cut
  int samples = 0;
  for (int trial = 0; trial < 8000 && samples < 4000; ++trial) {
    const fem::TetMesh mesh = mesh_with_shuffled_ids(
        random,
        {jittered(random, {0, 0, 0}, 0.2), jittered(random, {1, 0, 0}, 0.2),
         jittered(random, {0.4, 0.9, 0}, 0.2), jittered(random, {0.45, 0.3, 0.9}, 0.2),
         jittered(random, {0.45, 0.3, -0.9}, 0.2)},
        {{0, 1, 2, 3}, {0, 2, 1, 4}});
    ASSERT_TRUE(mesh.validate().empty());
    const std::vector<fem::TetId> both{0, 1};
    const HalfPlaneCut cut = testing::random_half_plane(random, mesh, trial % 2, 0.5);
    const PlanarCutData data = testing::planar_cut_data(mesh, both, cut, 0.03);
    if (!data.well_separated || data.edge_parameter.empty()) continue;
    ++samples;
    const fem::FaceKey shared = fem::make_face_key(mesh.tet(0)[0], mesh.tet(0)[1], mesh.tet(0)[2]);
    bool shared_is_cut = false;
    for (const auto& [edge, t] : data.edge_parameter)
      if (std::count(shared.nodes.begin(), shared.nodes.end(), edge.nodes[0]) &&
          std::count(shared.nodes.begin(), shared.nodes.end(), edge.nodes[1]))
        shared_is_cut = true;

    for (const FaceRule faces : kFaceRules)
    for (const auto& [family, tool_inside] :
         {std::pair{PatternFamily::mes, false}, std::pair{PatternFamily::ss, true}}) {
      const SubdividedMesh result = testing::subdivide(mesh, both, data, family, tool_inside, faces);
      std::string context = to_string(family) + " " + to_string(faces) + " trial " + std::to_string(trial);
      for (const CutState& s : result.states) {
        const std::string code = catalog.class_of(*catalog.find(s)).code;
        context += " " + code;
        if (shared_is_cut) ++seen_sharing[code];
      }
      expect_valid_subdivision(mesh, result, context);
      EXPECT_LE(result.mesh.connected_components().count, 3) << context;
    }
    // The hull/core interface: one tet MES (end state, core, or a shortcut), the other SS with
    // the blade still inside (hull), under either face rule.
    for (const FaceRule faces : kFaceRules)
      for (int mes_tet = 0; mes_tet < 2; ++mes_tet) {
        std::vector<testing::TetTreatment> treatments(2, {PatternFamily::ss, true, faces});
        treatments[static_cast<std::size_t>(mes_tet)] = {PatternFamily::mes, false, faces};
        const SubdividedMesh result = testing::subdivide(mesh, both, data, treatments);
        expect_valid_subdivision(mesh, result, "mixed " + to_string(faces) + " trial " + std::to_string(trial));
      }
    // The hybrid's interface (NonProgressiveCutter): a random set of the five nodes is on the
    // original surface; a tet holding one is a hull tet (symmetric SS with the blade inside or at
    // its end, or an MES shortcut) bisecting the faces that hold one, a tet holding none is a core
    // tet (MES, nothing bisected).
    const int surface = std::uniform_int_distribution<int>(0, 31)(random);
    const auto on_surface = [&](fem::NodeId n) { return (surface >> n & 1) != 0; };
    for (const auto& [hull_family, hull_inside] :
         {std::pair{PatternFamily::ss, true}, std::pair{PatternFamily::ss, false},
          std::pair{PatternFamily::mes, false}}) {
      std::vector<testing::TetTreatment> treatments;
      std::string context = "hybrid surface " + std::to_string(surface) + " hull " + to_string(hull_family) +
                            (hull_inside ? " inside" : "") + " trial " + std::to_string(trial);
      for (fem::TetId t : both) {
        const fem::TetNodes& nodes = mesh.tet(t);
        std::uint8_t bisected = 0;
        for (int f = 0; f < kTetFaceCount; ++f)
          for (int k = 0; k < 4; ++k)
            if (k != f && on_surface(nodes[static_cast<std::size_t>(k)])) bisected = static_cast<std::uint8_t>(bisected | 1u << f);
        if (bisected == 0)
          treatments.push_back({PatternFamily::mes, false, FaceRule::chord_midpoint, 0});
        else
          treatments.push_back({hull_family, hull_inside, FaceRule::chord_midpoint, bisected});
        context += " mask " + std::to_string(bisected);
      }
      expect_valid_subdivision(mesh, testing::subdivide(mesh, both, data, treatments), context);
    }
  }
  RecordProperty("samples", samples);
  EXPECT_GE(samples, 3000);
  for (const std::string code : {"0xA3", "0xB3", "0xC3", "0xD3", "0xE3", "0xC1", "0xD1", "0xE1"})
    EXPECT_GE(seen_sharing[code], 20) << code;
}

TEST(SubdivisionPattern, BadInputIsRejectedWithAMessage) {
  const fem::TetNodes ids{0, 1, 2, 3};
  CutState cutting_state{0b000001, {0, 0, 1, 1}, true};
  EXPECT_THROW(mes_pattern(cutting_state, ids), std::invalid_argument);  // MES needs an end state
  EXPECT_NO_THROW(ss_pattern(cutting_state, ids));
  CutState odd{0b000001, {}, false};
  EXPECT_THROW(ss_pattern(odd, ids), std::invalid_argument);
  EXPECT_THROW(mes_pattern(CutState{0b000111, {}, false}, {0, 1, 1, 3}), std::invalid_argument);
  // A labelled state that is not its class's representative has no template of its own.
  EXPECT_THROW(canonical_pattern(PatternFamily::mes, CutState{0b111000, {}, false}, {0, 1, 2, 3}),
               std::invalid_argument);
  EXPECT_THROW(canonical_pattern(PatternFamily::mes, CutState{0b000111, {}, false}, {0, 1, 1, 3}),
               std::invalid_argument);
  EXPECT_THROW(quad_diagonal_vertex(4, 4), std::invalid_argument);
  EXPECT_THROW(parse_face_rule("midpoints"), std::invalid_argument);
  EXPECT_EQ(parse_face_rule(to_string(FaceRule::chord_midpoint)), FaceRule::chord_midpoint);
  EXPECT_THROW(PatternNode::face_midpoint(2, 2), std::invalid_argument);  // vertex 2 is off face 2
  EXPECT_EQ(quad_diagonal_vertex(9, 4), 4);
  // A tet has four faces: a fifth bit is no set of bisected faces.
  const CutState corner{0b000111, {}, false};
  EXPECT_THROW(mes_pattern(corner, ids, FaceRule::chord_midpoint, 0b10000), std::invalid_argument);
  EXPECT_THROW(canonical_pattern(PatternFamily::ss, corner, {0, 1, 2, 3}, FaceRule::chord_midpoint, 0x20),
               std::invalid_argument);
  // No face bisected: symmetric SS still cones from its centres, MES is the minimal pattern.
  EXPECT_EQ(mes_pattern(corner, ids, FaceRule::chord_midpoint, 0).tets, mes_pattern(corner, ids).tets);
  EXPECT_GT(ss_pattern(corner, ids, FaceRule::chord_midpoint, 0).tets.size(), mes_pattern(corner, ids).tets.size());
}

}  // namespace
}  // namespace softcut::cutting
