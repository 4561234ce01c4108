#include "softcut/cutting/cut_state.h"

#include <bit>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace softcut::cutting {
namespace {

// Union-find over at most 6 edge points and 2 front points.
struct PointSets {
  std::array<int, kTetEdgeCount + 2> parent{};
  PointSets() { std::iota(parent.begin(), parent.end(), 0); }
  int root(int p) {
    while (parent[static_cast<std::size_t>(p)] != p) p = parent[static_cast<std::size_t>(p)];
    return p;
  }
  void join(int a, int b) { parent[static_cast<std::size_t>(root(a))] = root(b); }
};

// Rule 3 under rules 1 and 2: join the two boundary points of every face, and the two front
// points along the front arc; one set means one loop.
bool boundary_is_one_loop(const CutState& state) {
  constexpr int kFirstFrontPoint = kTetEdgeCount;
  std::vector<int> points;
  for (int e = 0; e < kTetEdgeCount; ++e)
    if (state.edge_is_cut(e)) points.push_back(e);
  // Front points get ids 6 and 7 in face order; remember which face each lies on.
  std::array<int, 2> front_point_face{-1, -1};
  int next_front = 0;
  for (int f = 0; f < kTetFaceCount; ++f)
    for (int k = 0; k < state.front_points[static_cast<std::size_t>(f)]; ++k) {
      front_point_face[static_cast<std::size_t>(next_front)] = f;
      points.push_back(kFirstFrontPoint + next_front++);
    }
  if (points.empty()) return true;

  PointSets sets;
  for (int f = 0; f < kTetFaceCount; ++f) {
    std::vector<int> on_face;
    for (int e : edges_of_face(f))
      if (state.edge_is_cut(e)) on_face.push_back(e);
    for (int k = 0; k < next_front; ++k)
      if (front_point_face[static_cast<std::size_t>(k)] == f) on_face.push_back(kFirstFrontPoint + k);
    if (on_face.size() == 2) sets.join(on_face[0], on_face[1]);
  }
  if (next_front == 2) sets.join(kFirstFrontPoint, kFirstFrontPoint + 1);

  const int first = sets.root(points.front());
  for (int p : points)
    if (sets.root(p) != first) return false;
  return true;
}

}  // namespace

bool CutState::edge_is_cut(int local_edge) const {
  if (local_edge < 0 || local_edge >= kTetEdgeCount)
    throw std::invalid_argument("CutState::edge_is_cut: local edge " + std::to_string(local_edge) +
                                " is not in 0..5");
  return (cut_edges >> local_edge & 1u) != 0;
}

int CutState::cut_edge_count() const { return std::popcount(static_cast<unsigned>(cut_edges)); }

int CutState::front_point_count() const {
  return front_points[0] + front_points[1] + front_points[2] + front_points[3];
}

int CutState::boundary_points_on_face(int local_face) const {
  int count = 0;
  for (int e : edges_of_face(local_face))
    if (edge_is_cut(e)) ++count;
  return count + front_points[static_cast<std::size_t>(local_face)];
}

std::uint16_t CutState::code() const {
  for (std::uint8_t count : front_points)
    if (count > 3)
      throw std::invalid_argument("CutState::code: " + std::to_string(count) +
                                  " front points on one face do not fit the 2-bit field");
  unsigned packed = static_cast<unsigned>(cut_edges & 0x3Fu) << 8;
  for (int f = 0; f < kTetFaceCount; ++f)
    packed |= static_cast<unsigned>(front_points[static_cast<std::size_t>(f)] & 0x3u) << (2 * f);
  if (tool_inside) packed |= 1u << 14;
  return static_cast<std::uint16_t>(packed);
}

std::string_view to_string(CutDefect defect) {
  switch (defect) {
    case CutDefect::none: return "valid";
    case CutDefect::front_point_count: return "front points must number 0 or 2";
    case CutDefect::face_crossed_twice: return "a face holds more than 2 boundary points";
    case CutDefect::face_count_odd: return "a face holds an odd number of boundary points";
    case CutDefect::tool_without_front: return "tool inside but no front points";
    case CutDefect::frozen_notch: return "frozen notch: front on one face, no cut edge, tool gone";
    case CutDefect::disconnected: return "the cut boundary forms more than one loop";
  }
  return "unknown defect";
}

std::string_view to_string(CutPhase phase) {
  switch (phase) {
    case CutPhase::start: return "start";
    case CutPhase::cutting: return "cutting";
    case CutPhase::complete: return "complete";
    case CutPhase::partial: return "partial";
  }
  return "unknown phase";
}

CutDefect find_defect(const CutState& state) {
  if ((state.cut_edges & ~0x3Fu) != 0)
    throw std::invalid_argument("find_defect: cut-edge mask has bits above e5");
  const int front = state.front_point_count();
  if (front != 0 && front != 2) return CutDefect::front_point_count;
  for (int f = 0; f < kTetFaceCount; ++f)
    if (state.boundary_points_on_face(f) > 2) return CutDefect::face_crossed_twice;
  for (int f = 0; f < kTetFaceCount; ++f)
    if (state.boundary_points_on_face(f) % 2 != 0) return CutDefect::face_count_odd;
  if (state.tool_inside && front == 0) return CutDefect::tool_without_front;
  if (!state.tool_inside && front == 2 && state.cut_edges == 0) return CutDefect::frozen_notch;
  if (!boundary_is_one_loop(state)) return CutDefect::disconnected;
  return CutDefect::none;
}

CutPhase phase_of(const CutState& state) {
  const CutDefect defect = find_defect(state);
  if (defect != CutDefect::none)
    throw std::invalid_argument("phase_of: state " + to_string(state) + " is invalid (" +
                                std::string(to_string(defect)) + ")");
  if (state.front_point_count() == 0) return state.cut_edges == 0 ? CutPhase::start : CutPhase::complete;
  return state.tool_inside ? CutPhase::cutting : CutPhase::partial;
}

CutState permuted(const CutState& state, const TetPermutation& permutation) {
  CutState mapped;
  mapped.cut_edges = permutation.edge_mask(state.cut_edges);
  for (int f = 0; f < kTetFaceCount; ++f)
    mapped.front_points[static_cast<std::size_t>(permutation.face(f))] =
        state.front_points[static_cast<std::size_t>(f)];
  mapped.tool_inside = state.tool_inside;
  return mapped;
}

std::string to_string(const CutState& state) {
  if (state.cut_edges == 0 && state.front_point_count() == 0 && !state.tool_inside) return "uncut";
  std::string text = "E{";
  bool first = true;
  for (int e = 0; e < kTetEdgeCount; ++e)
    if (state.cut_edges >> e & 1u) {
      text += (first ? "e" : ",e") + std::to_string(e);
      first = false;
    }
  text += "} F{";
  first = true;
  for (int f = 0; f < kTetFaceCount; ++f)
    for (int k = 0; k < state.front_points[static_cast<std::size_t>(f)]; ++k) {
      text += (first ? "f" : ",f") + std::to_string(f);
      first = false;
    }
  text += "}";
  if (state.tool_inside) text += " tool-inside";
  return text;
}

}  // namespace softcut::cutting
