#pragma once
// The cutter variants of the issue by name, over one machinery, so a scene or the CLI can pick
// one from a string: every variant is stepped the same way (step(from, to, current_positions),
// withdraw()) and reports the same CutStepReport.
//
//   progressive-ss           ProgressiveCutter, shortcuts off
//   progressive-ss-shortcut  ProgressiveCutter, shortcuts on
//   hybrid                   NonProgressiveCutter with HullCutting::progressive: the paper's
//                            hybrid, the hull progressive (symmetric SS), the core
//                            non-progressive (README "Hybrid"); snapping in the core
//   mes                      NonProgressiveCutter: every tet cut once with its MES pattern after
//                            the blade has left it (README "Non-progressive")
//   element-deletion         ElementDeletionCutter (the baseline)
//   nearest-node             NearestNodeCutter (the baseline separating along existing faces)

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "softcut/cutting/element_deletion.h"
#include "softcut/cutting/nearest_node_cutter.h"
#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"

namespace softcut::cutting {

enum class CutterVariant {
  progressive_ss,
  progressive_ss_shortcut,
  hybrid,
  mes,
  element_deletion,
  nearest_node
};

// Throws std::invalid_argument naming the known variants for an unknown name.
CutterVariant parse_cutter_variant(std::string_view name);
std::string_view to_string(CutterVariant variant);
std::vector<CutterVariant> all_cutter_variants();

class Cutter {
 public:
  // The mesh must outlive the cutter and be edited only through it. `snap_threshold` (a fraction
  // of the edge length, 0 = off) is built for mes, hybrid and the progressive variants (these
  // then run on NonProgressiveCutter with every tet progressive, HullCutting::everywhere; at 0
  // they run on ProgressiveCutter): std::invalid_argument for a baseline with a threshold > 0, or
  // a threshold outside [0, 0.5).
  //
  // `faces` chooses the patterns (subdivision_pattern.h, FaceRule): chord_midpoint is the paper's
  // symmetric subdivision, built for the progressive variants and the hybrid's hull (with or
  // without snapping), and their default; quad_diagonal the minimal patterns, every other
  // variant's only rule. std::invalid_argument for chord_midpoint elsewhere.
  Cutter(CutterVariant variant, fem::TetMesh& mesh,
         std::span<const fem::Vec3> current_positions = {}, double snap_threshold = 0.0,
         std::optional<FaceRule> faces = std::nullopt);

  // The face rule a variant uses when none is asked for.
  static FaceRule default_face_rule(CutterVariant variant);

  // Whether `variant` supports snapping.
  static bool snaps(CutterVariant variant) {
    return variant == CutterVariant::mes || variant == CutterVariant::hybrid ||
           variant == CutterVariant::progressive_ss || variant == CutterVariant::progressive_ss_shortcut;
  }

  CutStepReport step(const BladePose& from, const BladePose& to,
                     std::span<const fem::Vec3> current_positions = {});
  CutStepReport withdraw();
  const CutterCounters& totals() const;
  CutterVariant variant() const { return variant_; }
  // The open incision (incision.h); empty for element deletion, which opens by removing tets.
  std::vector<IncisionPoint> open_incision() const;
  // The edges the blade has crossed (empty for the baselines).
  std::vector<EdgeCrossing> crossings() const;
  // Live sub-tets under temporary subdivision (empty for the baselines).
  std::vector<fem::TetId> temporary_tets() const;

 private:
  CutterVariant variant_;
  // unique_ptr: the cutters hold a reference to the mesh and are not movable.
  std::variant<std::unique_ptr<ProgressiveCutter>, std::unique_ptr<NonProgressiveCutter>,
               std::unique_ptr<ElementDeletionCutter>, std::unique_ptr<NearestNodeCutter>>
      cutter_;
};

}  // namespace softcut::cutting
