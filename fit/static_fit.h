// The static identification: c_z0, c_z1, c_y, b_s, c_s (R0 when asked) from
// static_load experiments and BREFF/DREFF/FREFF from rolling_radius, jointly,
// for any chosen model. Returns a report; never throws for non-convergence.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fit/measurements.h"
#include "fit/residuals.h"
#include "fit/stage.h"
#include "model/extensions.h"
#include "model/params.h"

namespace mcswift::fit {

enum class Loss { none, huber, cauchy };

// The static fit's settings. In a campaign fit (pipeline/fit_campaign.h)
// its model, fixed, also_free, threads and progress are every stage's.
struct StaticOptions {
  model::ExtensionSet model = model::ExtensionSet::All();
  std::vector<model::P> fixed;      // held at their start value
  std::vector<model::P> also_free;  // free although fixed by default (R0)
  std::optional<model::ParamVector> start;
  Loss loss = Loss::none;
  int max_iterations = 200;
  int threads = 1;
  Progress progress;
  bool verbose = false;  // also report every solver iteration through `progress`

  bool IsFixed(model::P p) const { return Listed(fixed, p); }
};

// The static solver's report.
struct StaticReport {
  bool converged = false;
  bool usable = false;
  std::string message;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  int num_residuals = 0;
  double sigma_scale = 1;  // sqrt(2 cost / (n - p)) applied to the covariance
  // Correlated residuals: the pooled lag-1 autocorrelation rho of the static
  // channels' residuals along each run, and the factor (1 + rho) / (1 - rho)
  // (1 for rho <= 0) the covariance is multiplied by besides sigma_scale^2:
  // an AR(1) residual carries that many times fewer independent samples.
  double residual_autocorrelation = 0;
  double std_inflation = 1;  // sqrt of that factor: what the stds are multiplied by
  ChannelScales scales;
  std::vector<double> position_values;   // recorded value of each circumferential position
  std::vector<double> position_factors;  // fitted stiffness factor per position (mean 1)
};

// The first stage: the whole parameter state the later stages build on (the
// static parameters fitted, every other at its start value), every
// experiment scored with it, and the solver's report.
struct StaticFit {
  ParameterState state;
  std::vector<ExperimentScore> experiments;
  double nrmse = 0;  // mean nrmse of the fitted static_load and rolling_radius experiments
  StaticReport report;
};

StaticFit FitStatic(const Measurements& m, const StaticOptions& options);

// A channel's score from its residuals (model - measured) and measured
// values: rms, and nrmse = rms / range, the range of the measured channel
// unless given (footprints: the campaign's range, one print has none).
ChannelScore MakeChannel(const std::string& name, const std::vector<double>& residual,
                         const std::vector<double>& measured, const std::vector<double>& abscissa = {},
                         const std::string& abscissa_name = "",
                         double range = std::numeric_limits<double>::quiet_NaN());

// An experiment's nrmse: the root mean square of its channels' nrmse.
double CombinedNrmse(const std::vector<ChannelScore>& channels);

// The same over the channels that carry a signal: whose measured values
// scatter by more than kSignalToNoise times their noise (RobustNoise, from
// their second differences; channels of fewer than 8 samples count). A
// channel that is noise alone (the Fy and Mx of a static loop at camber 0,
// the Fy of a drum run at camber 0) has an nrmse of about 0.2 whatever the
// model, which would dilute any model's gain on the others. NaN when no
// channel carries one.
inline constexpr double kSignalToNoise = 3.0;
double SignalNrmse(const std::vector<ChannelScore>& channels);

// Whether the channel's measured values scatter by more than kSignalToNoise
// times their own noise (true when too short to tell): SignalNrmse's rule.
bool CarriesSignal(const ChannelScore& c);

// Scores every experiment of m with the given parameters and model, and the
// circumferential position factors of a fit (empty: all positions alike).
std::vector<ExperimentScore> Score(const Measurements& m, const model::ParamVector& x,
                                   const model::ExtensionSet& ext,
                                   const std::vector<double>& position_factors);

}  // namespace mcswift::fit
