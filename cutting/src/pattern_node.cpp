#include "softcut/cutting/pattern_node.h"

#include <algorithm>
#include <stdexcept>

namespace softcut::cutting {
namespace {

void check_local(int value, int count, const char* what, const char* where) {
  if (value < 0 || value >= count)
    throw std::invalid_argument(std::string(where) + ": local " + what + " " +
                                std::to_string(value) + " is out of range");
}

}  // namespace

PatternNode PatternNode::vertex(int local_vertex) {
  check_local(local_vertex, kTetVertexCount, "vertex", "PatternNode::vertex");
  return {PatternNodeKind::vertex, local_vertex, -1};
}

PatternNode PatternNode::edge_point(int side, int other) {
  check_local(side, kTetVertexCount, "vertex", "PatternNode::edge_point");
  check_local(other, kTetVertexCount, "vertex", "PatternNode::edge_point");
  if (side == other)
    throw std::invalid_argument("PatternNode::edge_point: both ends are vertex " +
                                std::to_string(side));
  return {PatternNodeKind::edge_point, side, other};
}

PatternNode PatternNode::face_point(int local_face) {
  check_local(local_face, kTetFaceCount, "face", "PatternNode::face_point");
  return {PatternNodeKind::face_point, local_face, -1};
}

PatternNode PatternNode::face_midpoint(int local_face, int side) {
  check_local(local_face, kTetFaceCount, "face", "PatternNode::face_midpoint");
  check_local(side, kTetVertexCount, "vertex", "PatternNode::face_midpoint");
  if (side == local_face)  // local face f is the one opposite local vertex f
    throw std::invalid_argument("PatternNode::face_midpoint: vertex " + std::to_string(side) +
                                " is not on face " + std::to_string(local_face));
  return {PatternNodeKind::face_midpoint, local_face, side};
}

PatternNode PatternNode::centre(int side) {
  if (side != -1) check_local(side, kTetVertexCount, "vertex", "PatternNode::centre");
  return {PatternNodeKind::centre, side, -1};
}

int PatternNode::edge() const {
  if (kind != PatternNodeKind::edge_point)
    throw std::logic_error("PatternNode::edge: " + to_string(*this) + " is not an edge point");
  return local_edge_between(a, b);
}

PatternNode permuted(const PatternNode& node, const TetPermutation& permutation) {
  switch (node.kind) {
    case PatternNodeKind::vertex:
      return PatternNode::vertex(permutation.vertex(node.a));
    case PatternNodeKind::edge_point:
      return PatternNode::edge_point(permutation.vertex(node.a), permutation.vertex(node.b));
    case PatternNodeKind::face_point:
      return PatternNode::face_point(permutation.face(node.a));
    case PatternNodeKind::face_midpoint:
      return PatternNode::face_midpoint(permutation.face(node.a), permutation.vertex(node.b));
    case PatternNodeKind::centre:
      return PatternNode::centre(node.a < 0 ? -1 : permutation.vertex(node.a));
  }
  throw std::logic_error("permuted: unknown pattern node kind");
}

std::string to_string(const PatternNode& node) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "x" + std::string.
  const char prefix = node.kind == PatternNodeKind::vertex          ? 'v'
                      : node.kind == PatternNodeKind::edge_point    ? 'x'
                      : node.kind == PatternNodeKind::face_point    ? 'f'
                      : node.kind == PatternNodeKind::face_midpoint ? 'm'
                                                                    : 'c';
  std::string text(1, prefix);
  if (node.kind == PatternNodeKind::centre) {
    if (node.a >= 0) text += std::to_string(node.a);
    return text;
  }
  text += std::to_string(node.a);
  if (node.kind == PatternNodeKind::edge_point || node.kind == PatternNodeKind::face_midpoint) {
    text += '/';
    text += std::to_string(node.b);
  }
  return text;
}

MeshPatternNode mesh_node(const PatternNode& node, const fem::TetNodes& tet) {
  MeshPatternNode global;
  global.kind = node.kind;
  switch (node.kind) {
    case PatternNodeKind::vertex:
      global.vertex = tet[static_cast<std::size_t>(node.a)];
      break;
    case PatternNodeKind::edge_point:
      global.vertex = tet[static_cast<std::size_t>(node.a)];
      global.edge = fem::make_edge_key(tet[static_cast<std::size_t>(node.a)],
                                       tet[static_cast<std::size_t>(node.b)]);
      break;
    case PatternNodeKind::face_point:
      global.face = fem::face_key_of(tet, node.a);
      break;
    case PatternNodeKind::face_midpoint:
      global.face = fem::face_key_of(tet, node.a);
      global.vertex = tet[static_cast<std::size_t>(node.b)];
      break;
    case PatternNodeKind::centre:
      global.tet = tet;
      std::sort(global.tet.begin(), global.tet.end());
      if (node.a >= 0) global.vertex = tet[static_cast<std::size_t>(node.a)];
      break;
  }
  return global;
}

}  // namespace softcut::cutting
