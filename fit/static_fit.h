// The static identification: c_z0, c_z1, c_y, b_s, c_s (R0 when asked) from
// static_load experiments and BREFF/DREFF/FREFF from rolling_radius, jointly,
// for any chosen model. Returns a report; never throws for non-convergence.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fit/measurements.h"
#include "fit/residuals.h"
#include "model/extensions.h"
#include "model/params.h"

namespace mcswift::fit {

enum class Loss { none, huber, cauchy };

// The enveloping fit's global stage (fit/enveloping.h): the search domain of
// p_ae, p_be, c_e, p_ls (default: the parameters' bounds, the motorcycle
// domain) and the NLopt algorithm ("crs2", "direct", "isres", "esch"; "none"
// skips the global stage and polishes from the start values).
struct EnvelopingSearch {
  std::array<double, 4> lower{}, upper{};  // all zero: the parameters' bounds
  std::string algorithm = "crs2";
  int max_evaluations = 500;
  int subsample = 4;      // the global stage uses every k-th sample
  unsigned seed = 1;      // NLopt's random stream
  double tau = 2e-5;      // m: width of the smooth max in the polish
};

struct FitOptions {
  model::ExtensionSet model = model::ExtensionSet::All();
  std::vector<model::P> fixed;      // held at their start value
  std::vector<model::P> also_free;  // free although fixed by default (R0)
  std::optional<model::ParamVector> start;
  Loss loss = Loss::none;
  int max_iterations = 200;
  int threads = 1;
  std::function<void(const std::string&)> progress;  // one line per step, may be empty
  bool verbose = false;  // also report every solver iteration through `progress`
  EnvelopingSearch enveloping;
  bool fit_ring = true;  // drum runs: fit the rigid ring (else only the notch evidence)
  bool linear_slip = false;  // drum runs: linear slip stiffnesses even with a base file's Magic Formula
  // Simulation (`mcswift simulate`): every tyre parameter held at *start;
  // only each run's own nuisances are fitted (a relaxation run's Fy_ss,
  // Fy_nl and x0, a drum run's timing), never the tyre.
  bool hold_tyre = false;

  bool IsFixed(model::P p) const { return std::find(fixed.begin(), fixed.end(), p) != fixed.end(); }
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

// Repeated footprints of one condition (load and camber): the pooled
// within-condition standard deviation of a and b.
struct Repeatability {
  int conditions = 0;  // conditions with two or more prints
  int prints = 0;      // prints in those conditions
  double a = 0, b = 0; // m, NaN when no condition was repeated
};

struct FitResult {
  model::ExtensionSet model;
  model::ParamVector value{};
  model::ParamVector std{};  // NaN where not identified
  std::array<bool, model::kNumParams> free{};
  std::array<bool, model::kNumParams> identified{};
  Eigen::MatrixXd correlation;  // kNumParams square, NaN where not identified
  bool converged = false;
  bool usable = false;
  std::string message;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  int num_residuals = 0;
  double sigma_scale = 1;  // sqrt(2 cost / (n - p)) applied to the covariance
  ChannelScales scales;
  std::vector<double> position_values;   // recorded value of each circumferential position
  std::vector<double> position_factors;  // fitted stiffness factor per position (mean 1)
  std::vector<ExperimentScore> experiments;
  double nrmse = 0;  // mean experiment nrmse over the fitted experiments
  Repeatability footprint_repeatability;
  struct Enveloping {
    bool fitted = false;
    std::string algorithm;
    int evaluations = 0;
    double seconds = 0;                          // global stage
    std::array<double, 4> global_point{};        // where the global stage ended
    bool at_bound = false;  // a tandem parameter ended on the search domain's edge
    std::string message;
  } enveloping;
  struct Relaxation {
    int runs = 0, usable = 0;          // runs, and runs whose sigma_y is identifiable
    double bic_baseline = 0, bic_camber = 0;  // BIC of the PTY1/PTY2 and camber_relaxation laws
    double bic_physical = 0;           // BIC of sigma_y = C_Falpha/c_ch(g)
    double physical_pky1 = 0, physical_pky2 = 0;  // its C_Falpha coefficients
    std::string physical_source;       // "base property file" or "PKY1, PKY2 fitted"
    std::string preferred;             // "baseline", "camber_relaxation" or "physical" (least BIC)
  } relaxation;
  // The tandem length per drum run from the obstacle filter's notch
  // (f = V / (2 ls)), and its growth with camber fitted as
  // ls(g) / ls(0) = 1 + q_ag1 |g| + q_ag2 g^2: evidence for
  // camber_contact_length from drum data alone.
  struct DrumNotch {
    int runs = 0;       // runs with a notch
    double ls0 = 0;     // m, mean over the camber-0 runs (drum length, after the 85 % factor)
    double q_ag1 = 0, q_ag2 = 0, q_ag1_std = 0, q_ag2_std = 0;
    bool fitted = false;  // needs three distinct camber magnitudes including 0
    bool sets_contact_length = false;  // q_ag1/q_ag2 started from it and fitted with the ring (no footprints)
  } drum_notch;
};

FitResult FitStatic(const Measurements& m, const FitOptions& options);

// A channel's score from its residuals (model - measured) and measured
// values: rms, and nrmse = rms / range, the range of the measured channel
// unless given (footprints: the campaign's range, one print has none).
ChannelScore MakeChannel(const std::string& name, const std::vector<double>& residual,
                         const std::vector<double>& measured, const std::vector<double>& abscissa = {},
                         const std::string& abscissa_name = "",
                         double range = std::numeric_limits<double>::quiet_NaN());

// An experiment's nrmse: the root mean square of its channels' nrmse.
double CombinedNrmse(const std::vector<ChannelScore>& channels);

// Scores every experiment again with r's parameters, keeping the estimates
// and notes earlier fits attached, and recomputes r.nrmse.
void Rescore(const Measurements& m, FitResult& r);

// Scores every experiment of m with the given parameters and model, and the
// circumferential position factors of a fit (empty: all positions alike).
std::vector<ExperimentScore> Score(const Measurements& m, const model::ParamVector& x,
                                   const model::ExtensionSet& ext,
                                   const std::vector<double>& position_factors);

}  // namespace mcswift::fit
