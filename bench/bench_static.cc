// Benchmarks of the static model and fit (not part of pass/fail). Figures and
// the command that reproduces them are in docs/performance.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <string>

#include "data/campaign.h"
#include "fit/measurements.h"
#include "fit/manifold.h"
#include "fit/residuals.h"
#include "fit/static_fit.h"
#include "pipeline/campaign.h"

namespace {

using namespace mcswift;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

fit::StaticSample Sample(model::LoadCase lc) {
  fit::StaticSample s;
  s.load_case = lc;
  s.camber = 15 * kDeg;
  s.hub_height = 0.05;
  s.axle_height_or_deflection = 0.27;
  s.fz = 1500;
  s.fy = -60;
  s.has_mx = true;
  s.mx = 4;
  return s;
}

// One static model evaluation (axle height -> deflection -> Fy, Fz, Mx) in double.
void BM_StaticModelPoint(benchmark::State& state) {
  const model::ParamVector x = model::DefaultParams();
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  fit::StaticSample s = Sample(static_cast<model::LoadCase>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    const auto y = fit::Predict(model::Unpack(x.data()), sw, s, 1.0);
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_StaticModelPoint)->Arg(0)->Arg(1)->Arg(2);

// One residual with its full Jacobian (autodiff), as the solver calls it.
void BM_StaticResidualWithJacobian(benchmark::State& state) {
  const fit::StaticBlock x = fit::GatherStatic(model::DefaultParams());
  std::array<double, fit::kPositionBlock> e{};
  std::unique_ptr<ceres::CostFunction> cf(fit::StaticLoadResidual::Create(
      Sample(model::LoadCase::Z), model::Switches::From(model::ExtensionSet::All()), {}, 3));
  double r[3], j0[3 * model::kNumStaticParams], j1[3 * fit::kPositionBlock];
  double* jac[] = {j0, j1};
  const double* params[] = {x.data(), e.data()};
  for (auto _ : state) {
    cf->Evaluate(params, r, jac);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_StaticResidualWithJacobian);

// The full static fit of the demo campaign on one thread (load excluded).
void BM_FitDemoCampaign(benchmark::State& state) {
  const data::Campaign c = data::LoadCampaign(MCSWIFT_DEMO_CAMPAIGN, {});
  const fit::Measurements m = pipeline::FromCampaign(c);
  fit::StaticOptions o;
  o.model = state.range(0) ? model::ExtensionSet::All() : model::ExtensionSet::Baseline();
  o.threads = 1;
  for (auto _ : state) {
    const fit::StaticFit r = fit::FitStatic(m, o);
    benchmark::DoNotOptimize(r.report.final_cost);
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["peak_rss_MiB"] = static_cast<double>(u.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_FitDemoCampaign)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_LoadDemoCampaign(benchmark::State& state) {
  for (auto _ : state) {
    const data::Campaign c = data::LoadCampaign(MCSWIFT_DEMO_CAMPAIGN, {});
    benchmark::DoNotOptimize(c.experiments.size());
  }
}
BENCHMARK(BM_LoadDemoCampaign)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
