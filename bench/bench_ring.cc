// The rigid ring on the drum (not pass/fail): one 0.2 s drum cleat run at
// 50 km/h, 10 kHz output, CVODE BDF, linear slip stiffnesses and the Magic
// Formula. Goal: >= 50 x real time, i.e. < 4 ms.
#include <benchmark/benchmark.h>

#include <optional>

#include "model/drum_contact.h"
#include "sim/drum.h"

namespace {

using namespace mcswift;

// Args: slip forces (0 linear stiffnesses, 1 the Magic Formula of synth's
// truth tyre), integrator (0 CVODE BDF, 1 the fixed-step RK4 drum runs use).
void BM_DrumCleatRun(benchmark::State& state) {
  // The seed tyre at 1300 N and 10 deg (contact from the default parameters).
  const model::DrumSetup s =
      model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.1745, 50 / 3.6,
                           state.range(0) ? std::optional(model::TypicalMotorcycleFront()) : std::nullopt);
  sim::DrumCleat d;
  d.integrator.method = state.range(1) ? sim::IntegrateOptions::Method::rk4 : sim::IntegrateOptions::Method::bdf;
  sim::DrumRun r;
  for (auto _ : state) {
    r = sim::SimulateDrumCleat(model::SeedRing(), s.contact, s.tandem, d);
    benchmark::DoNotOptimize(r.fz.data());
  }
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["rhs"] = static_cast<double>(r.rhs_evals);
}
BENCHMARK(BM_DrumCleatRun)->Args({0, 1})->Args({1, 1})->Args({1, 0})->Unit(benchmark::kMillisecond);

// Where a run's time goes: its ~3500 road inputs (the tandem over the
// cleat) and as many ring derivatives.
void BM_RunRoadInputs(benchmark::State& state) {
  const model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.1745, 50 / 3.6);
  const model::Road road = model::Road::Cleat(0.006, 0.025);
  model::Tandem<double> t = s.tandem;
  t.ls *= sim::DrumCleat{}.TandemFactor();
  for (auto _ : state) {
    double acc = 0;
    for (int k = 0; k < 3500; ++k) acc += model::TandemEnvelope(t, road, -0.25 + s.contact.speed * 0.2 * k / 3500).w;
    benchmark::DoNotOptimize(acc);
  }
}
BENCHMARK(BM_RunRoadInputs)->Unit(benchmark::kMillisecond);

void BM_RunDerivatives(benchmark::State& state) {
  const model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.1745, 50 / 3.6);
  const auto k0 = model::PrepareContact(model::SeedRing(), s.contact);
  const auto f0 = model::StaticContactForces(s.contact, k0);
  double y[model::kRingStates] = {1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 1e-3, 0, 0, 0, 0, 0, 0, 1e-3, 1e-5}, dy[model::kRingStates];
  for (auto _ : state) {
    for (int k = 0; k < 3500; ++k) {
      y[0] += 1e-9;
      model::RingDerivative(model::SeedRing(), s.contact, y, model::RoadInput<double>{1e-3, -0.01}, dy, k0, f0);
    }
    benchmark::DoNotOptimize(dy[0]);
  }
}
BENCHMARK(BM_RunDerivatives)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
