#include "reports/findings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "data/text.h"
#include "model/params.h"

namespace mcswift::reports {

namespace {

using data::Significant;

// What switching on candidate c gains, on the held-out data and in BIC.
// Where the pooled cut is smaller than the cut of the channel it acts on
// most, that channel's too: the evidence a misfit elsewhere would mask.
std::string GainWords(const diagnosis::Candidate& c) {
  const auto cut = [](double before, double after) { return Significant(100 * (1 - after / before), 3); };
  const double pooled = c.holdout_revealing_after / c.holdout_revealing_before;
  const bool by_channel = !c.channel_best.empty() && c.channel_best_after / c.channel_best_before < pooled;
  return " Switched on, it cuts the held-out nrmse of the experiments that reveal it from " +
         Significant(c.holdout_revealing_before) + " to " + Significant(c.holdout_revealing_after) + " (" +
         cut(c.holdout_revealing_before, c.holdout_revealing_after) + " % less" +
         (by_channel ? "; of their " + c.channel_best + " from " + Significant(c.channel_best_before) + " to " +
                           Significant(c.channel_best_after) + ", " +
                           cut(c.channel_best_before, c.channel_best_after) + " % less"
                     : "") +
         "), delta-BIC " + Significant(c.delta_bic, 4) + " with " + std::to_string(c.delta_k) + " more parameter(s)";
}

// What switching on the mechanism(s) of candidate c gains, and the fitted
// parameters of mechanism e: the tail of a cause's or an artefact's finding.
std::string GainAndParameters(const diagnosis::Diagnosis& d, const diagnosis::Candidate& c, model::Extension e) {
  std::string params;
  for (model::P p : model::Spec(e).params) {
    const std::size_t k = model::Idx(p);
    const model::Display& show = model::Spec(p).display;
    const bool unitless = std::string_view(show.unit) == "-";
    params += (params.empty() ? "" : ", ") + std::string(model::Spec(p).name) + " = " +
              Significant(show.factor * d.final.fit.value[k], 4) + " +- " +
              Significant(show.factor * d.final.fit.std[k], 2) + (unitless ? "" : " " + std::string(show.unit));
  }
  return GainWords(c) + (params.empty() ? "." : "; " + params + ".");
}

// What a law beyond the catalogue means, in words: the parameter and what
// MF readers or the catalogue have of the kind.
struct Reading {
  const char* what;
  const char* note;
};
Reading ReadingOf(const model::Variation& v) {
  const bool load = v.with == model::Condition::load;
  switch (v.target) {
    case model::P::c_y:
      return {"the axial (lateral) carcass stiffness c_y",
              load ? " MF-Tyre 6.x has the same law for its lateral stiffness, LATERAL_STIFFNESS (1 + PCFY1 dfz + "
                     "PCFY2 dfz^2) with dfz = (Fz - FNOMIN) / FNOMIN: tire.tir carries it as PCFY1, PCFY2."
                   : ""};
    case model::P::c_z0:
      return {"the radial stiffness c_z0",
              load ? " The radial law is already quadratic in the deflection (Q_FZ2); this is a stiffening beyond it."
                   : " MF-Tyre 6.x has a camber term in the vertical stiffness (Q_FCY); mcswift's cambered carcass "
                     "already lowers it with camber, and this goes beyond that."};
    case model::P::b_s: return {"the contour's axial semi-axis b_s", " The cross-section changes shape under load."};
    case model::P::c_s: return {"the contour's radial semi-axis c_s", " The cross-section changes shape under load."};
    default: return {"the parameter", ""};
  }
}


// The finding on cause i: its mechanism, what switching it on gains, and its fitted parameters.
std::string CauseSentence(const diagnosis::Diagnosis& d, std::size_t i) {
  const diagnosis::Candidate& c = d.candidates[static_cast<std::size_t>(d.cause_candidate[i])];
  const model::Extension e = *model::ExtensionByName(d.causes[i]);
  return "Cause " + std::to_string(i + 1) + ": " + d.causes[i] + ". " + std::string(model::Spec(e).mechanism) +
         (c.extension.find('+') != std::string::npos
              ? " Found together with the other half of " + c.extension + " (neither alone is significant)."
              : "") +
         GainAndParameters(d, c, e);
}

// The finding on a rig artefact: the rig, not the tyre.
std::string ArtefactSentence(const diagnosis::Diagnosis& d, const diagnosis::Artefact& a) {
  const diagnosis::Candidate& c = d.candidates[static_cast<std::size_t>(a.candidate)];
  const model::Extension e = *model::ExtensionByName(a.name);
  return "The rig, not the tyre: " + a.name + ". " + std::string(model::Spec(e).mechanism) +
         (a.evidence.empty() ? "" : " Evidence: " + a.evidence + ".") + GainAndParameters(d, c, e) +
         " Its parameters belong to the rig and stay out of the property file.";
}

// The mean nrmse of the drum cleat runs fit `r` scored (NaN: none).
double DrumNrmse(const pipeline::CampaignFit& r) {
  double acc = 0;
  int k = 0;
  for (const fit::ExperimentScore& e : r.experiments)
    if (e.type == model::ExperimentType::drum_cleat && std::isfinite(e.nrmse) && !e.channels.empty())
      acc += e.nrmse, ++k;
  return k ? acc / k : std::numeric_limits<double>::quiet_NaN();
}

// The finding on what the fitted obstacle notch says about the contact
// length's camber dependence, against the selected causes.
std::string DrumNotchSentence(const fit::DrumNotch& n, const std::vector<std::string>& causes) {
  const double g30 = 30 * 3.14159265358979323846 / 180;
  const double grow = n.q_ag1 * g30 + n.q_ag2 * g30 * g30;
  const double grow_std = std::hypot(n.q_ag1_std * g30, n.q_ag2_std * g30 * g30);  // correlation ignored: wider
  const bool selected = std::find(causes.begin(), causes.end(), "camber_contact_length") != causes.end();
  std::string s = "The obstacle notch in the drum spectra (the tandem's zero at V/(2 ls)) gives a tandem length of " +
                  Significant(1e3 * n.ls0) + " mm at camber 0 and " + (grow >= 0 ? "+" : "") +
                  Significant(100 * grow) + " +- " + Significant(100 * grow_std) + " % at 30 deg";
  // The notch is the minimum of the tyre's response times the tandem's
  // zero: the tyre's own dynamics, which change with camber (the cambered
  // residual springs), move it too, by 0.8 % at 30 deg on an effect-free
  // synthetic campaign (Diagnosis.DrumNotchIsEvidenceFromDrumDataAlone).
  // Below 2 % at 30 deg a growth is not read as the contact length's.
  constexpr double kNotchFloor = 0.02;
  if (std::abs(grow) > std::max(3 * grow_std, kNotchFloor))
    s += std::string(": drum data alone say the contact length grows with camber (camber_contact_length)") +
         (selected ? ", as the selected model has it" : ", which the selection did not take up");
  else
    s += ": no camber dependence the drum data can resolve";
  return s + ".";
}

}  // namespace

// The finding on a law beyond the catalogue the selection kept.
std::string VariationSentence(const diagnosis::Diagnosis& d, const diagnosis::VariationFound& v) {
  const bool load = v.law.with == model::Condition::load;
  const double per = load ? 1e3 : 10 * 3.14159265358979323846 / 180;  // per kN; per 10 deg
  const bool square = v.law.order > 1;
  const Reading r = ReadingOf(v.law);
  std::string s = "Beyond the catalogue: " + std::string(r.what) + " " + (v.coefficient >= 0 ? "grows" : "falls") +
                  " with " + (load ? "the load" : "the camber") + ", by " +
                  Significant(100 * std::abs(v.coefficient) * (square ? per * per : per), 3) + " % " +
                  (square ? "times the square of each " : "per ") + (load ? "kN" : "10 deg") +
                  (load ? " from the nominal load" : " of camber") + " (" + v.parameter + " ~ " + v.with + ", " +
                  v.form + ": coefficient " + Significant(v.coefficient, 4) + " +- " +
                  Significant(v.coefficient_std, 2) + " " + v.unit +
                  "), a law no catalogued mechanism has: proposed as a model extension." + r.note;
  if (v.candidate >= 0) s += GainWords(d.candidates[static_cast<std::size_t>(v.candidate)]) + ".";
  return s;
}

std::string ModelName(const model::ExtensionSet& s) {
  if (s.Empty()) return "baseline";
  std::string out;
  for (const std::string& n : s.Names()) out += (out.empty() ? "" : " + ") + n;
  return "baseline + " + out;
}

std::string DiscrepancySentence(const diagnosis::Discrepancy& d) {
  std::ostringstream s;
  s << d.experiment << ", " << d.channel << ": nrmse " << Significant(d.nrmse) << " (noise alone "
    << Significant(d.noise_nrmse) << ")";
  if (std::abs(d.bias) > 0.5 * d.nrmse && std::abs(d.bias) > 0.01)
    s << "; the model " << (d.bias > 0 ? "over" : "under") << "-predicts |" << d.channel << "|";
  if (d.trend_significant)
    s << "; the error " << (d.trend.slope > 0 ? "grows" : "falls") << " with " << d.trend.variable
      << " (p = " << Significant(d.trend.p, 2) << ")";
  return s.str();
}

std::vector<std::string> Findings(const diagnosis::Diagnosis& d) {
  const int drum = d.drum_runs;
  std::vector<std::string> f;
  if (drum && !d.drum_fitted)
    f.push_back(std::to_string(drum) +
                " drum cleat run(s) are left out of the diagnosis; `mcswift fit` fits the rigid ring to them.");
  if (d.fitted_experiments > 0)
    f.push_back("The baseline (MF-Swift 6.0-like) fitted to " + std::to_string(d.fitted_experiments) +
                " experiments leaves a mean nrmse of " + Significant(d.baseline.nrmse_fit) + " (held out: " +
                Significant(d.baseline.nrmse_holdout) + ").");
  else
    f.push_back("The campaign has only drum cleat runs: the selection over the static, contact-patch, tandem "
                "and relaxation mechanisms has nothing to fit, and the diagnosis is the drum stage's.");
  if (!d.held.empty()) {
    std::string groups;
    for (std::size_t i = 0; i < d.held.size(); ++i)
      groups += (i == 0 ? "" : i + 1 == d.held.size() ? " and " : ", ") + d.held[i];
    f.push_back("Not informed by this campaign, held at " + d.held_at + ": " + groups + ".");
  }
  int shown = 0;
  for (const diagnosis::Discrepancy& x : d.discrepancies)
    if (shown < 4 && x.structured)
      f.push_back("Where it is wrong: " + DiscrepancySentence(x) + "."), ++shown;
  if (d.causes.empty() && d.artefacts.empty() && d.variations.empty())
    f.push_back("No catalogued mechanism improves the fit significantly: the baseline is kept.");
  else if (d.causes.empty())
    f.push_back("No tyre mechanism improves the fit significantly beyond the rig's artefacts.");
  for (std::size_t i = 0; i < d.causes.size(); ++i) f.push_back(CauseSentence(d, i));
  for (const diagnosis::Artefact& a : d.artefacts) f.push_back(ArtefactSentence(d, a));
  for (const diagnosis::VariationFound& v : d.variations) f.push_back(VariationSentence(d, v));
  if (d.variations.empty() && d.variation_candidates > 0 && !d.unexplained.empty())
    f.push_back("No law beyond the catalogue (" + std::to_string(d.variation_candidates) +
                " tested: each identified static parameter varying with each condition the static runs vary) "
                "explains what is left; what it correlates with, and where it shows, follows.");
  for (const diagnosis::Candidate& c : d.dropped)
    f.push_back(c.extension + " was kept early in the selection and dropped: on top of the others it adds nothing "
                "significant (delta-BIC " + Significant(c.delta_bic, 4) + ", held-out nrmse of the experiments that "
                "reveal it " + Significant(c.holdout_revealing_before) + " without it, " +
                Significant(c.holdout_revealing_after) + " with it); it stood in for what they explain.");
  for (const diagnosis::NotIdentifiable& n : d.not_identifiable) f.push_back(n.extension + ": " + n.reason + ".");
  for (const diagnosis::Candidate& c : d.candidates)
    if (c.failed) f.push_back("The refit with " + c.extension + " failed: " + c.message + ".");
  for (const diagnosis::Discrepancy& x : d.unexplained)
    f.push_back("Not explained by any catalogued mechanism: " + DiscrepancySentence(x) + ".");
  if (d.fitted_experiments > 0)
    f.push_back("Model selected: " + ModelName(d.final.model) + "; mean nrmse " + Significant(d.gain.nrmse_before) +
              " -> " + Significant(d.gain.nrmse_after) + ", held out " + Significant(d.gain.holdout_before) + " -> " +
              Significant(d.gain.holdout_after) + " (" + d.validation + ").");
  if (drum && d.drum_fitted) {
    f.push_back("The rigid ring is fitted to " + std::to_string(drum) +
                " drum cleat run(s) after the selection on the other runs, under the baseline's contact (mean nrmse " +
                Significant(DrumNrmse(d.baseline.fit)) + ") and under the selected model's (" +
                Significant(DrumNrmse(d.final.fit)) +
                "); then the drum artefacts and the tyre mechanisms the drum runs reveal are judged on them.");
    if (d.final.fit.drum_notch.fitted) f.push_back(DrumNotchSentence(d.final.fit.drum_notch, d.causes));
  }
  return f;
}

}  // namespace mcswift::reports
