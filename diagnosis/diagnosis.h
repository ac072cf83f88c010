// The diagnosis (`mcswift diagnose`): what the baseline (MF-Swift 6.0-like)
// gets wrong, which catalogued mechanism is missing, and what switching it on
// gains on data the fit did not see.
//
// 1. Fit the baseline to the non-holdout experiments.
// 2. Residual structure per experiment type and channel: nrmse, bias, and the
//    trend of the experiments' nrmse against the operating variables (camber,
//    load, load case, obstacle height) with a permutation p-value.
// 3. Forward selection over the catalogue, tyre mechanisms and rig artefacts
//    alike (an artefact is a nuisance model with its own parameters; kept,
//    it is listed apart from the causes): every entry the campaign can
//    reveal (its `revealed_by` types present at camber) is switched on in
//    turn and refitted; each candidate is scored by fit nrmse, held-out nrmse
//    (holdout experiments, else k-fold over the experiments; each over the
//    channels that carry a signal, fit::SignalNrmse), and delta-BIC
//    of a chi^2 whose per-channel noise comes from the measurements
//    themselves (robust second differences of each sampled channel, the
//    pooled scatter of repeated footprints). A candidate is significant when
//    delta-BIC < -bic_threshold and it cuts the held-out nrmse of the
//    experiments that reveal it by min_holdout_gain, pooled or on one
//    channel of one experiment type while raising none by as much (evidence
//    where it acts, which another channel's misfit cannot mask); the best significant one
//    is kept and the search repeats until none is. When no single extension
//    is significant, the pairs of remaining ones that show in the same
//    experiment types are tried once.
//    Backward elimination then drops, one at a time, a kept entry that is
//    no longer significant on top of the others (an entry that stood in for
//    missing ones early, e.g. a camber offset mimicking the contour).
// 4. What remains: trends and residuals above the noise that the selected
//    model still shows ("unexplained"), and the extensions the campaign
//    cannot reveal ("not identifiable"), never a guessed cause.
// The findings' words are the report's (reports/findings.h).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fit/measurements.h"
#include "model/extensions.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::diagnosis {

struct Options {
  pipeline::CampaignOptions fit;  // settings of every refit; its `static_fit.model` is ignored
  int threads = 2;      // candidate refits run in parallel
  int folds = 3;        // k-fold over the experiments when none is held out
  double bic_threshold = 10.0;    // "very strong" evidence (Kass & Raftery)
  // Laws beyond the catalogue (parameter variations) after the catalogue's
  // selection; each is held to bic_threshold + 2 ln(number tested), the
  // Bonferroni correction in BIC's units.
  bool variations = true;
  double min_holdout_gain = 0.10;  // relative cut of the revealing experiments' held-out nrmse
  double trend_p = 0.01;           // a trend is reported below this p-value
  double noise_factor = 2.0;       // unexplained: residual rms above this times the noise
  unsigned seed = 1;               // permutation tests
  bool drum = true;  // after the selection, fit the rigid ring to the drum runs (baseline and selected model)
  std::string source;              // campaign file, for messages
  std::function<void(const std::string&)> progress;  // may be empty
};

struct Trend {
  std::string variable;  // camber, load, load_case, height ("" when none)
  double slope = 0;      // d(rms/noise)/d variable (per rad, per N, per case, per m): of the
                         // residual in units of the channel's noise, or of nrmse when unknown
  double p = 1;          // two-sided permutation p-value of the correlation
};

// Residual structure of one experiment type and channel (a group of
// experiments) under one model.
struct Discrepancy {
  std::string experiment;  // the group: "static_load", "step", ... (or an id for a lone experiment)
  std::string channel;
  double nrmse = 0;        // rms over the group's experiments
  double noise_nrmse = 0;  // what the measurement noise alone would give
  double bias = 0;         // mean of residual * sign(measured) / rms(measured): > 0 over-predicts |y|
  int experiments = 0;
  Trend trend;
  bool trend_significant = false;  // trend.p < Options::trend_p
  // Worth a finding: above noise_factor times the noise, or a significant
  // trend in a residual clearly above it (reports::DiscrepancySentence
  // says it in words).
  bool structured = false;
};

struct ModelScore {
  model::ExtensionSet model;
  pipeline::CampaignFit fit;   // on the non-holdout experiments
  double chi2 = 0;             // deviance over the fitted experiments (ChannelDeviance; chi^2 at the noise)
  int n = 0, k = 0;            // residuals in chi2, free identified parameters
  double bic = 0;
  double nrmse_fit = 0;        // mean nrmse of the fitted experiments
  double nrmse_holdout = 0;    // mean over types of the held-out experiments' nrmse (SignalNrmse)
  std::vector<double> holdout_by_experiment;  // per experiment of the campaign (NaN: not scored)
  // Per experiment, the held-out nrmse of each of its channels that carries
  // a signal (fit::CarriesSignal), by channel name (empty: not scored).
  std::vector<std::map<std::string, double>> holdout_channels;
  bool failed = false;
  std::string message;
};

struct Candidate {
  std::string extension;  // "a+b" for a pair
  std::vector<std::string> params;
  int step = 1;  // forward-selection round (1: against the baseline)
  double nrmse_fit = 0, nrmse_holdout = 0;
  double holdout_revealing_before = 0, holdout_revealing_after = 0;  // on the experiments that reveal it
  double delta_bic = 0, delta_chi2 = 0;
  int delta_k = 0;
  // Evidence per experiment type and channel ("static_load fz"): over the
  // revealing experiments' channels that carry a signal, the one whose
  // held-out nrmse (mean over the type's experiments) it cuts most and the
  // one it raises most, before -> after. A gain where the candidate acts
  // counts even when another channel's misfit dominates the pooled score.
  std::string channel_best, channel_worst;
  double channel_best_before = 0, channel_best_after = 0;
  double channel_worst_before = 0, channel_worst_after = 0;
  bool significant = false, failed = false;
  std::string message;
};

struct NotIdentifiable {
  std::string extension, reason;
};

// A rig artefact the selection kept: an effect of the rig or the
// measurement, reported apart from the tyre's mechanisms.
struct Artefact {
  std::string name;
  int candidate = -1;                    // the candidate that selected it
  std::vector<std::string> experiments;  // ids of the fitted experiments that reveal it
  // What it explains: the channels whose residual it cuts most, rms before -> after.
  std::string evidence;
};

// A law beyond the catalogue the selection kept (mechanism
// parameter_variation): parameter `parameter` varying with `with`.
struct VariationFound {
  model::Variation law;
  std::string parameter, with, form;  // "c_y", "fz" | "camber", "linear" | "quadratic"
  double coefficient = 0, coefficient_std = 0;  // relative change per unit of the condition
  std::string unit;                             // "1/N", "1/rad", ...
  int candidate = -1;                           // the candidate that selected it
};

struct Gain {
  double nrmse_before = 0, nrmse_after = 0, holdout_before = 0, holdout_after = 0;
};

struct Diagnosis {
  ModelScore baseline, final;
  std::vector<Discrepancy> discrepancies;  // under the baseline, worst first
  std::vector<Discrepancy> unexplained;    // under the final model
  std::vector<Candidate> candidates;
  std::vector<std::string> causes;  // selected tyre mechanisms, best first
  std::vector<int> cause_candidate;  // per cause, the candidate that selected it (a pair selects two)
  std::vector<Artefact> artefacts;   // selected rig artefacts, best first
  std::vector<VariationFound> variations;  // laws beyond the catalogue (at most one in this version)
  int variation_candidates = 0;      // how many were tested (the multiple-testing correction's count)
  // Kept by the forward selection but not significant once the others were
  // on (backward elimination): each judged, as a candidate, on top of the
  // selected model without it.
  std::vector<Candidate> dropped;
  std::vector<NotIdentifiable> not_identifiable;
  Gain gain;
  std::string validation;  // how the held-out nrmse was obtained
  // The baseline's parameter groups the campaign does not inform, each
  // "static contact (R0, c_z0, ...)": held at `held_at`'s values.
  std::vector<std::string> held;
  std::string held_at;  // "the base property file's values (FILE)" or "the defaults"
  int fitted_experiments = 0;  // in the selection
  int drum_runs = 0;           // left out of the selection
  bool drum_fitted = false;    // the ring fitted to them after it (Options::drum)
  // The diagnosis in sentences: reports::Findings.
};

// Throws data::InputError for a campaign that cannot be diagnosed: fewer
// than two fitted experiments, or every experiment held out.
Diagnosis Diagnose(const fit::Measurements& m, const Options& o);

// Residual structure of a fit (used for the baseline and the final model).
std::vector<Discrepancy> Discrepancies(const fit::Measurements& m, const pipeline::CampaignFit& r,
                                       const std::vector<std::vector<double>>& noise, const Options& o);


// What the selection's BIC sums per channel: -2 log-likelihood, less its
// constant, of n Gaussian residuals with sum of squares rss, their variance
// the measured noise sigma^2 or their own mean square where that is larger:
// rss / sigma^2 (the chi^2) while the residual is at the noise, n ln(rss /
// (n sigma^2)) + n above it. A model that misses something is judged
// against its own misfit, not against a noise far below it (whose chi^2
// gave delta-BICs of -1e8).
double ChannelDeviance(double rss, int n, double sigma);

// Two-sided permutation p-value of the Pearson correlation of x and y.
double PermutationP(const std::vector<double>& x, const std::vector<double>& y, unsigned seed,
                    int permutations = 1999);

}  // namespace mcswift::diagnosis
