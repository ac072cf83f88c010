// The rigid ring on the drum (not pass/fail): one 0.2 s drum cleat run at
// 50 km/h, 10 kHz output, CVODE BDF. Goal: >= 50 x real time, i.e. < 4 ms.
#include <benchmark/benchmark.h>

#include "model/drum_contact.h"
#include "sim/drum.h"

namespace {

using namespace mcswift;

void BM_DrumCleatRun(benchmark::State& state) {
  // The seed tyre at 1300 N and 10 deg (contact from the default parameters).
  const model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.1745, 50 / 3.6);
  for (auto _ : state) {
    const sim::DrumRun r = sim::SimulateDrumCleat(model::SeedRing(), s.contact, s.tandem, sim::DrumCleat{});
    benchmark::DoNotOptimize(r.fz.data());
  }
}
BENCHMARK(BM_DrumCleatRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
