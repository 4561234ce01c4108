#include "softcut/cutting/cutter_variant.h"

#include <array>
#include <stdexcept>
#include <utility>

namespace softcut::cutting {
namespace {

constexpr std::array<std::pair<CutterVariant, std::string_view>, 6> kNames{{
    {CutterVariant::progressive_ss, "progressive-ss"},
    {CutterVariant::progressive_ss_shortcut, "progressive-ss-shortcut"},
    {CutterVariant::hybrid, "hybrid"},
    {CutterVariant::mes, "mes"},
    {CutterVariant::element_deletion, "element-deletion"},
    {CutterVariant::nearest_node, "nearest-node"},
}};

}  // namespace

CutterVariant parse_cutter_variant(std::string_view name) {
  for (const auto& [variant, text] : kNames)
    if (text == name) return variant;
  std::string known;
  for (const auto& [variant, text] : kNames) known += (known.empty() ? "" : ", ") + std::string(text);
  throw std::invalid_argument("cutter variant '" + std::string(name) + "' is unknown; known: " + known);
}

std::string_view to_string(CutterVariant variant) {
  for (const auto& [v, text] : kNames)
    if (v == variant) return text;
  throw std::invalid_argument("to_string: bad CutterVariant");
}

std::vector<CutterVariant> all_cutter_variants() {
  std::vector<CutterVariant> variants;
  for (const auto& [variant, text] : kNames) variants.push_back(variant);
  return variants;
}

FaceRule Cutter::default_face_rule(CutterVariant variant) {
  const bool progressive = variant == CutterVariant::progressive_ss ||
                           variant == CutterVariant::progressive_ss_shortcut || variant == CutterVariant::hybrid;
  return progressive ? FaceRule::chord_midpoint : FaceRule::quad_diagonal;
}

Cutter::Cutter(CutterVariant variant, fem::TetMesh& mesh,
               std::span<const fem::Vec3> current_positions, double snap_threshold,
               std::optional<FaceRule> faces)
    : variant_(variant) {
  if (snap_threshold != 0.0 && !snaps(variant))
    throw std::invalid_argument("cutter variant '" + std::string(to_string(variant)) +
                                "' has no snapping (built for mes, hybrid and the progressive variants); "
                                "snap threshold must be 0");
  const FaceRule face_rule = faces.value_or(default_face_rule(variant));
  if (face_rule == FaceRule::chord_midpoint && default_face_rule(variant) != face_rule)
    throw std::invalid_argument("cutter variant '" + std::string(to_string(variant)) +
                                "' has no symmetric subdivision (face rule chord-midpoint is built for "
                                "progressive-ss, progressive-ss-shortcut and hybrid); use quad-diagonal");
  switch (variant) {
    case CutterVariant::progressive_ss:
    case CutterVariant::progressive_ss_shortcut: {
      const ShortcutMode shortcuts =
          variant == CutterVariant::progressive_ss ? ShortcutMode::off : ShortcutMode::on;
      if (snap_threshold > 0.0)  // snapping is built on the non-progressive machinery
        cutter_ = std::make_unique<NonProgressiveCutter>(mesh, current_positions, snap_threshold,
                                                         HullCutting::everywhere, shortcuts, face_rule);
      else
        cutter_ = std::make_unique<ProgressiveCutter>(mesh, shortcuts, current_positions,
                                                      CoreFronts::follow, face_rule);
      return;
    }
    case CutterVariant::hybrid:
      cutter_ = std::make_unique<NonProgressiveCutter>(mesh, current_positions, snap_threshold,
                                                       HullCutting::progressive, ShortcutMode::on, face_rule);
      return;
    case CutterVariant::mes:
      cutter_ = std::make_unique<NonProgressiveCutter>(mesh, current_positions, snap_threshold);
      return;
    case CutterVariant::element_deletion:
      cutter_ = std::make_unique<ElementDeletionCutter>(mesh, current_positions);
      return;
    case CutterVariant::nearest_node:
      cutter_ = std::make_unique<NearestNodeCutter>(mesh, current_positions);
      return;
  }
  throw std::invalid_argument("Cutter: bad CutterVariant");
}

CutStepReport Cutter::step(const BladePose& from, const BladePose& to,
                           std::span<const fem::Vec3> current_positions) {
  return std::visit([&](auto& cutter) { return cutter->step(from, to, current_positions); },
                    cutter_);
}

CutStepReport Cutter::withdraw() {
  return std::visit([](auto& cutter) { return cutter->withdraw(); }, cutter_);
}

std::vector<IncisionPoint> Cutter::open_incision() const {
  if (const auto* progressive = std::get_if<std::unique_ptr<ProgressiveCutter>>(&cutter_))
    return (*progressive)->open_incision();
  if (const auto* non_progressive = std::get_if<std::unique_ptr<NonProgressiveCutter>>(&cutter_))
    return (*non_progressive)->open_incision();
  return {};
}

std::vector<EdgeCrossing> Cutter::crossings() const {
  if (const auto* progressive = std::get_if<std::unique_ptr<ProgressiveCutter>>(&cutter_))
    return (*progressive)->crossings();
  if (const auto* non_progressive = std::get_if<std::unique_ptr<NonProgressiveCutter>>(&cutter_))
    return (*non_progressive)->crossings();
  return {};
}

std::vector<fem::TetId> Cutter::temporary_tets() const {
  if (const auto* progressive = std::get_if<std::unique_ptr<ProgressiveCutter>>(&cutter_))
    return (*progressive)->temporary_tets();
  if (const auto* non_progressive = std::get_if<std::unique_ptr<NonProgressiveCutter>>(&cutter_))
    return (*non_progressive)->temporary_tets();
  return {};
}

const CutterCounters& Cutter::totals() const {
  return std::visit([](const auto& cutter) -> const CutterCounters& { return cutter->totals(); },
                    cutter_);
}

}  // namespace softcut::cutting
