// The diagnosis must find what was hidden. Each test draws the planted
// extension's truth from a plausible range with a seeded RNG, synthesizes a
// campaign with it, and runs the diagnosis without telling it what was
// planted. Required: the planted extension named first (both, for two), its
// parameters within 2 standard deviations, the held-out nrmse of the
// experiments that reveal it cut by at least half. Controls: an effect-free
// campaign yields no cause; a campaign without the revealing experiments
// yields "not identifiable", not a wrong cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <cmath>
#include <optional>
#include <random>

#include "data/campaign.h"
#include "data/error.h"
#include "diagnosis/diagnosis.h"
#include "fit/measurements.h"
#include "reports/findings.h"
#include "reports/html_report.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/parallel.h"

namespace mcswift::diagnosis {
namespace {

using model::Extension;
using model::Idx;
using model::P;

// The candidate refits and footprint images run through pipeline::Parallel:
// every job once, on any number of threads, and a job's exception reaches
// the caller after the join (the lowest-numbered job's), not std::terminate.
TEST(Parallel, EveryJobRunsOnceAndTheFirstThrowReachesTheCaller) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> runs(40);
    pipeline::Parallel(runs.size(), threads, [&](std::size_t j) { ++runs[j]; });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1) << threads << " threads";
    std::atomic<int> done{0};
    try {
      pipeline::Parallel(40, threads, [&](std::size_t j) {
        if (j == 7 || j == 30) throw std::runtime_error("job " + std::to_string(j));
        ++done;
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "job 7");
    }
    EXPECT_EQ(done.load(), 38) << "the other jobs still run";
  }
  pipeline::Parallel(0, 2, [](std::size_t) { ADD_FAILURE() << "no job to run"; });
}

// A rig without its own loading loop (synth's default has a 2 % one, which
// the diagnosis rightly names `hysteresis`): what the tests of one planted
// mechanism, and the effect-free control, start from.
synth::Options CleanRig() {
  synth::Options s;
  s.noise.hysteresis = 0;
  return s;
}

struct Planted {
  synth::Options synth = CleanRig();
  std::vector<P> params;  // the planted values to recover
};

void Plant(Extension e, std::mt19937& rng, Planted& p) {
  for (P q : synth::PlantDrawn(e, rng, p.synth)) p.params.push_back(q);
}

Diagnosis DiagnoseSynth(const synth::Options& s, const std::string& name, Options o = {}) {
  const fit::Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(s, name), {}));
  o.threads = 2;
  // MCSWIFT_TEST_PROGRESS set: the diagnosis's progress lines on stderr.
  if (std::getenv("MCSWIFT_TEST_PROGRESS"))
    o.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  return Diagnose(m, o);
}

// The names the selection kept, tyre mechanisms and rig artefacts alike.
std::vector<std::string> Named(const Diagnosis& d) {
  std::vector<std::string> out = d.causes;
  for (const Artefact& a : d.artefacts) out.push_back(a.name);
  return out;
}

const Candidate& Selected(const Diagnosis& d, const std::string& ext) {
  for (std::size_t i = 0; i < d.causes.size(); ++i)
    if (d.causes[i] == ext) return d.candidates[static_cast<std::size_t>(d.cause_candidate[i])];
  for (const Artefact& a : d.artefacts)
    if (a.name == ext) return d.candidates[static_cast<std::size_t>(a.candidate)];
  ADD_FAILURE() << ext << " was not selected";
  return d.candidates.front();
}

// With `on_its_channel`, the halving is asked of the channel the mechanism
// acts on most (Candidate::channel_best) rather than of the revealing
// experiments pooled.
void ExpectFound(const Diagnosis& d, const Planted& p, const std::string& ext, bool on_its_channel = false) {
  const std::vector<std::string> named = Named(d);
  ASSERT_NE(std::find(named.begin(), named.end(), ext), named.end()) << ext;
  const bool artefact = model::Spec(*model::ExtensionByName(ext)).kind == model::MechanismKind::rig_artefact;
  for (P q : p.params) {
    const std::size_t k = Idx(q);
    if (model::ExtensionOf(q) && model::Spec(*model::ExtensionOf(q)).name != ext) continue;
    EXPECT_TRUE(d.final.fit.identified[k]) << model::Spec(q).name;
    // Within 2 std, tyre mechanisms and artefacts alike (the issue's
    // figure; the static stds count the heteroscedastic residual since the
    // block sandwich, docs/discovery.md); the drum artefacts' stds, from the
    // ring fit, scaled by their measured coverage (testing::kRingStdCoverage).
    const bool from_ring = ext == "rig_resonance" || ext == "drum_unevenness";
    EXPECT_LT(std::abs(d.final.fit.value[k] - p.synth.truth[k]),
              2 * (from_ring ? testing::kRingStdCoverage : 1.0) * d.final.fit.std[k])
        << model::Spec(q).name << ": " << d.final.fit.value[k] << " +- " << d.final.fit.std[k] << " truth "
        << p.synth.truth[k];
  }
  // A tyre mechanism halves the held-out error of the experiments that
  // reveal it. A rig artefact only has to pass the significance test's cut:
  // it reveals itself in every static run, at camber 0 too, where Fy and Mx
  // are noise over a small range and their nrmse cannot fall.
  const Candidate& c = Selected(d, ext);
  if (on_its_channel) {
    EXPECT_LT(c.channel_best_after, 0.5 * c.channel_best_before) << ext << ": " << c.channel_best;
  } else {
    EXPECT_LT(c.holdout_revealing_after, (artefact ? 0.9 : 0.5) * c.holdout_revealing_before) << ext;
  }
}

class OnePlanted : public ::testing::TestWithParam<Extension> {};

TEST_P(OnePlanted, IsNamedFirstRecoveredAndHalvesTheHeldOutError) {
  const Extension e = GetParam();
  std::mt19937 rng(100 + static_cast<unsigned>(e));
  Planted p;
  p.synth.seed = 20 + static_cast<unsigned>(e);
  Plant(e, rng, p);
  // An entry no default experiment type reveals (only drum runs) gets a
  // campaign with them: the static loops and six drum runs (0, 10, 30 deg
  // at 30 and 70 km/h).
  const std::vector<std::string>& defaults = synth::DefaultTypes();
  bool drum_only = true;
  for (int t = 0; t < model::kNumExperimentTypes; ++t) {
    const auto type = static_cast<model::ExperimentType>(t);
    if (model::Spec(e).revealed_by.Has(type) &&
        std::find(defaults.begin(), defaults.end(), std::string(model::TypeName(type))) != defaults.end())
      drum_only = false;
  }
  if (drum_only) {
    p.synth.experiments = {"static_load", "drum_cleat"};
    p.synth.drum_cambers_deg = {0, 10, 30};
    p.synth.drum_speeds_kmh = {30, 70};
  }
  const Diagnosis d = DiagnoseSynth(p.synth, "one");
  const std::vector<std::string> named = Named(d);
  ASSERT_FALSE(named.empty());
  EXPECT_EQ(named.front(), model::Spec(e).name);
  EXPECT_EQ(named.size(), 1u) << named.back();
  // A rig artefact is listed apart from the tyre's mechanisms, and a tyre
  // mechanism is never an artefact.
  if (model::Spec(e).kind == model::MechanismKind::rig_artefact) EXPECT_TRUE(d.causes.empty());
  else EXPECT_TRUE(d.artefacts.empty());
  ExpectFound(d, p, std::string(model::Spec(e).name));
  // The gain is the selection's (the drum runs' is the candidate's, above).
  if (!drum_only) {
    EXPECT_LT(d.gain.holdout_after, d.gain.holdout_before);
  }
}

// Every catalogued mechanism of the registry (model/mechanisms.def), not a
// hand list: a new entry is planted and must be found without touching
// this test. A law beyond the catalogue has its own test (Variations).
std::vector<Extension> EveryMechanism() {
  std::vector<Extension> out;
  for (std::size_t k = 0; k < model::kNumExtensions; ++k)
    if (model::Catalogue()[k].kind != model::MechanismKind::parameter_variation) out.push_back(static_cast<Extension>(k));
  return out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, OnePlanted, ::testing::ValuesIn(EveryMechanism()),
                         [](const auto& p) { return std::string(model::Spec(p.param).name); });

TEST(Diagnosis, TwoPlantedAreBothNamed) {
  std::mt19937 rng(7);
  Planted p;
  p.synth.seed = 31;
  Plant(Extension::elliptic_contour, rng, p);
  Plant(Extension::camber_relaxation, rng, p);
  const Diagnosis d = DiagnoseSynth(p.synth, "two");
  ASSERT_EQ(d.causes.size(), 2u);
  for (const char* ext : {"elliptic_contour", "camber_relaxation"}) ExpectFound(d, p, ext);
}

TEST(Diagnosis, EffectFreeCampaignHasNoCause) {
  synth::Options s = CleanRig();
  s.seed = 41;
  const Diagnosis d = DiagnoseSynth(s, "free");
  EXPECT_TRUE(d.causes.empty()) << d.causes.front();
  EXPECT_TRUE(d.artefacts.empty()) << d.artefacts.front().name;
  // Every extension tried alone but those only drum runs reveal (the
  // campaign has none: not identifiable), then the pairs that act on the
  // same experiments; none kept.
  std::vector<std::string> drum_only, said;
  int laws = 0;  // the parameter_variation entry: generated candidates, tested after the catalogue
  for (const model::ExtensionSpec& e : model::Catalogue()) {
    if (e.kind == model::MechanismKind::parameter_variation) {
      ++laws;
      continue;
    }
    bool other = false;
    for (int t = 0; t < model::kNumExperimentTypes; ++t)
      other = other || (static_cast<model::ExperimentType>(t) != model::ExperimentType::drum_cleat &&
                        e.revealed_by.Has(static_cast<model::ExperimentType>(t)));
    if (!other) drum_only.emplace_back(e.name);
  }
  for (const NotIdentifiable& n : d.not_identifiable) said.push_back(n.extension);
  EXPECT_EQ(said, drum_only);
  EXPECT_EQ(std::count_if(d.candidates.begin(), d.candidates.end(), [](const Candidate& c) { return c.step == 1; }),
            static_cast<long>(model::kNumExtensions - drum_only.size() - laws));
  // The laws beyond the catalogue were tested too (the identified static
  // parameters with the load and the camber), none kept.
  EXPECT_GE(d.variation_candidates, 4);
  EXPECT_TRUE(d.variations.empty()) << d.variations.front().parameter;
  for (const Candidate& c : d.candidates) EXPECT_FALSE(c.significant) << c.extension;
}

// Clean static data (no hysteresis, no artefact) with the axle height
// measured to 0.05 mm: the abscissa's noise through the stiffness (about
// 185 N/mm x 0.05 mm = 9 N beside 5 N of force noise) is noise, not
// structure. Nothing may be left unexplained once the tyre's two static
// mechanisms are found, and no artefact named.
TEST(Diagnosis, CleanDataWithANoisyAbscissaLeaveNothingUnexplained) {
  synth::Options s = CleanRig();
  s.seed = 43;
  s.noise.axle_height = 0.05e-3;
  s.experiments = {"static_load", "rolling_radius"};
  s.effects = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
  const Diagnosis d = DiagnoseSynth(s, "clean");
  EXPECT_EQ(d.causes.size(), 2u);
  EXPECT_TRUE(d.artefacts.empty()) << d.artefacts.front().name;
  // The control of Variations.AnAxialStiffnessGrowingWithLoadIsProposed:
  // the same static data without the law propose none.
  EXPECT_GE(d.variation_candidates, 8);
  EXPECT_TRUE(d.variations.empty()) << d.variations.front().parameter << " ~ " << d.variations.front().with;
  for (const Discrepancy& x : d.unexplained) ADD_FAILURE() << reports::DiscrepancySentence(x);
}

// The rig's own loop, 2.5 % of the force and sin-shaped along each branch (a
// shape the hysteresis model does not have), under a tyre with both static
// mechanisms: named `hysteresis` apart from the causes, and the tyre
// recovered as the issue asks (c_y within 3 %, the contour within 10 %).
TEST(Diagnosis, TheRigsLoopIsNamedHysteresisAndTheTyreRecovered) {
  synth::Options s;
  s.seed = 45;
  s.noise.hysteresis = 0.025;
  s.experiments = {"static_load", "rolling_radius", "footprint"};
  s.effects = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
  const Diagnosis d = DiagnoseSynth(s, "loop");
  ASSERT_EQ(d.artefacts.size(), 1u);
  EXPECT_EQ(d.artefacts.front().name, "hysteresis");
  EXPECT_EQ(d.causes, (std::vector<std::string>{"elliptic_contour", "cambered_carcass"}));
  const auto rel = [&](P q) { return std::abs(d.final.fit.value[Idx(q)] / s.truth[Idx(q)] - 1); };
  EXPECT_LT(rel(P::c_y), 0.03);
  EXPECT_LT(rel(P::b_s), 0.10);
  EXPECT_LT(rel(P::c_s), 0.10);
  EXPECT_NEAR(d.final.fit.value[Idx(P::hysteresis)], 0.025, 0.005);  // the lens's mid-stroke against the sin's
  for (const Discrepancy& x : d.unexplained) ADD_FAILURE() << reports::DiscrepancySentence(x);
}

// camber_relaxation planted, but the campaign has no relaxation runs: the
// diagnosis says it cannot tell, and names no other mechanism instead.
TEST(Diagnosis, MissingRevealingExperimentIsNotIdentifiable) {
  std::mt19937 rng(9);
  Planted p;
  p.synth.seed = 51;
  p.synth.experiments = {"static_load", "rolling_radius", "step"};
  Plant(Extension::camber_relaxation, rng, p);
  const Diagnosis d = DiagnoseSynth(p.synth, "missing");
  EXPECT_TRUE(d.causes.empty()) << d.causes.front();
  bool said = false;
  for (const NotIdentifiable& n : d.not_identifiable)
    if (n.extension == "camber_relaxation") said = n.reason.find("not identifiable") != std::string::npos;
  EXPECT_TRUE(said);
}

// Drum runs: fitted after the selection under the baseline and the selected
// model, shown with their spectra in the report, and the obstacle notch
// read as evidence. With the contact length planted to grow with camber
// and no footprints to show it, the drum data alone must say so and the
// drum stage of the selection name it as a cause; on an effect-free tyre
// they must not. Six runs at 50 km/h keep it quick. No rig artefact is
// named on either.
TEST(Diagnosis, DrumNotchIsEvidenceFromDrumDataAlone) {
  for (const bool planted : {true, false}) {
    Planted p;
    p.synth.seed = planted ? 31 : 32;
    p.synth.experiments = {"static_load", "drum_cleat"};
    std::mt19937 rng(p.synth.seed);
    if (planted) Plant(Extension::camber_contact_length, rng, p);
    fit::Measurements m =
        pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(p.synth, planted ? "drum_notch" : "drum_none"), {}));
    std::vector<fit::ExperimentData> kept;
    for (const fit::ExperimentData& e : m.experiments)
      if (e.drum_runs.empty() || e.id.substr(e.id.size() - 3) == "_50") kept.push_back(e);
    m.experiments = kept;
    Options o;
    o.threads = 2;
    const Diagnosis d = Diagnose(m, o);
    int drums = 0;
    for (const fit::ExperimentScore& e : d.final.fit.experiments)
      if (e.type == model::ExperimentType::drum_cleat) {
        ++drums;
        EXPECT_EQ(e.channels.size(), 3u) << e.id << ": " << e.note;
      }
    EXPECT_EQ(drums, 6);
    EXPECT_TRUE(d.final.fit.identified[Idx(P::f_xz)]);
    const auto& n = d.final.fit.drum_notch;
    ASSERT_TRUE(n.fitted);
    const double g30 = 30 * 3.14159265358979323846 / 180;
    const double grow = n.q_ag1 * g30 + n.q_ag2 * g30 * g30;
    const double truth = p.synth.truth[Idx(P::q_ag1)] * g30 + p.synth.truth[Idx(P::q_ag2)] * g30 * g30;
    EXPECT_LT(std::abs(grow - truth), 3 * std::hypot(n.q_ag1_std * g30, n.q_ag2_std * g30 * g30) + 0.01)
        << grow << " vs " << truth;
    std::string notch;
    for (const std::string& f : reports::Findings(d))
      if (f.find("obstacle notch") != std::string::npos) notch = f;
    EXPECT_NE(notch.find(planted ? "drum data alone say the contact length grows with camber"
                                 : "no camber dependence the drum data can resolve"),
              std::string::npos)
        << notch;
    // The drum runs take part in the selection: the contact length's camber
    // law is named from them when planted, and not when not.
    EXPECT_EQ(std::find(d.causes.begin(), d.causes.end(), "camber_contact_length") != d.causes.end(), planted);
    // Judged on the drum runs either way, so never "not identifiable"
    // (issue 17: the effect-free campaign's diagnosis had said so while its
    // notch measured the law; it fails so with the drum-revealed
    // mechanisms left in the list).
    for (const NotIdentifiable& x : d.not_identifiable) EXPECT_NE(x.extension, "camber_contact_length") << x.reason;
    // The drum artefacts' control: a true drum on a rig without a mode
    // names none (rig_resonance was judged on the drum runs and rejected).
    EXPECT_TRUE(d.artefacts.empty()) << d.artefacts.front().name;
    EXPECT_TRUE(std::any_of(d.candidates.begin(), d.candidates.end(),
                            [](const Candidate& c) { return c.extension == "rig_resonance" && !c.significant; }));
    if (!planted) continue;
    // The report: each drum run's time history and its spectra.
    reports::ReportInput in;
    in.model = &d.final.fit;
    in.baseline = &d.baseline.fit;
    in.diagnosis = &d;
    const std::string html = reports::HtmlReport(in);
    std::size_t spectra = 0;
    for (std::size_t at = html.find("Welch PSDs"); at != std::string::npos; at = html.find("Welch PSDs", at + 1))
      ++spectra;
    EXPECT_EQ(spectra, 2u * 6u);  // alt text and caption of each run's figure
  }
}

// Beyond the catalogue: static data with both static mechanisms and an
// axial stiffness that grows with load (30 % per kN, which no catalogue
// entry models) give both mechanisms and the law c_y ~ fz, its coefficient
// within 5 % of the truth (the rig's loop and the positions' spread are
// not in the fit's law: its own std, 0.1 %, does not cover that). The
// control is CleanDataWithANoisyAbscissaLeaveNothingUnexplained.
TEST(Variations, AnAxialStiffnessGrowingWithLoadIsProposed) {
  synth::Options s = CleanRig();
  s.seed = 61;
  s.experiments = {"static_load", "rolling_radius"};
  s.effects = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
  synth::PlantVariation("c_y~fz=3e-4", s);
  const Diagnosis d = DiagnoseSynth(s, "law");
  for (const char* cause : {"elliptic_contour", "cambered_carcass"})
    EXPECT_NE(std::find(d.causes.begin(), d.causes.end(), cause), d.causes.end()) << cause;
  ASSERT_EQ(d.variations.size(), 1u);
  const VariationFound& v = d.variations.front();
  EXPECT_EQ(v.parameter, "c_y");
  EXPECT_EQ(v.with, "fz");
  EXPECT_EQ(v.form, "linear");
  EXPECT_EQ(v.unit, "1/N");
  EXPECT_NEAR(v.coefficient, 3e-4, 0.05 * 3e-4);
  EXPECT_GT(v.coefficient_std, 0);
  ASSERT_GE(v.candidate, 0);
  const Candidate& c = d.candidates[static_cast<std::size_t>(v.candidate)];
  EXPECT_LT(c.holdout_revealing_after, 0.5 * c.holdout_revealing_before);
  EXPECT_EQ(reports::VariationSentence(d, v).rfind("Beyond the catalogue: the axial (lateral) carcass stiffness c_y grows", 0), 0u);
}

// Evidence per channel: the same static data as above on synth's default
// rig (its 2 % loading loop), the law left out of the search
// (Options::variations off), so c_y's growth with load stays an Fy misfit
// that no candidate explains and that dominates the loops' pooled held-out
// nrmse. The loop's own gain is in Fz: it must still be named
// `hysteresis`, by the cut of that channel (pooled, the cut is about 1.5 %,
// below the 10 % the rule asks), beside both static mechanisms.
TEST(Diagnosis, AnArtefactMaskedByAnotherChannelsMisfitIsStillFound) {
  synth::Options s;  // the default rig, its loop included
  s.seed = 61;
  s.experiments = {"static_load", "rolling_radius"};
  s.effects = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
  synth::PlantVariation("c_y~fz=3e-4", s);
  Options o;
  o.variations = false;
  const Diagnosis d = DiagnoseSynth(s, "masked", o);
  EXPECT_EQ(d.causes, (std::vector<std::string>{"elliptic_contour", "cambered_carcass"}));
  ASSERT_EQ(d.artefacts.size(), 1u);
  EXPECT_EQ(d.artefacts.front().name, "hysteresis");
  EXPECT_TRUE(d.variations.empty());
  const Candidate& c = Selected(d, "hysteresis");
  EXPECT_GT(c.holdout_revealing_after, 0.9 * c.holdout_revealing_before);  // masked, pooled
  EXPECT_EQ(c.channel_best, "static_load fz");
  EXPECT_LT(c.channel_best_after, 0.9 * c.channel_best_before);
  EXPECT_LE(c.channel_worst_after, 1.1 * c.channel_worst_before) << c.channel_worst;
}

// A campaign without static loading is diagnosed on what it holds: the
// relaxation runs alone name the relaxation's camber law, the footprints
// alone the contact length's, and so do steps and fixed-axle cleats alone
// (the tandem fit frees the law where no footprint identified it: cleats
// at four cambers); an effect-free set of each names nothing, and each
// says which groups of parameters it held and where from.
TEST(Diagnosis, PartialCampaignsAreDiagnosedOnWhatTheyHold) {
  struct Case {
    std::vector<std::string> experiments;
    std::optional<Extension> planted;
  };
  const std::vector<std::string> relaxation{"relaxation"}, footprint{"footprint"},
      enveloping{"step", "cleat_fixed_axle"};
  for (const Case& k : {Case{relaxation, Extension::camber_relaxation}, Case{relaxation, std::nullopt},
                        Case{footprint, Extension::camber_contact_length}, Case{footprint, std::nullopt},
                        Case{enveloping, Extension::camber_contact_length}, Case{enveloping, std::nullopt}}) {
    std::mt19937 rng(4);
    Planted p;
    p.synth.seed = 23;
    p.synth.experiments = k.experiments;
    if (k.planted) Plant(*k.planted, rng, p);
    const std::string label = k.experiments.back() + (k.planted ? "_planted" : "_free");
    const Diagnosis d = DiagnoseSynth(p.synth, label);
    if (k.planted) {
      EXPECT_EQ(Named(d), std::vector<std::string>{std::string(model::Spec(*k.planted).name)}) << label;
      // Steps and cleats: the steps at camber 0 are scored with the cleats
      // and dilute the pooled cut (about 47 %); the cleats' Fz is halved.
      ExpectFound(d, p, std::string(model::Spec(*k.planted).name), k.experiments == enveloping);
    } else {
      EXPECT_TRUE(Named(d).empty()) << label << ": " << Named(d).front();
    }
    ASSERT_FALSE(d.held.empty()) << label;
    EXPECT_EQ(d.held.front().rfind("static contact (R0", 0), 0u) << label << ": " << d.held.front();
    EXPECT_EQ(d.held_at, "the defaults");
  }
}

TEST(Diagnosis, RefusesCampaignsItCannotDiagnose) {
  synth::Options s;
  s.experiments = {"rolling_radius"};  // one experiment
  const fit::Measurements one = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(s, "one"), {}));
  Options o;
  o.source = "campaign.yaml";
  try {
    Diagnose(one, o);
    FAIL() << "a single experiment was diagnosed";
  } catch (const data::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few experiments"), std::string::npos) << e.what();
  }
  s.experiments = {"static_load"};
  fit::Measurements all = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(s, "all"), {}));
  for (auto& e : all.experiments) e.holdout = true;
  try {
    Diagnose(all, o);
    FAIL() << "a campaign held out entirely was diagnosed";
  } catch (const data::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("every experiment is held out"), std::string::npos) << e.what();
  }
}

// The BIC's deviance per channel: the chi^2 while the residual is at the
// noise, the residual's own variance above it (continuous where they meet),
// so a cut of a misfit ten thousand times the noise counts by its ratio, not
// by its size in units of a noise far below it. Replacing it with the chi^2
// fails the second and third checks.
TEST(Diagnosis, ChannelDevianceIsTheChi2AtTheNoise) {
  const int n = 200;
  const double sigma = 3.0;
  EXPECT_DOUBLE_EQ(ChannelDeviance(0.8 * n * sigma * sigma, n, sigma), 0.8 * n);
  EXPECT_NEAR(ChannelDeviance(1.0 * n * sigma * sigma, n, sigma), n, 1e-9);
  EXPECT_NEAR(ChannelDeviance(100.0 * n * sigma * sigma, n, sigma), n * std::log(100.0) + n, 1e-9);
  const double cut = ChannelDeviance(0.9e4 * n * sigma * sigma, n, sigma) - ChannelDeviance(1e4 * n * sigma * sigma, n, sigma);
  EXPECT_NEAR(cut, n * std::log(0.9), 1e-9);  // -21, where the chi^2 said -2e5
  EXPECT_EQ(ChannelDeviance(5.0, 0, sigma), 0.0);
}

TEST(Diagnosis, PermutationTestSeesATrendAndNotNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x, trend, noise;
  for (int i = 0; i < 12; ++i) {
    x.push_back(i);
    trend.push_back(0.5 * i + g(rng));
    noise.push_back(g(rng));
  }
  EXPECT_LT(PermutationP(x, trend, 1), 0.01);
  EXPECT_GT(PermutationP(x, noise, 1), 0.05);
}

}  // namespace
}  // namespace mcswift::diagnosis
