// The drum fit's Jacobian (fit/drum_residual.h, DrumResidual; not
// pass/fail): the cost function the fit uses (one run in ceres::Jet through
// the RK4 integration for q, the start and the masses) against the one it
// used before, ceres::NumericDiffCostFunction<DrumResidual, CENTRAL, ...>
// with a relative step of 1e-4 (2 double runs per parameter). One 0.2 s run
// at 10 kHz, 1300 N, 10 deg camber (fy fitted), 50 km/h, its residual
// springs following the ring, measured with the seed
// ring and evaluated 5 % off it. Args: slip forces (0 linear stiffnesses, 1
// the Magic Formula), blocks differentiated (0 the start alone, as in the
// timing pass; 1 q and the start; 2 q, the start and the masses). Before
// the benchmarks it prints how closely the two Jacobians agree.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "fit/drum_residual.h"
#include "model/drum_contact.h"

namespace {

using namespace mcswift;

// The residuals in double, for ceres's central differences (which would
// call DrumResidual's own Evaluate, a CostFunction's, with four blocks).
struct DoubleResiduals {
  fit::DrumResidual f;
  bool operator()(const double* q, const double* start, const double* mass, const double* law, double* r) const {
    return f(q, start, mass, law, r);
  }
};

struct DrumCase {
  fit::DrumMeasurement run;
  std::array<double, 8> q{};
  double start = 0;
  std::array<double, 3> mass{};
  std::array<double, 2> law{};
  std::unique_ptr<ceres::CostFunction> autodiff, numeric;
  int m = 0;
  std::array<const double*, 4> Params() const { return {q.data(), &start, mass.data(), law.data()}; }
};

std::unique_ptr<DrumCase> MakeCase(bool magic_formula) {
  auto c = std::make_unique<DrumCase>();
  const model::ParamVector x = model::DefaultParams();
  const double speed = 50 / 3.6, camber = 0.1745;
  const std::optional<model::MagicFormula> mf =
      magic_formula ? std::optional(model::TypicalMotorcycleFront()) : std::nullopt;
  const model::DrumSetup setup = model::MakeDrumSetup(x, model::Switches{}, 1300, camber, speed, mf);
  fit::DrumMeasurement& run = c->run;
  run.contact = setup.contact;
  run.tandem = setup.tandem;
  run.source = {x, model::Switches{}, 1300, speed, 0, mf, {}};
  const model::RingParams<double> seed = model::SeedRing();
  const sim::DrumRun s = fit::SimulateDrumRun(run, seed, run.cleat.start);
  run.fx = s.fx;
  run.fy = s.fy;
  run.fz = s.fz;
  for (int k = 0; k < 8; ++k) c->q[static_cast<std::size_t>(k)] = 1.05 * (seed.*fit::kRingFitted[k].field);
  for (int k = 0; k < 3; ++k) c->mass[static_cast<std::size_t>(k)] = seed.*fit::kRingMasses[k].field;
  c->start = run.cleat.start + 2 * speed / run.cleat.fs;
  const fit::DrumWeights w{1 / 3.0, 1 / 3.0, 1 / 5.0};
  c->autodiff.reset(fit::DrumResidual::Create(run, seed, w, true, false));
  c->m = fit::DrumResidual::NumResiduals(run, true);
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-4;
  using Numeric = ceres::NumericDiffCostFunction<DoubleResiduals, ceres::CENTRAL, ceres::DYNAMIC, 8, 1, 3, 2>;
  c->numeric = std::make_unique<Numeric>(new DoubleResiduals{fit::DrumResidual(run, seed, w, true, false)},
                                         ceres::TAKE_OWNERSHIP, c->m, nd);
  return c;
}

// Residuals and the Jacobians of the blocks asked (Args' second), row-major.
struct Jacobians {
  std::vector<double> r, q, start, mass;
  explicit Jacobians(int m) : r(m), q(8 * m), start(m), mass(3 * m) {}
  std::array<double*, 4> Pointers(int blocks) {
    return {blocks >= 1 ? q.data() : nullptr, start.data(), blocks >= 2 ? mass.data() : nullptr, nullptr};
  }
};

// Column by column |J_ad - J_cd| / |J_cd| (2-norms).
void ReportAgreement() {
  static const char* const kNames[12] = {"f_xz",    "f_y",    "f_gp", "f_theta", "zeta_xz", "zeta_y",
                                         "zeta_gp", "zeta_theta", "start", "m_b",  "I_bx",   "I_by"};
  for (int mf = 0; mf < 2; ++mf) {
    std::printf("%s slip forces:\n", mf ? "Magic Formula" : "linear");
    const std::unique_ptr<DrumCase> c = MakeCase(mf != 0);
    Jacobians a(c->m), n(c->m);
    c->autodiff->Evaluate(c->Params().data(), a.r.data(), a.Pointers(2).data());
    c->numeric->Evaluate(c->Params().data(), n.r.data(), n.Pointers(2).data());
    const auto col = [&](const Jacobians& j, int k) {
      Eigen::VectorXd v(c->m);
      for (int i = 0; i < c->m; ++i)
        v(i) = k < 8 ? j.q[static_cast<std::size_t>(8 * i + k)]
               : k == 8 ? j.start[static_cast<std::size_t>(i)]
                        : j.mass[static_cast<std::size_t>(3 * i + k - 9)];
      return v;
    };
    double worst = 0;
    for (int k = 0; k < 12; ++k) {
      const Eigen::VectorXd ad = col(a, k), cd = col(n, k);
      const double gap = (ad - cd).norm() / cd.norm();
      worst = std::max(worst, gap);
      std::printf("  column %-10s |J| %.4e  relative difference %.3e\n", kNames[k], cd.norm(), gap);
    }
    const Eigen::Map<const Eigen::VectorXd> ra(a.r.data(), c->m), rn(n.r.data(), c->m);
    std::printf("  max column relative difference %.3e; residuals (Jet .a vs double) %.3e\n", worst,
                (ra - rn).norm() / rn.norm());
  }
  std::fflush(stdout);
}

void BM_Residual(benchmark::State& state) {
  const std::unique_ptr<DrumCase> c = MakeCase(state.range(0) != 0);
  std::vector<double> r(static_cast<std::size_t>(c->m));
  for (auto _ : state) {
    c->autodiff->Evaluate(c->Params().data(), r.data(), nullptr);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_Residual)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void Jacobian(benchmark::State& state, bool autodiff) {
  const std::unique_ptr<DrumCase> c = MakeCase(state.range(0) != 0);
  Jacobians j(c->m);
  const ceres::CostFunction& f = autodiff ? *c->autodiff : *c->numeric;
  for (auto _ : state) {
    f.Evaluate(c->Params().data(), j.r.data(), j.Pointers(static_cast<int>(state.range(1))).data());
    benchmark::DoNotOptimize(j.r.data());
  }
}
void BM_JacobianCentral(benchmark::State& state) { Jacobian(state, false); }
void BM_JacobianAutodiff(benchmark::State& state) { Jacobian(state, true); }
BENCHMARK(BM_JacobianCentral)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JacobianAutodiff)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// The ratio within one benchmark: each iteration times one autodiff and one
// central Jacobian back to back (alternating which goes first), so a
// machine shared with other jobs slows both alike.
void BM_AutodiffOverCentral(benchmark::State& state) {
  const std::unique_ptr<DrumCase> c = MakeCase(state.range(0) != 0);
  Jacobians j(c->m);
  const int blocks = static_cast<int>(state.range(1));
  double central = 0, autodiff = 0;
  bool autodiff_first = false;
  const auto timed = [&](const ceres::CostFunction& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f.Evaluate(c->Params().data(), j.r.data(), j.Pointers(blocks).data());
    benchmark::DoNotOptimize(j.r.data());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  for (auto _ : state) {
    autodiff_first = !autodiff_first;
    if (autodiff_first) autodiff += timed(*c->autodiff);
    central += timed(*c->numeric);
    if (!autodiff_first) autodiff += timed(*c->autodiff);
  }
  state.counters["autodiff_ms"] = benchmark::Counter(1e3 * autodiff, benchmark::Counter::kAvgIterations);
  state.counters["central_ms"] = benchmark::Counter(1e3 * central, benchmark::Counter::kAvgIterations);
  state.counters["ratio"] = autodiff / central;
}
BENCHMARK(BM_AutodiffOverCentral)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  ReportAgreement();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
