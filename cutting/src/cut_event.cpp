#include "softcut/cutting/cut_event.h"

#include <stdexcept>

namespace softcut::cutting {
namespace {

bool is_start(const CutState& state) {
  return state.cut_edges == 0 && state.front_point_count() == 0 && !state.tool_inside;
}

bool is_cutting(const CutState& state) { return state.tool_inside && state.front_point_count() == 2; }

std::optional<CutState> if_valid(const CutState& state) {
  if (!is_valid(state)) return std::nullopt;
  return state;
}

void check_range(int value, int count, const char* what, const char* where) {
  if (value < 0 || value >= count)
    throw std::invalid_argument(std::string(where) + ": " + what + " " + std::to_string(value) +
                                " is out of range");
}

}  // namespace

CutEvent CutEvent::enter_face(int local_face) {
  check_range(local_face, kTetFaceCount, "local face", "CutEvent::enter_face");
  return {CutEventKind::enter_face, -1, local_face};
}

CutEvent CutEvent::enter_edge(int local_edge) {
  check_range(local_edge, kTetEdgeCount, "local edge", "CutEvent::enter_edge");
  return {CutEventKind::enter_edge, local_edge, -1};
}

CutEvent CutEvent::cross_edge(int local_edge, int from_face) {
  check_range(local_edge, kTetEdgeCount, "local edge", "CutEvent::cross_edge");
  const auto faces = faces_of_edge(local_edge);
  if (from_face != faces[0] && from_face != faces[1])
    throw std::invalid_argument("CutEvent::cross_edge: face " + std::to_string(from_face) +
                                " does not hold edge " + std::to_string(local_edge));
  return {CutEventKind::cross_edge, local_edge, from_face};
}

CutEvent CutEvent::exit_edge(int local_edge) {
  check_range(local_edge, kTetEdgeCount, "local edge", "CutEvent::exit_edge");
  return {CutEventKind::exit_edge, local_edge, -1};
}

CutEvent CutEvent::withdraw() { return {CutEventKind::withdraw, -1, -1}; }

std::optional<CutState> apply_event(const CutState& state, const CutEvent& event) {
  if (const CutDefect defect = find_defect(state); defect != CutDefect::none)
    throw std::invalid_argument("apply_event: state " + to_string(state) + " is invalid (" +
                                std::string(to_string(defect)) + ")");
  switch (event.kind) {
    case CutEventKind::enter_face: {
      if (!is_start(state)) return std::nullopt;
      CutState next;
      next.front_points[static_cast<std::size_t>(event.face)] = 2;
      next.tool_inside = true;
      return if_valid(next);
    }
    case CutEventKind::enter_edge: {
      if (!is_start(state)) return std::nullopt;
      CutState next;
      next.cut_edges = static_cast<std::uint8_t>(1u << event.edge);
      for (int f : faces_of_edge(event.edge)) next.front_points[static_cast<std::size_t>(f)] = 1;
      next.tool_inside = true;
      return if_valid(next);
    }
    case CutEventKind::cross_edge: {
      if (!is_cutting(state) || state.edge_is_cut(event.edge)) return std::nullopt;
      if (state.front_points[static_cast<std::size_t>(event.face)] == 0) return std::nullopt;
      const auto faces = faces_of_edge(event.edge);
      const int to_face = faces[0] == event.face ? faces[1] : faces[0];
      CutState next = state;
      next.cut_edges = static_cast<std::uint8_t>(next.cut_edges | 1u << event.edge);
      --next.front_points[static_cast<std::size_t>(event.face)];
      ++next.front_points[static_cast<std::size_t>(to_face)];
      return if_valid(next);
    }
    case CutEventKind::exit_edge: {
      if (!is_cutting(state) || state.edge_is_cut(event.edge)) return std::nullopt;
      const auto faces = faces_of_edge(event.edge);
      if (state.front_points[static_cast<std::size_t>(faces[0])] != 1 ||
          state.front_points[static_cast<std::size_t>(faces[1])] != 1)
        return std::nullopt;
      CutState next;
      next.cut_edges = static_cast<std::uint8_t>(state.cut_edges | 1u << event.edge);
      return if_valid(next);
    }
    case CutEventKind::withdraw: {
      if (!is_cutting(state)) return std::nullopt;
      if (state.cut_edges == 0) return CutState{};
      CutState next = state;
      next.tool_inside = false;
      return if_valid(next);
    }
  }
  return std::nullopt;
}

const std::vector<CutEvent>& all_cut_events() {
  static const std::vector<CutEvent> events = [] {
    std::vector<CutEvent> list;
    for (int f = 0; f < kTetFaceCount; ++f) list.push_back(CutEvent::enter_face(f));
    for (int e = 0; e < kTetEdgeCount; ++e) list.push_back(CutEvent::enter_edge(e));
    for (int e = 0; e < kTetEdgeCount; ++e)
      for (int f : faces_of_edge(e)) list.push_back(CutEvent::cross_edge(e, f));
    for (int e = 0; e < kTetEdgeCount; ++e) list.push_back(CutEvent::exit_edge(e));
    list.push_back(CutEvent::withdraw());
    return list;
  }();
  return events;
}

CutEvent permuted(const CutEvent& event, const TetPermutation& permutation) {
  CutEvent mapped = event;
  if (event.edge >= 0) mapped.edge = permutation.edge(event.edge);
  if (event.face >= 0) mapped.face = permutation.face(event.face);
  return mapped;
}

std::string to_string(CutEventKind kind) {
  switch (kind) {
    case CutEventKind::enter_face: return "enter_face";
    case CutEventKind::enter_edge: return "enter_edge";
    case CutEventKind::cross_edge: return "cross_edge";
    case CutEventKind::exit_edge: return "exit_edge";
    case CutEventKind::withdraw: return "withdraw";
  }
  return "unknown";
}

std::string to_string(const CutEvent& event) {
  switch (event.kind) {
    case CutEventKind::enter_face: return "enter f" + std::to_string(event.face);
    case CutEventKind::enter_edge: return "enter e" + std::to_string(event.edge);
    case CutEventKind::cross_edge:
      return "cross e" + std::to_string(event.edge) + " from f" + std::to_string(event.face);
    case CutEventKind::exit_edge: return "exit e" + std::to_string(event.edge);
    case CutEventKind::withdraw: return "withdraw";
  }
  return "unknown";
}

}  // namespace softcut::cutting
