// Matching a lab's marker names to a model's Sites (mocap/name_match.hpp) and proposing a marker
// set from them (mocap/set_proposal.hpp). Expected values come from the definitions: the edit
// distances are the textbook ones, the matches follow from the names given here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rameno/mocap/name_match.hpp"
#include "rameno/mocap/set_proposal.hpp"
#include "support/test_humanoid.hpp"

namespace rameno::mocap {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

TEST(NameMatch, SubjectPrefix) {
  EXPECT_EQ(without_subject_prefix("Daphnee:STER"), "STER");
  EXPECT_EQ(without_subject_prefix("STER"), "STER");
  EXPECT_EQ(without_subject_prefix("a:b:C7"), "C7");  // the part after the last ':'
  EXPECT_EQ(without_subject_prefix("odd:"), "odd:");  // nothing after it: kept
  EXPECT_EQ(common_subject_prefix({"Daphnee:STER", "Daphnee:XIPH", "boite:avant"}), "Daphnee:");
  EXPECT_EQ(common_subject_prefix({"A:x", "B:y"}), "");  // no prefix on more than half
  EXPECT_EQ(common_subject_prefix({"STER", "XIPH"}), "");
  EXPECT_EQ(common_subject_prefix({}), "");
}

TEST(NameMatch, FoldingCaseAndSeparators) {
  EXPECT_EQ(fold_marker_name("R_AC"), "rac");
  EXPECT_EQ(fold_marker_name("r.ac"), "rac");
  EXPECT_EQ(fold_marker_name("RAc"), "rac");
  EXPECT_EQ(fold_marker_name("L-Elbow Out"), "lelbowout");
  EXPECT_EQ(fold_marker_name("T10"), "t10");
  EXPECT_NE(fold_marker_name("RAC"), fold_marker_name("ACR"));
}

TEST(NameMatch, EditDistanceIsOptimalStringAlignment) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook Levenshtein example
  EXPECT_EQ(edit_distance("deltiod", "deltoid"), 1u);  // one adjacent transposition
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", "abc"), 0u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  // OSA does not edit a substring twice: "ca" -> "abc" is 3 (true Damerau distance: 2).
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
}

TEST(NameMatch, MirroredNamesAreTheTwoSides) {
  EXPECT_TRUE(mirrored_names("r_deltoid", "l_deltoid"));
  EXPECT_TRUE(mirrored_names("RAC", "LAC"));
  EXPECT_TRUE(mirrored_names("EPICr", "EPICl"));
  EXPECT_TRUE(mirrored_names("RightElbow", "LeftElbow"));
  EXPECT_FALSE(mirrored_names("r_deltoid", "r_deltiod"));
  EXPECT_FALSE(mirrored_names("RAC", "RAS"));
  EXPECT_FALSE(mirrored_names("RAC", "RAC"));
}

TEST(NameMatch, NearNamesAndTheHint) {
  const std::vector<std::string> sites = {"r_deltoid", "l_deltoid", "r_elbow_lat"};
  // "l_deltoid" is two edits from "r_deltiod": only the nearest is offered.
  EXPECT_THAT(near_names("r_deltiod", sites), ElementsAre("r_deltoid"));
  EXPECT_THAT(near_names("l_deltoid", sites), IsEmpty());  // itself, and its other side, are not near
  EXPECT_THAT(near_names("R_AC", {"R_AA", "RAC"}), ElementsAre("RAC"));  // folded-equal before one edit
  EXPECT_THAT(near_names("R_AC", {"R_AA"}), ElementsAre("R_AA"));
  EXPECT_THAT(near_names("sternum", sites), IsEmpty());
  // Short names allow one edit: T1 is near T8, T12 is not near T8.
  EXPECT_THAT(near_names("T1", {"T8"}), ElementsAre("T8"));
  EXPECT_THAT(near_names("T12", {"T8"}), IsEmpty());
  EXPECT_EQ(did_you_mean({}), "");
  EXPECT_EQ(did_you_mean({"r_deltoid"}), "; did you mean r_deltoid?");
  EXPECT_EQ(did_you_mean({"a", "b"}), "; did you mean a or b?");
  EXPECT_EQ(did_you_mean({"a", "b", "c"}), "; did you mean a, b or c?");
}

// A reference set with aliases, roles and scaling rules, on test_humanoid's Sites.
MarkerSet reference() {
  MarkerSet s;
  s.name = "ref";
  s.markers = {
      {.name = "IJ", .site = "incisura_jugularis", .role = MarkerRole::root, .aliases = {"SJN"}},
      {.name = "PX", .site = "processus_xiphoideus", .role = MarkerRole::root},
      {.name = "T8", .site = "t8_spinous", .role = MarkerRole::root},
      {.name = "R_AC", .site = "r_acromioclavicular_site", .landmark = true, .aliases = {"RSHO"}},
      {.name = "R_EL", .site = "r_humerus_lateral_epicondyle", .aliases = {"R_LE"}},
      {.name = "R_RS", .site = "r_radial_styloid", .group = "r_wrist_bar"},
  };
  s.scaling = {ScalingRule{"thorax", {"*"}, {{"IJ", "PX"}}},
               ScalingRule{"r_upper_arm", {"r_shoulder"}, {{"R_AC", "R_EL"}}},
               ScalingRule{"r_forearm", {"r_elbow"}, {{"R_EL", "R_RS"}}}};
  return s;
}

const ProposedMarker* proposed(const SetProposal& p, const std::string& name) {
  for (const auto& m : p.matched)
    if (m.name == name) return &m;
  return nullptr;
}

TEST(SetProposal, MatchesThroughPrefixAliasesFoldingSitesAndNearNames) {
  const auto skel = testing::test_humanoid();
  const std::vector<std::string> trial = {"Sub:SJN",   "Sub:PX",        "Sub:t8",     "Sub:rsho", "Sub:R.LE",
                                          "Sub:r_deltiod", "Sub:r_angulus_inferior", "Sub:BOX1", "Sub:l_deltoid"};
  const SetProposal p = propose_marker_set(trial, skel, {reference()});
  EXPECT_EQ(p.prefix, "Sub:");
  EXPECT_EQ(p.reference, "ref");
  EXPECT_FALSE(p.set.validate().has_value());
  struct Want {
    const char* name;
    const char* site;
    NameMatchKind kind;
  };
  for (const Want& w : {Want{"SJN", "incisura_jugularis", NameMatchKind::alias},
                        Want{"PX", "processus_xiphoideus", NameMatchKind::name},
                        Want{"t8", "t8_spinous", NameMatchKind::folded},
                        Want{"rsho", "r_acromioclavicular_site", NameMatchKind::folded},
                        Want{"R.LE", "r_humerus_lateral_epicondyle", NameMatchKind::folded},
                        Want{"r_deltiod", "r_deltoid", NameMatchKind::near},
                        Want{"r_angulus_inferior", "r_angulus_inferior", NameMatchKind::site}}) {
    const ProposedMarker* m = proposed(p, w.name);
    ASSERT_NE(m, nullptr) << w.name;
    EXPECT_EQ(m->site, w.site) << w.name;
    EXPECT_EQ(m->kind, w.kind) << w.name;
    EXPECT_EQ(m->trial_name, std::string("Sub:") + w.name);
  }
  // No Site for the box; the model has no left deltoid, and the right one is its other side.
  EXPECT_THAT(p.unmatched, ElementsAre("BOX1", "l_deltoid"));
  EXPECT_EQ(p.matched.size(), 7u);
  EXPECT_EQ(p.set.markers.size(), 7u);
  // The entries keep the reference's fields; its own name becomes an alias; the trial's name is no alias.
  const auto sjn = p.set.find_by_marker("SJN");
  ASSERT_TRUE(sjn.has_value());
  EXPECT_EQ(p.set.markers[*sjn].site, "incisura_jugularis");
  EXPECT_THAT(p.set.markers[*sjn].aliases, ElementsAre("IJ"));
  const auto rsho = p.set.find_by_marker("rsho");
  ASSERT_TRUE(rsho.has_value());
  EXPECT_EQ(p.set.markers[*rsho].landmark, true);
  EXPECT_THAT(p.set.markers[*rsho].aliases, ElementsAre("R_AC", "RSHO"));
  // Root: the reference's three thorax markers, under the trial's names.
  EXPECT_THAT(p.root_markers, ElementsAre("SJN", "PX", "t8"));
  EXPECT_THAT(p.root_reason, HasSubstr("reference"));
  // Scaling: the rules whose pairs were both found, renamed; R_RS was not in the trial.
  ASSERT_EQ(p.set.scaling.size(), 2u);
  EXPECT_EQ(p.set.scaling[0].name, "thorax");
  EXPECT_EQ(p.set.scaling[0].pairs, (std::vector<ScalingPair>{{"SJN", "PX"}}));
  EXPECT_EQ(p.set.scaling[1].pairs, (std::vector<ScalingPair>{{"rsho", "R.LE"}}));
  const std::string text = format_proposal(p);
  EXPECT_THAT(text, HasSubstr("subject prefix \"Sub:\" stripped"));
  EXPECT_THAT(text, HasSubstr("unmatched 2 markers: BOX1, l_deltoid"));
  EXPECT_THAT(text, HasSubstr("check it"));
}

TEST(SetProposal, RigidGroupsOfTheReferenceAreKept) {
  const auto skel = testing::test_humanoid();
  const SetProposal p = propose_marker_set({"RRS", "R_RS"}, skel, {reference()});
  // "RRS" folds to "rrs" = "R_RS"; the exact name, though later in the trial, takes the Site.
  ASSERT_EQ(p.set.markers.size(), 1u);
  EXPECT_EQ(p.set.markers[0].name, "R_RS");
  EXPECT_EQ(p.set.markers[0].group, "r_wrist_bar");
  EXPECT_THAT(p.unmatched, ElementsAre("RRS"));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_THAT(p.notes[0], HasSubstr("already drives"));
}

// A near name never takes a Site from an exact one, whatever the trial order; and short codes one
// edit apart (PSISr, ASISr) are different landmarks, not typos.
TEST(SetProposal, BetterMatchesTakeTheSitesFirst) {
  const auto skel = testing::test_humanoid();
  MarkerSet ref;
  ref.name = "s2m";
  ref.markers = {{.name = "ASISr", .site = "r_pelvis"}};
  const SetProposal p = propose_marker_set({"r_deltoidd", "PSISr", "r_deltoid", "ASISr"}, skel, {ref});
  ASSERT_EQ(p.matched.size(), 2u);
  EXPECT_EQ(p.matched[0].name, "r_deltoid");
  EXPECT_EQ(p.matched[0].kind, NameMatchKind::site);
  EXPECT_EQ(p.matched[1].name, "ASISr");
  EXPECT_THAT(p.unmatched, ElementsAre("r_deltoidd", "PSISr"));
  ASSERT_EQ(p.notes.size(), 1u);  // PSISr matched nothing at all
  EXPECT_THAT(p.notes[0], HasSubstr("r_deltoidd: matches Site \"r_deltoid\" (near)"));
}

TEST(SetProposal, NearNamesCanBeTurnedOff) {
  const auto skel = testing::test_humanoid();
  ProposalOptions o;
  o.near = false;
  const SetProposal p = propose_marker_set({"r_deltiod", "r_deltoid_"}, skel, {}, o);
  // "r_deltoid_" folds to the Site's name; the typo needs a near match.
  ASSERT_EQ(p.matched.size(), 1u);
  EXPECT_EQ(p.matched[0].name, "r_deltoid_");
  EXPECT_EQ(p.matched[0].kind, NameMatchKind::site);
  EXPECT_THAT(p.unmatched, ElementsAre("r_deltiod"));
  EXPECT_EQ(p.reference, "");
}

TEST(SetProposal, RootMarkersWithoutReferenceRoles) {
  const auto skel = testing::test_humanoid();
  // Thorax markers (on the spine above the pelvis, below the sternoclavicular joint) first.
  SetProposal p = propose_marker_set({"incisura_jugularis", "processus_xiphoideus", "t8_spinous", "r_pelvis",
                                      "l_pelvis", "sacrum_cra", "r_deltoid"},
                                     skel, {});
  EXPECT_THAT(p.root_markers, ElementsAre("incisura_jugularis", "processus_xiphoideus", "t8_spinous"));
  EXPECT_THAT(p.root_reason, HasSubstr("thorax"));
  EXPECT_EQ(p.set.with_role(MarkerRole::root).size(), 3u);
  // Two thorax markers: the pelvis places the root.
  p = propose_marker_set({"incisura_jugularis", "t8_spinous", "r_pelvis", "l_pelvis", "sacrum_cra"}, skel, {});
  EXPECT_THAT(p.root_markers, ElementsAre("r_pelvis", "l_pelvis", "sacrum_cra"));
  EXPECT_THAT(p.root_reason, HasSubstr("pelvis"));
  // Neither: no root, and the reason says what to do.
  p = propose_marker_set({"r_pelvis", "l_pelvis", "r_deltoid"}, skel, {});
  EXPECT_THAT(p.root_markers, IsEmpty());
  EXPECT_THAT(p.root_reason, HasSubstr("--placement none"));
  EXPECT_TRUE(p.set.with_role(MarkerRole::root).empty());
  // Two of the reference's root markers are not enough: its roles are replaced by the rule's.
  p = propose_marker_set({"IJ", "PX", "r_pelvis", "l_pelvis", "sacrum_cra"}, skel, {reference()});
  EXPECT_THAT(p.root_markers, ElementsAre("r_pelvis", "l_pelvis", "sacrum_cra"));
}

}  // namespace
}  // namespace rameno::mocap
