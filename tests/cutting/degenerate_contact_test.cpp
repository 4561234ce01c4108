// Blades that meet the mesh exactly: through layers of vertices, with the cutting edge lying on
// mesh edges, within planes of faces, grazing the boundary. The symbolic perturbation
// (symbolic_perturbation.h) decides every such contact, so every variant cuts them like a blade
// infinitesimally beside them: no step is refused, the mesh stays valid after every step, a
// through-cut separates it in two, and without snapping the volume is kept.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "cut_checks.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;

// The unit box in 4^3 cubes: its vertices sit at multiples of 0.25, and every blade below moves
// in steps of 0.125, so its cutting edge lies exactly on rows of vertices (and edges) every
// other step.
constexpr int kCells = 4;
constexpr int kSteps = 12;

struct LatticeBlade {
  std::string name;
  std::function<BladePose(int)> pose;  // after k of the steps
  int steps = kSteps;
  int expected_components = 2;  // after the whole sweep; 0 = not checked
  bool cuts_nothing = false;     // the perturbation moves the tissue off the blade entirely
};

std::vector<LatticeBlade> lattice_blades() {
  auto s = [](int k) { return -0.25 + 0.125 * k; };  // -0.25 .. 1.25: from outside to outside
  std::vector<LatticeBlade> blades;
  // The plane x = 0.5 holds a layer of 25 vertices and the faces between them; the edge, along z,
  // lies on the vertical mesh edges x = 0.5, y = j / 4 whenever s(k) is a multiple of 0.25.
  blades.push_back({"vertex layer, edge on mesh edges",
                    [=](int k) { return BladePose{{Vec3(0.5, s(k), -0.5), Vec3(0.5, s(k), 1.5)}}; }});
  // The plane x = y through the box's diagonal vertices, swept along (1, 1, 0).
  blades.push_back({"diagonal plane x = y",
                    [=](int k) { return BladePose{{Vec3(s(k), s(k), -0.5), Vec3(s(k), s(k), 1.5)}}; }});
  // The plane z = 0.25 + 0.5 x, through the vertex rows x = 0, 0.5, 1; the edge along y.
  blades.push_back({"tilted plane through vertex rows",
                    [=](int k) {
                      const double z = 0.25 + 0.5 * s(k);
                      return BladePose{{Vec3(s(k), -0.5, z), Vec3(s(k), 1.5, z)}};
                    }});
  // The first blade stopping with its edge on the mesh edges at y = 0.5, pausing there for two
  // steps (the same pose again), then withdrawn: a partial cut, one piece.
  blades.push_back({"vertex layer, stops on mesh edges and pauses",
                    [=](int k) {
                      const double y = s(std::min(k, 6));
                      return BladePose{{Vec3(0.5, y, -0.5), Vec3(0.5, y, 1.5)}};
                    },
                    8, 1});
  // Grazing the boundary faces x = 0 and x = 1: the perturbation moves the nodes on the blade's
  // plane to +x, into the box at x = 0 (nothing is cut) but out of it at x = 1, where the cut
  // runs through the boundary layer of tets 1e-6 of their edges from the face and peels off a
  // skin of slivers as a second piece (cutting/README.md, "Contacts"). Validity is asserted for
  // both, the empty cut at x = 0.
  for (const double x : {0.0, 1.0})
    blades.push_back({"grazing the boundary face x = " + std::to_string(x),
                      [=](int k) { return BladePose{{Vec3(x, s(k), -0.5), Vec3(x, s(k), 1.5)}}; },
                      kSteps, 0, x == 0.0});
  return blades;
}

// validate() clean (for element deletion, but for the non-manifold boundary it may leave:
// element_deletion.h), every tet positive, and the volume kept when asked.
void expect_valid_after(const fem::TetMesh& mesh, CutterVariant variant, double volume,
                        bool volume_kept, const std::string& context) {
  auto violations = mesh.validate();
  if (variant == CutterVariant::element_deletion) std::erase_if(violations, is_acceptable_after_deletion);
  ASSERT_TRUE(violations.empty()) << context << ": " << violations.size()
                                  << " violations, first: " << violations.front().message;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    ASSERT_GT(mesh.signed_volume(t), 0.0) << context << " tet " << t;
  });
  // The sub-tets tile their tets up to rounding (~1e-15 relative here), as in cut_checks.h.
  if (volume_kept) {
    ASSERT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
  }
}

TEST(DegenerateContact, EveryVariantCutsLatticeAlignedBladesWithoutRefusal) {
  int cuts = 0;
  for (const LatticeBlade& blade : lattice_blades())
    for (const CutterVariant variant : all_cutter_variants())
      for (const double snap : {0.0, 0.15}) {
        if (snap > 0 && !Cutter::snaps(variant)) continue;
        const std::string context =
            blade.name + ", " + std::string(to_string(variant)) + ", snap " + std::to_string(snap);
        fem::TetMesh mesh = box_mesh(kCells);
        const double volume = mesh.total_volume();
        Cutter cutter(variant, mesh, {}, snap);
        try {
          for (int k = 0; k < blade.steps; ++k) {
            const CutStepReport report = cutter.step(blade.pose(k), blade.pose(k + 1));
            const std::string at = context + ", step " + std::to_string(k);
            expect_valid_after(mesh, variant, volume, snap == 0 && variant != CutterVariant::element_deletion, at);
            const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
            ASSERT_TRUE(problems.empty()) << at << ": " << problems.front();
          }
          cutter.withdraw();
        } catch (const std::exception& error) {
          ADD_FAILURE() << context << ": refused: " << error.what();
          continue;
        }
        expect_valid_after(mesh, variant, volume, snap == 0 && variant != CutterVariant::element_deletion,
                           context + ", withdrawn");
        cuts += cutter.totals().tets_removed > 0;
        if (blade.cuts_nothing && variant != CutterVariant::element_deletion) {
          EXPECT_EQ(cutter.totals().tets_removed, 0) << context;
        }
        if (blade.expected_components > 0 && variant != CutterVariant::element_deletion) {
          EXPECT_EQ(mesh.connected_components().count, blade.expected_components) << context;
        }
      }
  EXPECT_GT(cuts, 40);  // the blades did cut (6 blades x 10 variant settings, grazing aside)
}

}  // namespace
}  // namespace softcut::cutting
