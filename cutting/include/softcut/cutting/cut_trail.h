#pragma once
// The crack front a cut leaves behind its blade (cutting/README.md, "The blade tip").
//
// A step's swept strip is bounded by the blade's two poses and the paths of its two ends. The
// second pose is the cutting edge, the crack front while the blade stands in the tissue. The
// rest of that boundary is front too wherever it runs inside the tissue: the path of the end of a
// blade shorter than the tissue (its tip) is the bottom of the cut, and the first pose of a cut
// that starts inside the tissue is its back. Unlike the cutting edge these stay where the blade
// drew them while it moves on, so each face they pierce is remembered, as barycentric weights on
// the face (a material point: it moves with the tissue), until the blade is withdrawn. Outside
// the tissue they pierce no face and change nothing.

#include <array>
#include <map>

#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

struct TrailCrossing {
  std::array<double, 3> weights{};  // on the face key's nodes, of the first piercing
  int count = 0;                    // piercings: 2 where the path crossed back (a notch)
};

struct CutTrail {
  std::map<fem::FaceKey, TrailCrossing> faces;
  bool started = false;  // the blade has moved since the cut began: its first pose is behind it

  // A step was taken: the faces its end paths (and first pose) pierced join the trail.
  void add(const std::map<fem::FaceKey, TrailCrossing>& crossings, bool moved) {
    for (const auto& [face, crossing] : crossings) {
      auto [it, inserted] = faces.emplace(face, crossing);
      if (!inserted) it->second.count += crossing.count;
    }
    started = started || moved;
  }
  // The blade was withdrawn: the next step starts a new cut.
  void reset() {
    faces.clear();
    started = false;
  }
};

}  // namespace softcut::cutting
