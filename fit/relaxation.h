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

#include "fit/static_fit.h"

namespace mcswift::fit {

void FitRelaxation(const Measurements& m, const FitOptions& o, FitResult& r);

}  // namespace mcswift::fit
