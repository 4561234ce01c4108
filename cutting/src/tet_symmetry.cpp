#include "softcut/cutting/tet_symmetry.h"

#include <algorithm>
#include <stdexcept>

#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {
namespace {

void check_vertex(int v, const char* where) {
  if (v < 0 || v >= kTetVertexCount)
    throw std::invalid_argument(std::string(where) + ": local vertex " + std::to_string(v) +
                                " is not in 0..3");
}

void check_edge(int e, const char* where) {
  if (e < 0 || e >= kTetEdgeCount)
    throw std::invalid_argument(std::string(where) + ": local edge " + std::to_string(e) +
                                " is not in 0..5");
}

void check_face(int f, const char* where) {
  if (f < 0 || f >= kTetFaceCount)
    throw std::invalid_argument(std::string(where) + ": local face " + std::to_string(f) +
                                " is not in 0..3");
}

// kEdgeIndex[a][b]: local edge joining a and b, -1 on the diagonal.
constexpr std::array<std::array<int, 4>, 4> make_edge_index() {
  std::array<std::array<int, 4>, 4> index{};
  for (auto& row : index) row.fill(-1);
  for (int e = 0; e < kTetEdgeCount; ++e) {
    const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
    index[static_cast<std::size_t>(ends[0])][static_cast<std::size_t>(ends[1])] = e;
    index[static_cast<std::size_t>(ends[1])][static_cast<std::size_t>(ends[0])] = e;
  }
  return index;
}
constexpr auto kEdgeIndex = make_edge_index();

std::string image_text(const std::array<int, 4>& image) {
  std::string text = "[";
  for (std::size_t v = 0; v < image.size(); ++v) {
    if (v > 0) text += ' ';
    text += std::to_string(image[v]);
  }
  text += ']';
  return text;
}

}  // namespace

int local_edge_between(int a, int b) {
  check_vertex(a, "local_edge_between");
  check_vertex(b, "local_edge_between");
  if (a == b)
    throw std::invalid_argument("local_edge_between: both ends are vertex " + std::to_string(a));
  return kEdgeIndex[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
}

std::array<int, 2> faces_of_edge(int local_edge) {
  check_edge(local_edge, "faces_of_edge");
  const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(local_edge)];
  std::array<int, 2> faces{};
  int count = 0;
  for (int v = 0; v < kTetVertexCount; ++v)
    if (v != ends[0] && v != ends[1]) faces[static_cast<std::size_t>(count++)] = v;
  return faces;
}

std::array<int, 3> edges_of_face(int local_face) {
  check_face(local_face, "edges_of_face");
  std::array<int, 3> edges{};
  int count = 0;
  for (int e = 0; e < kTetEdgeCount; ++e) {
    const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
    if (ends[0] != local_face && ends[1] != local_face) edges[static_cast<std::size_t>(count++)] = e;
  }
  return edges;
}

int edge_between_faces(int f, int g) {
  check_face(f, "edge_between_faces");
  check_face(g, "edge_between_faces");
  if (f == g)
    throw std::invalid_argument("edge_between_faces: both faces are face " + std::to_string(f));
  int ends[2];
  int count = 0;
  for (int v = 0; v < kTetVertexCount; ++v)
    if (v != f && v != g) ends[count++] = v;
  return local_edge_between(ends[0], ends[1]);
}

TetPermutation::TetPermutation() : image_{0, 1, 2, 3} {}

TetPermutation::TetPermutation(const std::array<int, 4>& image) : image_(image) {
  std::array<int, 4> sorted = image;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != std::array<int, 4>{0, 1, 2, 3})
    throw std::invalid_argument("TetPermutation: " + image_text(image) +
                                " is not a permutation of 0..3");
}

int TetPermutation::vertex(int v) const {
  check_vertex(v, "TetPermutation::vertex");
  return image_[static_cast<std::size_t>(v)];
}

int TetPermutation::edge(int local_edge) const {
  check_edge(local_edge, "TetPermutation::edge");
  const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(local_edge)];
  return kEdgeIndex[static_cast<std::size_t>(image_[static_cast<std::size_t>(ends[0])])]
                   [static_cast<std::size_t>(image_[static_cast<std::size_t>(ends[1])])];
}

int TetPermutation::face(int local_face) const {
  check_face(local_face, "TetPermutation::face");
  return image_[static_cast<std::size_t>(local_face)];
}

std::uint8_t TetPermutation::edge_mask(std::uint8_t mask) const {
  std::uint8_t mapped = 0;
  for (int e = 0; e < kTetEdgeCount; ++e)
    if (mask >> e & 1u) mapped = static_cast<std::uint8_t>(mapped | 1u << edge(e));
  return mapped;
}

bool TetPermutation::is_mirror() const {
  int inversions = 0;
  for (int i = 0; i < kTetVertexCount; ++i)
    for (int j = i + 1; j < kTetVertexCount; ++j)
      if (image_[static_cast<std::size_t>(i)] > image_[static_cast<std::size_t>(j)]) ++inversions;
  return inversions % 2 == 1;
}

TetPermutation TetPermutation::inverse() const {
  std::array<int, 4> inverted{};
  for (int v = 0; v < kTetVertexCount; ++v)
    inverted[static_cast<std::size_t>(image_[static_cast<std::size_t>(v)])] = v;
  return TetPermutation(inverted);
}

TetPermutation TetPermutation::then(const TetPermutation& next) const {
  std::array<int, 4> composed{};
  for (int v = 0; v < kTetVertexCount; ++v)
    composed[static_cast<std::size_t>(v)] = next.vertex(image_[static_cast<std::size_t>(v)]);
  return TetPermutation(composed);
}

std::string TetPermutation::to_string() const { return image_text(image_); }

const std::array<TetPermutation, kTetSymmetryCount>& tet_symmetries() {
  static const std::array<TetPermutation, kTetSymmetryCount> all = [] {
    std::array<TetPermutation, kTetSymmetryCount> perms;
    std::array<int, 4> image{0, 1, 2, 3};
    std::size_t i = 0;
    do {
      perms[i++] = TetPermutation(image);
    } while (std::next_permutation(image.begin(), image.end()));
    return perms;
  }();
  return all;
}

}  // namespace softcut::cutting
