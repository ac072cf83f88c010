// Lateral relaxation (MODEL.md section 7). Per run, a Ceres fit of
// Fy(x) = Fy_ss + (Fy_nl - Fy_ss) exp(-(x - x0)/sigma_y) with x0 free; a run
// that does not travel 1.5 sigma_y past x0, or whose sigma_y has a relative
// standard deviation above 30 %, is reported "sigma not identifiable" and
// kept out of the laws. Then the length laws over the runs' sigma_y: the
// baseline PTY1/PTY2 law and the camber_relaxation law, both fitted to the
// runs' sigma_y weighted by their standard deviations and compared by BIC
// (chi^2 + k ln n); the one of the chosen model goes into the parameters. Fy_nl of each run is checked against the static model at
// the run's load and camber (load case Z); a mismatch is noted.
#pragma once

#include <string>
#include <vector>

#include "fit/measurements.h"
#include "fit/stage.h"
#include "model/relaxation.h"

namespace mcswift::fit {

struct RelaxationOptions {
  // Simulation: PTY1, PTY2, p_tyg stay at the state's values; each run's
  // own Fy_ss, Fy_nl, x0 and sigma_y are still fitted and the law scored.
  bool hold_tyre = false;
  Progress progress;
};

// The common disturbance of an uneven plank (plank_unevenness), estimated
// jointly over the fitted runs with each run's own Fy_ss, Fy_nl, x0 and
// sigma_y: the B-spline's coefficients at the resolution BIC chose, the
// disturbance sampled along the plank, and its rms about the mean over the
// stretch every run crosses.
struct PlankProfile {
  model::PlankGrid grid;               // size 0: not fitted
  std::vector<double> coefficients;    // N, the B-spline's
  std::vector<double> x, fy, fy_std;   // m, N: the disturbance sampled along the stretch it covers
  double rms = 0, rms_std = 0;         // N
  double lo = 0, hi = 0;               // m: the stretch of the rms
  int dof = 0;                         // free parameters it adds (coefficients - 1)
  int runs = 0;                        // runs it was estimated over
};

struct RelaxationReport {
  int runs = 0, usable = 0;                 // runs, and runs whose sigma_y is identifiable
  double bic_baseline = 0, bic_camber = 0;  // BIC of the PTY1/PTY2 and camber_relaxation laws
  double bic_physical = 0;                  // BIC of sigma_y = C_Falpha/c_ch(g)
  double physical_pky1 = 0, physical_pky2 = 0;  // its C_Falpha coefficients
  std::string physical_source;  // "base property file" or "PKY1, PKY2 fitted"
  std::string preferred;        // "baseline", "camber_relaxation" or "physical" (least BIC)
  PlankProfile plank;           // with plank_unevenness on
};

// The law of the state's model (PTY1, PTY2 and, with camber_relaxation,
// p_tyg), each run's estimates, notes and score against the law. Campaigns
// without relaxation runs give nothing.
struct RelaxationFit : StageOutput {
  RelaxationReport report;
};

RelaxationFit FitRelaxation(const Measurements& m, const RelaxationOptions& o, const ParameterState& state);

}  // namespace mcswift::fit
