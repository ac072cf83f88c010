// Benchmarks of the tandem model and the enveloping fit (not pass/fail);
// docs/performance.md has the figures and the command.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "data/campaign.h"
#include "fit/enveloping.h"
#include "fit/measurements.h"
#include "model/params.h"
#include "model/tandem.h"
#include "synth/synth.h"
#include "pipeline/campaign.h"

namespace {

using namespace mcswift;

// One 2D tandem evaluation over a 0.5 m profile on a 1 mm grid: w and
// beta_y at 501 axle positions over a 10 x 25 mm cleat (seed motorcycle
// tandem, 2a = 0.12 m).
void BM_TandemProfile(benchmark::State& state) {
  const model::Tandem<double> t{1.8 * 0.299, 1.0 * 0.299, 1.34, 0.74 * 0.12};
  const model::Road road = model::Road::Cleat(0.01, 0.025);
  for (auto _ : state) {
    double acc = 0;
    for (int i = 0; i <= 500; ++i) {
      const model::Envelope<double> e = model::TandemEnvelope(t, road, -0.25 + 1e-3 * i);
      acc += e.w + e.beta_y;
    }
    benchmark::DoNotOptimize(acc);
  }
}
BENCHMARK(BM_TandemProfile)->Unit(benchmark::kMicrosecond);

// The full enveloping fit (global search + polish) of the synthetic seed
// campaign: 9 steps (10/20/30 mm at 700/1300/2000 N) and 12 cleat runs.
void BM_EnvelopingFit(benchmark::State& state) {
  synth::Options o;
  o.seed = 5;
  o.experiments = {"step", "cleat_fixed_axle"};
  const auto dir = std::filesystem::temp_directory_path() / "mcswift-bench-enveloping";
  for (const auto& [rel, content] : synth::MakeCampaign(o)) {
    std::filesystem::create_directories((dir / rel).parent_path());
    std::ofstream(dir / rel, std::ios::binary) << content;
  }
  const fit::Measurements m = pipeline::FromCampaign(data::LoadCampaign((dir / "campaign.yaml").string(), {}));
  std::filesystem::remove_all(dir);
  for (auto _ : state) {
    fit::ParameterState s;
    s.model = model::ExtensionSet::All();
    s.value = model::DefaultParams();
    s.std.fill(0);
    s.correlation = Eigen::MatrixXd::Zero(model::kNumParams, model::kNumParams);
    const fit::EnvelopingFit f = fit::FitEnveloping(m, fit::EnvelopingOptions{}, s);
    benchmark::DoNotOptimize(f.params);
  }
}
BENCHMARK(BM_EnvelopingFit)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
