#include "fit/campaign_fit.h"

#include <Eigen/Core>

#include <limits>

#include "fit/enveloping.h"
#include "fit/relaxation.h"
#include "fit/ring_fit.h"

namespace mcswift::fit {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

FitResult FitCampaign(const Measurements& m, const FitOptions& o) {
  FitResult r = FitStatic(m, o);
  FitContactLaws(m, o, r);
  FitEnveloping(m, o, r);
  FitRelaxation(m, o, r);
  FitDrumRuns(m, o, r);
  return r;
}

FitResult SimulateCampaign(const Measurements& m, const model::ParamVector& x, FitOptions o) {
  o.hold_tyre = true;
  FitResult r;
  r.model = o.model;
  r.value = x;
  r.std.fill(kNaN);
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, kNaN);
  r.experiments = Score(m, x, o.model, {});
  r.footprint_repeatability = FootprintRepeatability(m);
  FitRelaxation(m, o, r);
  FitDrumRuns(m, o, r);
  Rescore(m, r);
  r.converged = true;
  r.message = "simulated: no tyre parameter fitted";
  return r;
}

}  // namespace mcswift::fit
