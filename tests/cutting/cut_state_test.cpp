#include "softcut/cutting/cut_state.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <map>
#include <random>
#include <set>
#include <vector>

#include "softcut/cutting/state_catalog.h"
#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {
namespace {

// Every state with at most two front points per face, 0..2 in total, either tool flag.
std::vector<CutState> all_candidate_states() {
  std::vector<CutState> states;
  for (int mask = 0; mask < 64; ++mask)
    for (int packed = 0; packed < 81; ++packed) {  // 3^4 front-point counts in 0..2
      std::array<std::uint8_t, 4> counts{};
      int rest = packed;
      for (auto& c : counts) {
        c = static_cast<std::uint8_t>(rest % 3);
        rest /= 3;
      }
      for (bool tool : {false, true}) states.push_back({static_cast<std::uint8_t>(mask), counts, tool});
    }
  return states;
}

// An independent statement of the rule: list the boundary points per face from the vertex
// triples of fem/mesh_keys.h, then walk the loop from one point and require it to visit all.
bool valid_by_walking_the_loop(const CutState& s) {
  const int front = s.front_point_count();
  if (front != 0 && front != 2) return false;
  if (s.tool_inside && front == 0) return false;
  if (front == 2 && !s.tool_inside && s.cut_edges == 0) return false;  // frozen notch
  // Points: ("edge", k) or ("front", j); per face, the points lying on it.
  std::vector<std::pair<char, int>> points;
  std::map<std::pair<char, int>, std::vector<std::pair<char, int>>> neighbours;
  std::vector<int> front_face;
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < s.front_points[static_cast<std::size_t>(f)]; ++k) front_face.push_back(f);
  for (int e = 0; e < 6; ++e)
    if (s.cut_edges >> e & 1) points.push_back({'e', e});
  for (int j = 0; j < front; ++j) points.push_back({'p', j});
  for (int f = 0; f < 4; ++f) {
    const auto& corners = fem::kLocalFaceVertices[static_cast<std::size_t>(f)];
    std::vector<std::pair<char, int>> on_face;
    for (int e = 0; e < 6; ++e) {
      const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const bool edge_on_face = std::count(corners.begin(), corners.end(), ends[0]) &&
                                std::count(corners.begin(), corners.end(), ends[1]);
      if (edge_on_face && (s.cut_edges >> e & 1)) on_face.push_back({'e', e});
    }
    for (int j = 0; j < front; ++j)
      if (front_face[static_cast<std::size_t>(j)] == f) on_face.push_back({'p', j});
    if (on_face.size() != 0 && on_face.size() != 2) return false;
    if (on_face.size() == 2) {
      neighbours[on_face[0]].push_back(on_face[1]);
      neighbours[on_face[1]].push_back(on_face[0]);
    }
  }
  if (front == 2) {
    neighbours[{'p', 0}].push_back({'p', 1});
    neighbours[{'p', 1}].push_back({'p', 0});
  }
  if (points.empty()) return true;
  std::set<std::pair<char, int>> seen{points.front()};
  std::vector<std::pair<char, int>> stack{points.front()};
  while (!stack.empty()) {
    const auto p = stack.back();
    stack.pop_back();
    for (const auto& q : neighbours[p])
      if (seen.insert(q).second) stack.push_back(q);
  }
  return seen.size() == points.size();
}

TEST(CutState, RuleAgreesWithIndependentLoopWalk) {
  int valid = 0;
  for (const CutState& s : all_candidate_states()) {
    EXPECT_EQ(is_valid(s), valid_by_walking_the_loop(s)) << to_string(s);
    if (is_valid(s)) ++valid;
  }
  EXPECT_EQ(valid, StateCatalog().size());
}

TEST(CutState, CountsOfValidStatesByPhase) {
  std::map<CutPhase, int> by_phase;
  for (const CutState& s : all_candidate_states())
    if (is_valid(s)) ++by_phase[phase_of(s)];
  EXPECT_EQ(by_phase[CutPhase::start], 1);
  EXPECT_EQ(by_phase[CutPhase::complete], 7);   // 4 vertex cut-offs + 3 splits 2+2
  EXPECT_EQ(by_phase[CutPhase::partial], 30);   // 6 + 12 + 12
  EXPECT_EQ(by_phase[CutPhase::cutting], 34);   // the partial shapes + 4 tip-entered notches
  EXPECT_EQ(by_phase[CutPhase::complete] + by_phase[CutPhase::partial], 37);
}

TEST(CutState, DefectsNameTheBrokenRule) {
  CutState three_points;
  three_points.front_points = {1, 1, 1, 0};
  three_points.tool_inside = true;
  EXPECT_EQ(find_defect(three_points), CutDefect::front_point_count);

  CutState odd;  // e0 alone: its two faces f2, f3 hold one boundary point each
  odd.cut_edges = 0b000001;
  EXPECT_EQ(find_defect(odd), CutDefect::face_count_odd);

  CutState triangle;  // all three edges of face 3 cut
  triangle.cut_edges = 0b001011;
  EXPECT_EQ(find_defect(triangle), CutDefect::face_crossed_twice);

  // The star of vertex 3 closes its own loop; a notch on face 3 would be a second disk.
  CutState two_disks;
  two_disks.cut_edges = 0b110100;  // e2, e4, e5
  two_disks.front_points = {0, 0, 0, 2};
  two_disks.tool_inside = true;
  EXPECT_EQ(find_defect(two_disks), CutDefect::disconnected);

  CutState idle_tool;
  idle_tool.tool_inside = true;
  EXPECT_EQ(find_defect(idle_tool), CutDefect::tool_without_front);

  CutState notch;
  notch.front_points = {0, 2, 0, 0};
  EXPECT_EQ(find_defect(notch), CutDefect::frozen_notch);
  EXPECT_THROW(phase_of(notch), std::invalid_argument);
}

TEST(CutState, CodeIsUniqueAndPermutationKeepsValidity) {
  std::set<std::uint16_t> codes;
  for (const CutState& s : all_candidate_states()) {
    EXPECT_TRUE(codes.insert(s.code()).second) << to_string(s);
    for (const TetPermutation& p : tet_symmetries()) EXPECT_EQ(is_valid(permuted(s, p)), is_valid(s));
  }
}

// Geometric check of the rule: cut a tet by a plane, keep the half-plane behind a straight front
// line, and read off the labelled end state (cut edges behind the front; front points on the
// faces whose plane-section segment the front crosses). Planar cuts realise exactly the valid
// complete and partial states.
TEST(CutState, PlanarHalfPlaneCutsRealiseExactlyTheValidEndStates) {
  std::mt19937 random(20240611);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto random_vector = [&] { return Eigen::Vector3d(uniform(random), uniform(random), uniform(random)); };

  std::set<std::uint16_t> realised;
  for (int sample = 0; sample < 20000; ++sample) {
    std::array<Eigen::Vector3d, 4> p{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                     Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
    for (auto& q : p) q += 0.3 * random_vector();
    std::array<double, 4> w{};
    double total = 0;
    for (auto& x : w) total += (x = 0.05 + std::abs(uniform(random)));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v = 0; v < 4; ++v) centre += w[static_cast<std::size_t>(v)] / total * p[static_cast<std::size_t>(v)];

    const Eigen::Vector3d normal = random_vector().normalized();
    std::array<double, 4> side{};
    for (int v = 0; v < 4; ++v) side[static_cast<std::size_t>(v)] = normal.dot(p[static_cast<std::size_t>(v)] - centre);
    // The plane section: one point per edge whose ends lie on opposite sides.
    std::map<int, Eigen::Vector3d> section;
    for (int e = 0; e < 6; ++e) {
      const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const double a = side[static_cast<std::size_t>(ends[0])], b = side[static_cast<std::size_t>(ends[1])];
      if (a * b < 0)
        section[e] = p[static_cast<std::size_t>(ends[0])] +
                     a / (a - b) * (p[static_cast<std::size_t>(ends[1])] - p[static_cast<std::size_t>(ends[0])]);
    }
    // The front: a line in the plane through a point near the centre; behind it is cut.
    const Eigen::Vector3d in_plane = random_vector();
    const Eigen::Vector3d front_normal = (in_plane - in_plane.dot(normal) * normal).normalized();
    Eigen::Vector3d offset = 0.5 * random_vector();
    offset -= offset.dot(normal) * normal;
    const Eigen::Vector3d front_point = centre + offset;
    auto behind = [&](const Eigen::Vector3d& x) { return front_normal.dot(x - front_point) < 0; };

    CutState state;
    for (const auto& [e, x] : section)
      if (behind(x)) state.cut_edges = static_cast<std::uint8_t>(state.cut_edges | 1u << e);
    // Section segments join section points on edges sharing a face; the front crosses a segment
    // whose ends lie on opposite sides of it.
    for (const auto& [e, x] : section)
      for (const auto& [g, y] : section)
        if (e < g) {
          const auto fe = faces_of_edge(e), fg = faces_of_edge(g);
          for (int f : fe)
            if ((f == fg[0] || f == fg[1]) && behind(x) != behind(y))
              ++state.front_points[static_cast<std::size_t>(f)];
        }
    if (state.cut_edges == 0) continue;  // the front missed the section: nothing cut
    EXPECT_TRUE(is_valid(state)) << to_string(state);
    realised.insert(state.code());
  }

  std::set<std::uint16_t> valid_end_states;
  for (const CutState& s : all_candidate_states())
    if (is_valid(s) && (phase_of(s) == CutPhase::complete || phase_of(s) == CutPhase::partial))
      valid_end_states.insert(s.code());
  EXPECT_EQ(realised, valid_end_states);
}

}  // namespace
}  // namespace softcut::cutting
