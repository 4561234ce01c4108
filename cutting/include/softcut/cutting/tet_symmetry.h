#pragma once
// The 24 symmetries of the reference tetrahedron: the symmetric group S4 permuting the local
// vertices 0..3, and how a permutation acts on the local edges e0..e5 and faces f0..f3 of
// fem/mesh_keys.h (edge k joins kLocalEdgeVertices[k]; face f is opposite vertex f).
//
// Even permutations are the 12 rotations; odd ones are mirror images (a rotation composed with a
// reflection). A template sub-tet carried over by an odd permutation has its orientation flipped,
// so it must have two vertices swapped to stay positively oriented.

#include <array>
#include <cstdint>
#include <string>

namespace softcut::cutting {

inline constexpr int kTetVertexCount = 4;
inline constexpr int kTetEdgeCount = 6;
inline constexpr int kTetFaceCount = 4;
inline constexpr int kTetSymmetryCount = 24;

// Local index (0..5) of the edge joining local vertices a and b (a != b, both in 0..3).
int local_edge_between(int a, int b);

// The two faces holding local edge e: the faces opposite the two vertices that are not on e,
// in increasing order.
std::array<int, 2> faces_of_edge(int local_edge);

// The three local edges of face f (those not incident to vertex f), in increasing order.
std::array<int, 3> edges_of_face(int local_face);

// The local edge shared by faces f and g (f != g): it joins the two vertices other than f and g.
int edge_between_faces(int f, int g);

// One symmetry: local vertex v goes to local vertex image()[v].
class TetPermutation {
 public:
  TetPermutation();  // the identity

  // Throws std::invalid_argument unless `image` is a permutation of 0..3.
  explicit TetPermutation(const std::array<int, 4>& image);

  int vertex(int v) const;
  // Edge (a, b) goes to edge (image[a], image[b]).
  int edge(int local_edge) const;
  // The face opposite v goes to the face opposite image[v].
  int face(int local_face) const;
  std::uint8_t edge_mask(std::uint8_t mask) const;

  // True for the 12 odd permutations (mirror images).
  bool is_mirror() const;
  TetPermutation inverse() const;
  // The permutation that applies *this first, then `next`: v -> next(this(v)).
  TetPermutation then(const TetPermutation& next) const;

  const std::array<int, 4>& image() const { return image_; }
  // The image list, e.g. "[1 0 2 3]".
  std::string to_string() const;

  friend bool operator==(const TetPermutation&, const TetPermutation&) = default;

 private:
  std::array<int, 4> image_;
};

// All 24 symmetries in lexicographic order of their image lists; the identity comes first.
const std::array<TetPermutation, kTetSymmetryCount>& tet_symmetries();

}  // namespace softcut::cutting
