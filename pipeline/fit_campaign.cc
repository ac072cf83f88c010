#include "pipeline/fit_campaign.h"

#include <Eigen/Core>

#include <cassert>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "fit/modal.h"

namespace mcswift::pipeline {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The score part of an experiment (its channels and their summary), not
// its estimates and note.
void CopyScore(const fit::ExperimentScore& from, fit::ExperimentScore& to) {
  to.channels = from.channels;
  to.rms = from.rms;
  to.rms_unit = from.rms_unit;
  to.nrmse = from.nrmse;
  to.n = from.n;
  to.fitted = from.fitted;
}

// Scores every experiment again with c's parameters, keeping the estimates
// and notes the stages attached, and recomputes c.nrmse.
void Rescore(const fit::Measurements& m, CampaignFit& c) {
  std::vector<fit::ExperimentScore> scores = fit::Score(m, c.value, c.model, c.static_fit.position_factors);
  for (std::size_t i = 0; i < scores.size() && i < c.experiments.size(); ++i) {
    scores[i].estimates = c.experiments[i].estimates;
    if (scores[i].note.empty()) scores[i].note = c.experiments[i].note;
    // Experiments scored by their own fit (relaxation and drum runs) keep those scores.
    if (scores[i].channels.empty() && !c.experiments[i].channels.empty()) CopyScore(c.experiments[i], scores[i]);
  }
  c.experiments = std::move(scores);
  double acc = 0;
  int k = 0;
  for (const fit::ExperimentScore& e : c.experiments)
    if (e.fitted && std::isfinite(e.nrmse)) acc += e.nrmse, ++k;
  c.nrmse = k ? acc / k : kNaN;
}

// A stage's findings into the experiments they are about.
void WriteFindings(const std::vector<fit::ExperimentFinding>& findings, CampaignFit& c) {
  for (const fit::ExperimentFinding& f : findings) {
    assert(f.index < c.experiments.size());
    fit::ExperimentScore& e = c.experiments[f.index];
    e.estimates.insert(e.estimates.end(), f.estimates.begin(), f.estimates.end());
    if (!f.note.empty()) e.note = f.note;
    if (f.score) CopyScore(*f.score, e);
  }
}

// The one way a stage's result enters the aggregate (its report aside).
void ApplyOutput(const fit::Measurements& m, const fit::StageOutput& s, CampaignFit& c) {
  using Rescoring = fit::StageOutput::Rescoring;
  fit::Write(s.params, s.correlations, c);
  fit::MarkRegistryBounds(c);
  if (s.rescoring == Rescoring::before_findings) Rescore(m, c);
  WriteFindings(s.experiments, c);
  if (s.rescoring == Rescoring::after_findings) Rescore(m, c);
  c.misfit = MisfitOf(m, c, NoiseLevels(m, c));
}

// The aggregate of a static fit: its parameter state, scores and report.
CampaignFit Start(fit::StaticFit&& s) {
  CampaignFit c;
  static_cast<fit::ParameterState&>(c) = std::move(s.state);
  fit::MarkRegistryBounds(c);
  c.experiments = std::move(s.experiments);
  c.nrmse = s.nrmse;
  c.static_fit = std::move(s.report);
  return c;
}

fit::ContactOptions ContactOptionsOf(const CampaignOptions& o) {
  fit::ContactOptions c;
  c.fixed = o.static_fit.fixed;
  c.progress = o.static_fit.progress;
  return c;
}

fit::EnvelopingOptions EnvelopingOptionsOf(const CampaignOptions& o) {
  fit::EnvelopingOptions e;
  e.search = o.enveloping;
  e.fixed = o.static_fit.fixed;
  e.threads = o.static_fit.threads;
  e.progress = o.static_fit.progress;
  return e;
}

fit::RelaxationOptions RelaxationOptionsOf(const CampaignOptions& o) {
  fit::RelaxationOptions r;
  r.hold_tyre = o.hold_tyre;
  r.progress = o.static_fit.progress;
  return r;
}

}  // namespace

fit::DrumOptions DrumOptionsOf(const CampaignOptions& o) {
  fit::DrumOptions d;
  d.fit_ring = o.fit_ring;
  d.linear_slip = o.linear_slip;
  d.hold_tyre = o.hold_tyre;
  d.fixed = o.static_fit.fixed;
  d.also_free = o.static_fit.also_free;
  d.threads = o.static_fit.threads;
  d.progress = o.static_fit.progress;
  return d;
}

void Apply(const fit::Measurements& m, const fit::ContactLawFit& f, CampaignFit& c) {
  c.footprint_repeatability = f.repeatability;
  ApplyOutput(m, f, c);
}

void Apply(const fit::Measurements& m, const fit::EnvelopingFit& f, CampaignFit& c) {
  c.enveloping = f.report;
  ApplyOutput(m, f, c);
}

void Apply(const fit::Measurements& m, const fit::RelaxationFit& f, CampaignFit& c) {
  c.relaxation = f.report;
  ApplyOutput(m, f, c);
}

std::vector<std::vector<double>> NoiseLevels(const fit::Measurements& m, const CampaignFit& any_fit) {
  const fit::Repeatability rep = fit::FootprintRepeatability(m);
  std::vector<std::vector<double>> out(m.experiments.size());
  for (std::size_t i = 0; i < m.experiments.size() && i < any_fit.experiments.size(); ++i)
    for (const fit::ChannelScore& c : any_fit.experiments[i].channels)
      out[i].push_back(c.channel == "a"   ? rep.a
                       : c.channel == "b" ? rep.b
                                          : fit::NoiseWithAbscissa(c.measured, c.residual, c.abscissa));
  return out;
}

std::string GroupOf(const fit::ExperimentData& e) {
  static const char* const kLoadCase[] = {"Z", "R", "C"};
  std::string g(model::TypeName(e.type));
  if (!e.static_samples.empty()) g += std::string(" case ") + kLoadCase[static_cast<int>(e.static_samples[0].load_case)];
  return g;
}

Misfit MisfitOf(const fit::Measurements& m, const CampaignFit& r, const std::vector<std::vector<double>>& noise) {
  std::map<std::string, std::pair<double, double>> groups;  // residual and noise sums of squares
  for (std::size_t i = 0; i < r.experiments.size() && i < m.experiments.size() && i < noise.size(); ++i) {
    const fit::ExperimentScore& e = r.experiments[i];
    if (!e.fitted) continue;
    for (std::size_t k = 0; k < e.channels.size() && k < noise[i].size(); ++k) {
      const fit::ChannelScore& ch = e.channels[k];
      if (!(noise[i][k] > 0) || ch.n == 0) continue;
      auto& g = groups[GroupOf(m.experiments[i]) + ", " + ch.channel];
      g.first += ch.rms * ch.rms * ch.n;
      g.second += noise[i][k] * noise[i][k] * ch.n;
    }
  }
  Misfit out;
  for (const auto& [name, g] : groups) {
    const double ratio = std::sqrt(g.first / g.second);
    if (ratio > out.ratio) out.group = name, out.ratio = ratio;
  }
  out.far = out.ratio > Misfit::kFar;
  return out;
}

void Apply(const fit::Measurements& m, const fit::DrumFit& f, CampaignFit& c) {
  c.drum_notch = f.report;
  ApplyOutput(m, f, c);
}

CampaignFit FitCampaign(const fit::Measurements& m, const CampaignOptions& o) {
  CampaignFit c = Start(fit::FitStatic(m, o.static_fit));
  Apply(m, fit::FitContactLaws(m, ContactOptionsOf(o), c), c);
  Apply(m, fit::FitEnveloping(m, EnvelopingOptionsOf(o), c), c);
  Apply(m, fit::FitRelaxation(m, RelaxationOptionsOf(o), c), c);
  Apply(m, fit::FitDrumRuns(m, DrumOptionsOf(o), c), c);
  return c;
}

CampaignFit SimulateCampaign(const fit::Measurements& m, const model::ParamVector& x, CampaignOptions o) {
  o.hold_tyre = true;
  CampaignFit c;
  c.model = o.static_fit.model;
  c.value = x;
  c.std.fill(kNaN);
  c.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, kNaN);
  c.experiments = fit::Score(m, x, c.model, {});
  c.footprint_repeatability = fit::FootprintRepeatability(m);
  Apply(m, fit::FitRelaxation(m, RelaxationOptionsOf(o), c), c);
  Apply(m, fit::FitDrumRuns(m, DrumOptionsOf(o), c), c);
  Rescore(m, c);
  c.misfit = MisfitOf(m, c, NoiseLevels(m, c));
  c.static_fit.converged = true;
  c.static_fit.message = "simulated: no tyre parameter fitted";
  return c;
}

}  // namespace mcswift::pipeline
