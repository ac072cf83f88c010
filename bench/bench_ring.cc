// The rigid ring on the drum (not pass/fail): one 0.2 s drum cleat run at
// 50 km/h, 10 kHz output, CVODE BDF. Goal: >= 50 x real time, i.e. < 4 ms.
#include <benchmark/benchmark.h>

#include "sim/drum.h"

namespace {

using namespace mcswift;

void BM_DrumCleatRun(benchmark::State& state) {
  model::RingContact c;
  c.speed = 50 / 3.6;
  c.radius = 0.29;
  c.fz0 = 1300;
  c.camber = 0.1745;
  c.c_rz = 150e3;
  c.c_kappa = 25e3;
  c.c_alpha = 15e3;
  c.c_gamma = 1.2e3;
  const model::Tandem<double> t{1.8 * 0.299, 1.0 * 0.299, 1.34, 0.74 * 0.104};
  for (auto _ : state) {
    const sim::DrumRun r = sim::SimulateDrumCleat(model::SeedRing(), c, t, sim::DrumCleat{});
    benchmark::DoNotOptimize(r.fz.data());
  }
}
BENCHMARK(BM_DrumCleatRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
