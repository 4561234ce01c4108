#include "softcut/cutting/canonical_form.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "softcut/cutting/state_catalog.h"

namespace softcut::cutting {
namespace {

TEST(CanonicalForm, InvariantUnderAllSymmetriesForEveryCatalogState) {
  const StateCatalog catalog;
  for (const LabelledState& labelled : catalog.states()) {
    const CanonicalForm reference = canonicalize(labelled.state);
    EXPECT_EQ(permuted(labelled.state, reference.to_canonical), reference.state);
    EXPECT_EQ(reference.mirrored, reference.to_canonical.is_mirror());
    for (const TetPermutation& p : tet_symmetries()) {
      const CanonicalForm image = canonicalize(permuted(labelled.state, p));
      EXPECT_EQ(image.state, reference.state) << to_string(labelled.state) << " by " << p.to_string();
      EXPECT_EQ(permuted(permuted(labelled.state, p), image.to_canonical), image.state);
    }
  }
}

TEST(CanonicalForm, InvariantForRandomInvalidStatesToo) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> mask(0, 63), count(0, 3), coin(0, 1);
  for (int sample = 0; sample < 500; ++sample) {
    CutState s{static_cast<std::uint8_t>(mask(random)),
               {static_cast<std::uint8_t>(count(random)), static_cast<std::uint8_t>(count(random)),
                static_cast<std::uint8_t>(count(random)), static_cast<std::uint8_t>(count(random))},
               coin(random) == 1};
    const CutState reference = canonicalize(s).state;
    for (const TetPermutation& p : tet_symmetries()) EXPECT_EQ(canonicalize(permuted(s, p)).state, reference);
  }
}

// Orbit sizes and chirality computed here by brute force over the 24 permutations, compared
// with the catalog's classes.
TEST(CanonicalForm, ClassesMatchBruteForceOrbits) {
  const StateCatalog catalog;
  std::map<std::uint16_t, std::set<std::uint16_t>> orbit_of;            // S4 orbit per state
  std::map<std::uint16_t, std::set<std::uint16_t>> rotation_orbit_of;   // A4 orbit per state
  for (const LabelledState& labelled : catalog.states())
    for (const TetPermutation& p : tet_symmetries()) {
      orbit_of[labelled.state.code()].insert(permuted(labelled.state, p).code());
      if (!p.is_mirror()) rotation_orbit_of[labelled.state.code()].insert(permuted(labelled.state, p).code());
    }
  std::set<std::set<std::uint16_t>> orbits;
  for (const auto& [code, orbit] : orbit_of) orbits.insert(orbit);
  ASSERT_EQ(orbits.size(), catalog.classes().size());

  for (const StateClass& c : catalog.classes()) {
    const auto& orbit = orbit_of.at(c.representative.code());
    EXPECT_EQ(static_cast<int>(orbit.size()), c.labelled_state_count) << c.code;
    const bool splits_under_rotations = rotation_orbit_of.at(c.representative.code()).size() < orbit.size();
    EXPECT_EQ(splits_under_rotations, c.chiral) << c.code;
  }
}

TEST(CanonicalForm, FiveEndClassesAndOnlyClassEIsChiral) {
  const StateCatalog catalog;
  std::map<std::string, int> end_class_sizes;
  std::set<std::string> chiral;
  int end_states = 0;
  for (const StateClass& c : catalog.classes()) {
    if (c.chiral) chiral.insert(c.code);
    if (c.phase == CutPhase::complete || c.phase == CutPhase::partial) {
      end_class_sizes[c.code] = c.labelled_state_count;
      end_states += c.labelled_state_count;
    }
  }
  EXPECT_EQ(end_states, 37);
  EXPECT_EQ(end_class_sizes, (std::map<std::string, int>{
                                 {"0xA3", 4}, {"0xB3", 3}, {"0xC3", 6}, {"0xD3", 12}, {"0xE3", 12}}));
  // The end class E and the cutting state that freezes into it.
  EXPECT_EQ(chiral, (std::set<std::string>{"0xE1", "0xE3"}));
  EXPECT_EQ(catalog.classes().size(), 10u);
}

TEST(CanonicalForm, MirrorOnlyWhereNeededAndHalfOfEachChiralClass) {
  const StateCatalog catalog;
  std::map<int, int> mirrored_per_class;
  for (const LabelledState& labelled : catalog.states()) {
    const StateClass& c = catalog.classes()[static_cast<std::size_t>(labelled.class_index)];
    if (labelled.mirrored) ++mirrored_per_class[labelled.class_index];
    if (!c.chiral) {
      EXPECT_FALSE(labelled.mirrored) << to_string(labelled.state);
    }
    EXPECT_EQ(permuted(labelled.state, labelled.to_canonical), c.representative);
  }
  for (std::size_t i = 0; i < catalog.classes().size(); ++i) {
    if (catalog.classes()[i].chiral) {
      EXPECT_EQ(2 * mirrored_per_class[static_cast<int>(i)], catalog.classes()[i].labelled_state_count);
    }
  }
}

TEST(CanonicalForm, CanonicalEdgeMasksOfTheEndClasses) {
  const StateCatalog catalog;
  auto mask_of = [&](const std::string& code) {
    return catalog.classes()[static_cast<std::size_t>(catalog.class_index(code))].representative.cut_edges;
  };
  EXPECT_EQ(mask_of("0xA3"), 0b000111);  // star of vertex 0
  EXPECT_EQ(mask_of("0xB3"), 0b011110);  // 4-cycle 0-2-1-3-0 (all but e0 and e5)
  EXPECT_EQ(mask_of("0xC3"), 0b000001);
  EXPECT_EQ(mask_of("0xD3"), 0b000011);
  EXPECT_EQ(mask_of("0xE3"), 0b001101);  // path 3-0-1-2 (e2, e0, e3)
  EXPECT_THROW(catalog.class_index("0xF3"), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::cutting
