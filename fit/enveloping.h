// The tandem parameters p_ae, p_be, c_e, p_ls from step and fixed-axle cleat
// runs (MODEL.md section 6), jointly over all runs: a derivative-free global
// search (NLopt) over the search domain with the exact max of the cam model,
// then a local least-squares polish (Ceres) with the smooth max, whose
// covariance gives the standard deviations. The contact length in ls = p_ls
// 2a comes from the contact-patch law at each run's load and camber (from
// footprints when the campaign has them, else the defaults), the radial law
// from the static fit. Since only ls = p_ls 2a enters, the standard
// deviation of p_ls includes the contact length's (from the footprint laws'
// covariance, when identified). docs/enveloping.md says why each choice.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fit/measurements.h"
#include "fit/stage.h"
#include "model/params.h"

namespace mcswift::fit {

// The global stage's search: the domain of p_ae, p_be, c_e, p_ls (default:
// the parameters' bounds, the motorcycle domain) and the NLopt algorithm
// ("crs2", "direct", "isres", "esch"; "none" skips the global stage and
// polishes from the start values).
struct EnvelopingSearch {
  std::array<double, 4> lower{}, upper{};  // all zero: the parameters' bounds
  std::string algorithm = "crs2";
  int max_evaluations = 500;
  int subsample = 4;      // the global stage uses every k-th sample
  unsigned seed = 1;      // NLopt's random stream
  double tau = 2e-5;      // m: width of the smooth max in the polish
};

struct EnvelopingOptions {
  EnvelopingSearch search;
  std::vector<model::P> fixed;  // tandem parameters held at their value in the state
  int threads = 1;
  Progress progress;

  bool IsFixed(model::P p) const { return Listed(fixed, p); }
};

struct EnvelopingReport {
  bool fitted = false;
  std::string algorithm;
  int evaluations = 0;
  double seconds = 0;                    // global stage
  std::array<double, 4> global_point{};  // where the global stage ended
  bool at_bound = false;  // a tandem parameter ended on the search domain's edge
  std::string message;
};

// The four tandem parameters (value, std, identified) and their correlations.
struct EnvelopingFit : StageOutput {
  EnvelopingReport report;
};

// On the radial law and the contact-length law of `state` (the static and
// contact-patch fits). Campaigns without steps or cleats give nothing (the
// report's `fitted` false).
EnvelopingFit FitEnveloping(const Measurements& m, const EnvelopingOptions& o, const ParameterState& state);

}  // namespace mcswift::fit
