#pragma once
// The blade and the surface it sweeps in one step (Zhang et al. 2009 §2.3): the cutting edge is
// a polyline (one segment for a straight scalpel, linked segments for a curved one), posed by
// the caller at every step; its sweep between two poses is a strip of triangles.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <vector>

namespace softcut::cutting {

using Vec3 = Eigen::Vector3d;

// One pose of the cutting edge: its polyline vertices, at least two, all finite.
struct BladePose {
  std::vector<Vec3> points;
};

// The triangles swept by the blade between two poses. Segment i (points i, i+1) sweeps the quad
// from[i], from[i+1], to[i+1], to[i], split along from[i]-to[i+1] into two triangles, listed in
// segment order; every triangle is ordered so that adjacent triangles of the strip traverse
// their shared edge in opposite directions (a consistently oriented strip). A segment that
// turns about the direction of travel sweeps a twisted (bilinear) quad: it is cut along the
// segment into 2, 4, ... 64 equal pieces, each split the same way, until each piece's two
// triangles fold from the bilinear surface by at most 1/64 of the step's travel; a planar quad
// stays whole (blade.cpp, twist_subdivisions).
struct SweptSurface {
  std::vector<std::array<Vec3, 3>> triangles;
  // The cutting edge at the end of the step (the segments of the second pose, in the pieces of
  // the strip): where it stands inside a tet, it is the crack front and crosses the tet's faces
  // at front points.
  std::vector<std::array<Vec3, 2>> front;
  // The rest of the strip's boundary: the first pose's segments (in the same pieces, a cut's
  // first step starts there) and the paths of the blade's two ends (first point, last point),
  // each from the first pose to the second. Where they run inside the tissue they are crack
  // front too: a blade shorter than the tissue leaves its tip's path as the bottom of its cut
  // (cut_trail.h).
  std::vector<std::array<Vec3, 2>> start;
  std::array<std::array<Vec3, 2>, 2> end_paths{};
  bool moved = false;  // some point of the blade moved (a pause sweeps nothing)
  Eigen::AlignedBox3d bounds;  // of all triangles
};

// Throws std::invalid_argument (naming the pose and point) if a pose has fewer than two points,
// the two poses differ in point count, or a coordinate is not finite.
SweptSurface sweep(const BladePose& from, const BladePose& to);

// The direction the blade cuts in, learnt from its motion. A scalpel cuts edge first: a step that
// takes the blade back along its cut (every point that moves goes back within 45 degrees of
// straight against its motion in the last forward step) is a retraction. Its back cuts nothing:
// the cutters sweep nothing for it and the crack keeps its furthest extent. While the blade stays
// behind the pose it retracted from (no point beyond it along the cutting direction), its steps
// sweep nothing either; the step that takes it beyond sweeps from that pose, so the strip never
// lies over the cut already made (where it would run along the crack's own faces).
class CuttingDirection {
 public:
  // The pose the step from -> to sweeps from: `from` for a forward step (whose motion then
  // becomes the cutting direction, if it moved), the pose the blade retracted from for the step
  // that takes it beyond that pose again, nothing for a retraction or a step still behind it.
  // A `from` that differs from the last step's `to` by rounding only (every point within 1e-9
  // of the pose's size: the same pose computed twice, e.g. y0 + h against y0 + (k + 1) h) is
  // taken as that `to`, so consecutive strips share their edge exactly and the paths of the
  // blade's ends join (cut_trail.h: a gap of an ulp can let a path pass a face unseen).
  // Poses of different point counts are swept as they are (sweep() rejects them).
  std::optional<BladePose> sweep_start(const BladePose& from, const BladePose& to);
  // A withdrawn blade starts a new cut: no direction yet.
  void reset() {
    last_motion_.clear();
    resume_from_.reset();
    last_to_.reset();
  }

 private:
  std::optional<BladePose> sweep_start_from(const BladePose& from, const BladePose& to);

  std::vector<Vec3> last_motion_;       // per blade point, its motion in the last forward step
  std::optional<BladePose> resume_from_;  // the pose the blade retracted from
  std::optional<BladePose> last_to_;      // where the last step left the blade
};

}  // namespace softcut::cutting
