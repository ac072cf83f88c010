// What every fitting stage takes and returns. A stage (FitStatic,
// FitContactLaws, FitEnveloping, FitRelaxation, FitDrumRuns) reads the
// measurements, its own options and the parameter state the stages before it
// left, all const, and returns what it determined: parameter estimates, what
// it found about single experiments, and its own report. The pipeline
// (pipeline/fit_campaign.h) orders the stages and writes each result into
// the campaign's aggregate.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/experiment_type.h"
#include "model/extensions.h"
#include "model/params.h"

namespace mcswift::fit {

// One line per step of a fit; may be empty.
using Progress = std::function<void(const std::string&)>;

// Whether p is in a list of parameters (an options' fixed or also_free).
inline bool Listed(const std::vector<model::P>& list, model::P p) {
  return std::find(list.begin(), list.end(), p) != list.end();
}

// Every parameter's value and uncertainty as the stages so far left them.
struct ParameterState {
  model::ExtensionSet model;
  model::ParamVector value{};
  model::ParamVector std{};  // NaN where not identified
  std::array<bool, model::kNumParams> free{};
  std::array<bool, model::kNumParams> identified{};
  // On a bound of its search range: never identified (its std describes
  // the bound, not the data).
  std::array<bool, model::kNumParams> at_bound{};
  Eigen::MatrixXd correlation;  // kNumParams square, NaN where not identified
};

// The covariance of the parameters `held` (indices) of s from their stds
// and correlations; a correlation s does not have counts as 0.
inline Eigen::MatrixXd HeldCovariance(const ParameterState& s, const std::vector<std::size_t>& held) {
  const Eigen::Index n = static_cast<Eigen::Index>(held.size());
  Eigen::MatrixXd sigma(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) {
      const std::size_t i = held[static_cast<std::size_t>(a)], j = held[static_cast<std::size_t>(b)];
      double rho = a == b                   ? 1.0
                   : s.correlation.size() > 0 ? s.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))
                                              : 0.0;
      if (!std::isfinite(rho)) rho = 0;
      sigma(a, b) = rho * s.std[i] * s.std[j];
    }
  return sigma;
}

// Whether v sits on a bound of [lo, hi] (a bounded solver stops exactly
// there, or within its tolerances).
inline bool OnBound(double v, double lo, double hi) {
  const double tol = 1e-6 * (hi - lo);
  return std::abs(v - lo) <= tol || std::abs(hi - v) <= tol;
}

// Marks every free parameter of s that sits on a bound of its registry
// range at_bound and not identified.
inline void MarkRegistryBounds(ParameterState& s) {
  for (std::size_t k = 0; k < model::kNumParams; ++k) {
    const model::ParamSpec& spec = model::kParamSpecs[k];
    if (s.free[k] && OnBound(s.value[k], spec.lower, spec.upper)) s.at_bound[k] = true;
    if (s.at_bound[k]) s.identified[k] = false;
  }
}

// One parameter a stage determined.
struct ParamEstimate {
  model::P param{};
  double value = 0;
  double std = std::numeric_limits<double>::quiet_NaN();
  bool free = false;
  bool identified = false;
  bool at_bound = false;  // on a bound the stage searched within (then never identified)
};

// The correlation of two parameters a stage determined (both orders are listed).
struct Correlation {
  model::P a{}, b{};
  double rho = std::numeric_limits<double>::quiet_NaN();
};

struct ChannelScore {
  std::string channel;
  int n = 0;
  double rms = 0;    // SI units of the channel
  double nrmse = 0;  // rms / range of the measured channel
  // Per sample, for the diagnosis and the report's figures: model - measured,
  // the measured value, and the abscissa the report plots against (SI).
  std::vector<double> residual, measured, abscissa;
  std::string abscissa_name;  // "deflection", "axle_height", "x", "fz"
};

// A per-experiment estimate (INTERFACES.md "estimates"): e.g. the length and
// width a footprint gave. std is NaN when the experiment alone cannot say.
struct Estimate {
  std::string name;
  double value = 0, std = 0;
  std::string unit;
};

struct ExperimentScore {
  std::string id;
  model::ExperimentType type{};  // spelled by model::TypeName where written
  bool holdout = false;
  bool fitted = false;  // part of the fit (false for holdouts and unsupported types)
  std::string note;     // why it was not fitted
  double camber = 0;    // rad
  int n = 0;
  double rms = 0;  // over the force channels (N) or re (m): see rms_unit
  std::string rms_unit;
  double nrmse = 0;  // root mean square of the channel nrmse values
  std::vector<ChannelScore> channels;
  std::vector<Estimate> estimates;
};

// What a stage found about one experiment, Measurements::experiments[index].
struct ExperimentFinding {
  std::size_t index = 0;
  std::vector<Estimate> estimates;  // added to the experiment's
  std::string note;                 // replaces the experiment's note unless empty
  // The experiment's score when the stage scores it itself (relaxation and
  // drum runs, which fit::Score leaves without channels): its channels, n,
  // rms, rms_unit, nrmse and fitted replace the experiment's.
  std::optional<ExperimentScore> score;
};

// What every stage after the static fit returns besides its own report.
struct StageOutput {
  std::vector<ParamEstimate> params;
  std::vector<Correlation> correlations;
  std::vector<ExperimentFinding> experiments;
  // Whether every experiment is scored again with the new parameters (when
  // the stage ran), and whether before or after the findings are written:
  // after, for the relaxation and drum runs' own scores to count in the
  // campaign's nrmse; before, for the contact laws' footprint notes, which
  // the rescoring would otherwise replace on a held-out experiment by
  // Score's own note.
  enum class Rescoring { none, after_findings, before_findings } rescoring = Rescoring::none;
};

// The finding about experiment `index` in `findings`, added when missing.
inline ExperimentFinding& FindingOf(std::vector<ExperimentFinding>& findings, std::size_t index) {
  for (ExperimentFinding& f : findings)
    if (f.index == index) return f;
  findings.push_back({});
  findings.back().index = index;
  return findings.back();
}

// p's entry in a state.
inline ParamEstimate EstimateOf(const ParameterState& s, model::P p) {
  const std::size_t k = model::Idx(p);
  return {p, s.value[k], s.std[k], s.free[k], s.identified[k], s.at_bound[k]};
}

// Writes estimates and correlations into a state.
inline void Write(const std::vector<ParamEstimate>& params, const std::vector<Correlation>& correlations,
                  ParameterState& s) {
  for (const ParamEstimate& e : params) {
    const std::size_t k = model::Idx(e.param);
    s.value[k] = e.value;
    s.std[k] = e.std;
    s.free[k] = e.free;
    s.identified[k] = e.identified;
    s.at_bound[k] = e.at_bound;  // MarkRegistryBounds: never identified then
  }
  for (const Correlation& c : correlations)
    s.correlation(static_cast<Eigen::Index>(model::Idx(c.a)), static_cast<Eigen::Index>(model::Idx(c.b))) = c.rho;
}

}  // namespace mcswift::fit
