#include "fit/ring_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <tuple>

#include "fit/covariance.h"
#include "fit/drum_residual.h"
#include "fit/modal.h"
#include "fit/static_fit.h"
#include "model/drum_contact.h"

namespace mcswift::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool Cambered(const DrumMeasurement& r) { return std::abs(r.contact.camber) > 1e-3; }

// The drum stage while it runs: the parameter state with what the stage has
// determined so far (the runs' contacts are built from it), which
// parameters those are, and the result it returns.
struct DrumWork {
  ParameterState state;
  std::vector<model::P> determined;
  DrumFit out;

  void Determine(model::P p) {
    if (!Listed(determined, p)) determined.push_back(p);
  }
};

// The free decay of a run's channel: from when the tandem's rear cam has
// left the cleat (start: the cleat's fitted position at t = 0); empty when
// too short for harminv.
std::vector<double> FreeDecay(const DrumMeasurement& run, double start, const std::vector<double>& y) {
  const double ls = run.tandem.ls * run.cleat.TandemFactor();
  const double t_free = (run.cleat.cleat_length + 0.5 * ls + run.tandem.a_e - start) / run.contact.speed;
  const auto first = static_cast<std::size_t>(std::max(0.0, std::ceil(t_free * run.cleat.fs)));
  if (first + 64 > y.size()) return {};
  return {y.begin() + static_cast<std::ptrdiff_t>(first), y.end()};
}

struct LoadedMode {
  const char* channel;
  Mode mode;
};

// Per force channel, the strongest stable mode of the free decay between
// 20 and 300 Hz, refined, with its std: the loaded tyre's modes on the
// drum, which are not FREQ_* (MODEL.md section 8); the rig's mode (rig_hz
// > 0: fitted) left out.
std::vector<LoadedMode> LoadedModes(const DrumMeasurement& run, double start, double rig_hz) {
  std::vector<LoadedMode> out;
  for (const auto& [name, y] : {std::pair<const char*, const std::vector<double>*>{"fx", &run.fx},
                                {"fy", &run.fy},
                                {"fz", &run.fz}}) {
    if (name[1] == 'y' && !Cambered(run)) continue;
    const std::vector<double> decay = FreeDecay(run, start, *y);
    if (decay.empty()) continue;
    std::vector<Mode> modes = StableModes(decay, run.cleat.fs, 20, 300);
    // The rig's mode is not the tyre's, before and after the refinement
    // (which can slide onto it from a mode nearby).
    const auto rigs = [&](const Mode& m) { return rig_hz > 0 && std::abs(m.f / rig_hz - 1) < 0.05; };
    modes.erase(std::remove_if(modes.begin(), modes.end(), rigs), modes.end());
    const Mode* best = StrongestMode(modes);
    if (!best) continue;
    const std::vector<Mode> refined = RefineModes(decay, run.cleat.fs, {*best});
    if (refined.empty()) continue;
    const Mode& m = refined.front();
    // Only modes the record resolves: the refinement's stds well inside the
    // values (noise alone gives harminv "modes" with zeta ~ 0 +- zeta).
    if (!(m.f > 20 && m.f < 300) || !(m.f_std < 0.02 * m.f) || !(m.zeta_std < 0.5 * m.zeta) || rigs(m)) continue;
    out.push_back({name, m});
  }
  return out;
}

// The record's loaded modes (LoadedModes), each checked against the fitted
// model's run s of the same record: a mode the model's channel has too
// (within 3 of its stds or 3 %) is the tyre's, `<ch>_loaded_mode_f` /
// `_zeta`; one it lacks (a hub or rig mode, or a tyre mode the fit got
// wrong) is `<ch>_unexplained_mode_f` / `_zeta`, and the note says so.
void ModalEstimates(const DrumMeasurement& run, const sim::DrumRun& s, double start, double rig_hz,
                    std::vector<Estimate>& estimates, std::string& note) {
  std::string unexplained;
  for (const LoadedMode& lm : LoadedModes(run, start, rig_hz)) {
    const Mode& m = lm.mode;
    const std::vector<double>& simulated = lm.channel[1] == 'x' ? s.fx : lm.channel[1] == 'y' ? s.fy : s.fz;
    const std::vector<double> decay = s.ok ? FreeDecay(run, start, simulated) : std::vector<double>{};
    bool modelled = false;
    if (!decay.empty())
      for (const Mode& k : StableModes(decay, run.cleat.fs, 20, 300))
        modelled = modelled || std::abs(k.f - m.f) < std::max(3 * m.f_std, 0.03 * m.f);
    const std::string stem = std::string(lm.channel) + (modelled ? "_loaded_mode" : "_unexplained_mode");
    estimates.push_back({stem + "_f", m.f, m.f_std, "Hz"});
    estimates.push_back({stem + "_zeta", m.zeta, m.zeta_std, "-"});
    // A mode the record itself determines to worse than 1 % is not named
    // as missing from the model (seen: the wind-up at 191.7 +- 2.3 Hz in
    // the fy of a clean 10 deg run, the model's own run of the same tyre
    // not resolving it).
    if (!modelled && m.f_std < 0.01 * m.f) {
      char text[40];
      std::snprintf(text, sizeof text, "%s %s %.1f Hz", unexplained.empty() ? "" : ",", lm.channel, m.f);
      unexplained += text;
    }
  }
  if (!unexplained.empty())
    note += "; modes the model's tyre does not have:" + unexplained +
            " (a hub or rig mode? `mcswift diagnose` tests rig_resonance)";
}

// The obstacle notch of every run and the camber law of the tandem length
// it gives (linear least squares of ls(g)/ls(0) - 1 on |g| and g^2).
void NotchEvidence(const std::vector<DrumMeasurement>& runs, const std::vector<std::size_t>& index, DrumWork& w) {
  std::vector<double> ls(runs.size(), NAN);
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const DrumMeasurement& d = runs[j];
    const double ls_model = d.tandem.ls * d.cleat.TandemFactor();
    const double f = ObstacleNotch(d.fz, d.cleat.fs, d.contact.speed / (2 * ls_model));
    if (!std::isfinite(f)) continue;
    ls[j] = d.contact.speed / (2 * f);
    std::vector<Estimate>& estimates = FindingOf(w.out.experiments, index[j]).estimates;
    estimates.push_back({"notch_hz", f, NAN, "Hz"});
    estimates.push_back({"tandem_length", ls[j], NAN, "m"});
  }
  std::vector<std::size_t> with;  // runs with a notch
  std::set<long> cambers;          // their camber magnitudes, to 0.01 deg
  double ls0 = 0;
  int n0 = 0;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    if (!std::isfinite(ls[j])) continue;
    with.push_back(j);
    cambers.insert(std::lround(std::abs(runs[j].contact.camber) * 180 / kPi * 100));
    if (std::abs(runs[j].contact.camber) < 1e-3) ls0 += ls[j], ++n0;
  }
  DrumNotch& out = w.out.report;
  out.runs = static_cast<int>(with.size());
  if (n0 == 0) return;
  out.ls0 = ls0 / n0;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(with.size()), 2);
  Eigen::VectorXd b(A.rows());
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const double g = std::abs(runs[with[static_cast<std::size_t>(k)]].contact.camber);
    A.row(k) << g, g * g;
    b(k) = ls[with[static_cast<std::size_t>(k)]] / out.ls0 - 1;
  }
  if (cambers.size() < 3 || A.rows() < 4) return;
  const Eigen::Vector2d q = A.colPivHouseholderQr().solve(b);
  const double s2 = (A * q - b).squaredNorm() / static_cast<double>(A.rows() - 2);
  const Eigen::Matrix2d cov = (A.transpose() * A).inverse() * s2;
  out.q_ag1 = q(0);
  out.q_ag2 = q(1);
  out.q_ag1_std = std::sqrt(cov(0, 0));
  out.q_ag2_std = std::sqrt(cov(1, 1));
  out.fitted = true;
}

// Modal estimates of the free decays: the belt's vertical mode on the drum
// (belt spring and contact in parallel for the belt mass) is looked for
// within 25 % of where the start puts it; found, it moves the start of
// f_xz. The strongest mode of fz need not be that one (slip and lateral
// modes show in fz at camber). Returns the loaded frequency (0 if none).
double SeedVerticalFromLoadedMode(const std::vector<DrumMeasurement>& runs, model::RingParams<double>& start) {
  // The residual spring along the wheel's radial line (C axes' z).
  const model::RingContact& c0 = runs[0].contact;
  const model::PlaneStiffness<double> k = model::ResidualStiffness(start, c0);
  const model::YZ<double> n = model::RoadFromWheel(0.0, 1.0, c0.camber);
  const double radial = k.yy * n.y * n.y + 2 * k.yz * n.y * n.z + k.zz * n.z * n.z;
  const double c_rz = std::isfinite(radial) ? radial : c0.k_static.zz;
  const double predicted = std::sqrt(std::pow(2 * kPi * start.f_xz, 2) + c_rz / start.m_b) / (2 * kPi);
  double f_loaded = 0;
  int seen = 0;
  for (const DrumMeasurement& r : runs) {
    const std::size_t tail = r.fz.size() / 2;
    const std::vector<double> decay(r.fz.begin() + static_cast<std::ptrdiff_t>(tail), r.fz.end());
    std::vector<Mode> modes = StableModes(decay, r.cleat.fs, 0.75 * predicted, 1.25 * predicted);
    // Only modes whose natural frequency is in the band: harminv's band is
    // the damped frequency's, and a rig's 37 Hz mode in fz came back from a
    // 141-236 Hz search (the belt's start then fell to 20 Hz).
    modes.erase(std::remove_if(modes.begin(), modes.end(),
                               [&](const Mode& m) { return !(std::abs(m.f / predicted - 1) <= 0.25); }),
                modes.end());
    if (const Mode* best = StrongestMode(modes)) f_loaded += best->f, ++seen;
  }
  if (!seen) return 0;
  f_loaded /= seen;
  const double w2 = std::pow(2 * kPi * f_loaded, 2) - c_rz / start.m_b;
  if (w2 > 0) start.f_xz = std::sqrt(w2) / (2 * kPi);
  return f_loaded;
}

// The ring fit's parameter blocks and what is freed after the timing pass
// (Ceres holds pointers into the blocks: the struct never moves). The
// covariance orders the blocks by address: law, mass, q ascending, as the
// stack had them before this struct, keeps the stds to the last bit.
struct RingBlocks {
  double law[2];   // q_ag1, q_ag2
  double mass[3];  // held unless asked
  double q[8];
  std::vector<double> starts;
  std::vector<int> run_residuals;  // each run's number of residuals, in the order added
  std::array<bool, 3> free_mass{};
  bool any_mass = false;
  bool law_free = false;
  bool rig_on = false;
  double rig[5] = {};  // the rig's mode (kRigModeParams), with rig_on
  bool uneven_on = false;
  double uneven[4] = {};  // the drum's unevenness (kDrumUnevennessParams), with uneven_on
};

// The contact length's camber law (q_ag1, q_ag2) a run's contact was built with.
std::array<double, 2> LawOf(const DrumMeasurement& r) {
  return {r.source.x[model::Idx(model::P::q_ag1)], r.source.x[model::Idx(model::P::q_ag2)]};
}

// b's values from a ring (its frequencies, damping ratios and masses), the
// law and the drum artefacts, and which of them a fit frees.
void FillRingBlocks(const model::RingParams<double>& ring, const std::array<bool, 3>& free_mass, bool any_mass,
                    bool law_free, const std::array<double, 2>& law, const RigMode& rig, const DrumUnevenness& uneven,
                    RingBlocks& b) {
  for (int k = 0; k < 8; ++k) b.q[k] = ring.*kRingFitted[k].field;
  for (int k = 0; k < 3; ++k) b.mass[k] = ring.*kRingMasses[k].field;
  b.free_mass = free_mass;
  b.any_mass = any_mass;
  b.law_free = law_free;
  std::copy(law.begin(), law.end(), b.law);
  b.rig_on = rig.on;
  std::copy(rig.value.begin(), rig.value.end(), b.rig);
  b.uneven_on = uneven.on;
  std::copy(uneven.value.begin(), uneven.value.end(), b.uneven);
}

// Adds one residual block per run, its start bounded; returns the number of residuals.
int AddDrumResiduals(const std::vector<DrumMeasurement>& runs, const model::RingParams<double>& start, RingBlocks& b,
                     ceres::Problem& problem) {
  int n_res = 0;
  // Where the cleat was at t = 0 is a nuisance parameter of each run (the
  // record's timing against the cleat is never known to a sample).
  for (const DrumMeasurement& r : runs) b.starts.push_back(r.cleat.start);
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const DrumMeasurement& r = runs[j];
    DrumWeights w;
    w.fx = 1 / std::max(RobustNoise(r.fx), 1e-6);
    w.fz = 1 / std::max(RobustNoise(r.fz), 1e-6);
    w.fy = 1 / std::max(RobustNoise(r.fy), 1e-6);
    if (!r.mx.empty()) w.mx = 1 / std::max(RobustNoise(r.mx), 1e-9);
    if (!r.my.empty()) w.my = 1 / std::max(RobustNoise(r.my), 1e-9);
    if (!r.mz.empty()) w.mz = 1 / std::max(RobustNoise(r.mz), 1e-9);
    const bool use_fy = Cambered(r);
    n_res += DrumResidual::NumResiduals(r, use_fy);
    b.run_residuals.push_back(DrumResidual::NumResiduals(r, use_fy));
    std::vector<double*> blocks{b.q, &b.starts[j], b.mass, b.law};
    if (b.rig_on) blocks.push_back(b.rig);
    if (b.uneven_on) blocks.push_back(b.uneven);
    problem.AddResidualBlock(DrumResidual::Create(r, start, w, use_fy, b.law_free, b.rig_on, b.uneven_on), nullptr,
                             blocks);
    const double step = r.contact.speed / r.cleat.fs;  // one sample of travel
    problem.SetParameterLowerBound(&b.starts[j], 0, r.cleat.start - 20 * step);
    problem.SetParameterUpperBound(&b.starts[j], 0, r.cleat.start + 20 * step);
  }
  return n_res;
}

// The frequencies and masses are searched within a window about their
// start (the modal estimates or the seed's), a trust region against the
// other loaded modes, inside the registry's bounds.
constexpr double kStartWindowLow = 0.3, kStartWindowHigh = 3.0;

void BoundWithinWindow(ceres::Problem& problem, double* block, int i, model::P p) {
  const model::ParamSpec& spec = model::Spec(p);
  problem.SetParameterLowerBound(block, i, std::max(spec.lower, kStartWindowLow * block[i]));
  problem.SetParameterUpperBound(block, i, std::min(spec.upper, kStartWindowHigh * block[i]));
}

void BoundByRegistry(ceres::Problem& problem, double* block, int i, model::P p) {
  problem.SetParameterLowerBound(block, i, model::Spec(p).lower);
  problem.SetParameterUpperBound(block, i, model::Spec(p).upper);
}

// The masses not asked free held within their block (a subset manifold).
void HoldMassesNotFree(RingBlocks& b, ceres::Problem& problem) {
  std::vector<int> held;
  for (int i = 0; i < 3; ++i)
    if (!b.free_mass[static_cast<std::size_t>(i)]) held.push_back(i);
  if (!held.empty()) problem.SetManifold(b.mass, new ceres::SubsetManifold(3, held));
}

// Bounds every block; holds the masses and the law (freed after the timing pass when asked).
void BoundRingBlocks(RingBlocks& b, ceres::Problem& problem) {
  if (b.any_mass) {
    HoldMassesNotFree(b, problem);
    for (int i = 0; i < 3; ++i) BoundWithinWindow(problem, b.mass, i, kRingMasses[i].param);
  }
  problem.SetParameterBlockConstant(b.mass);
  BoundByRegistry(problem, b.law, 0, model::P::q_ag1);
  BoundByRegistry(problem, b.law, 1, model::P::q_ag2);
  problem.SetParameterBlockConstant(b.law);
  if (b.rig_on) {
    for (int i = 0; i < 5; ++i) BoundByRegistry(problem, b.rig, i, kRigModeParams[i]);
    problem.SetParameterBlockConstant(b.rig);
  }
  if (b.uneven_on) {
    for (int i = 0; i < 4; ++i) BoundByRegistry(problem, b.uneven, i, kDrumUnevennessParams[i]);
    problem.SetParameterBlockConstant(b.uneven);
  }
  for (int i = 0; i < 4; ++i) {
    BoundWithinWindow(problem, b.q, i, kRingFitted[i].param);
    BoundByRegistry(problem, b.q, 4 + i, kRingFitted[4 + i].param);
  }
}

// Leaves each frequency q[0..3] at the best point of two grids about it.
// Each frequency on a coarse grid about its start, the others held
// (coordinate search, cheap: one simulation per run and point): the
// yaw/camber mode has a wrong basin at a low, overdamped f_gp that a
// start 15 % off can fall into (seen with Magic Formula slip forces).
// A second, finer sweep: each frequency's best point depends on where
// the others are (seen: f_gp 99 Hz, zeta_gp 0.56 against 120 / 0.04 after
// one sweep that left f_y 15 % low).
void SweepFrequencies(ceres::Problem& problem, double* q, const std::array<bool, 8>& held) {
  for (const std::vector<double>& grid : {std::vector<double>{0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.4},
                                          std::vector<double>{0.9, 0.95, 1.0, 1.05, 1.1}})
    for (int k = 0; k < 4; ++k) {
      if (held[static_cast<std::size_t>(k)]) continue;
      const double centre = q[k];
      double best = std::numeric_limits<double>::infinity(), best_f = centre;
      for (double factor : grid) {
        q[k] = centre * factor;
        double cost = 0;
        problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
        if (cost < best) best = cost, best_f = q[k];
      }
      q[k] = best_f;
    }
}

// The cluster-sandwich covariance of `first` (one of b's blocks) with the
// runs as clusters (GroupSandwichCovariance), every other free block
// marginalised: a misfit that stays of one sign along a run, the mark of
// a contact that is not the data's, counts as one run's evidence, not as
// thousands of independent samples'.
std::vector<double> RunSandwich(ceres::Problem& problem, RingBlocks& b, double* first) {
  std::vector<double*> blocks{first};
  const auto add = [&](double* block) {
    if (block != first && !problem.IsParameterBlockConstant(block)) blocks.push_back(block);
  };
  add(b.q);
  for (double& s : b.starts) add(&s);
  if (b.any_mass) add(b.mass);
  if (b.law_free) add(b.law);
  if (b.rig_on) add(b.rig);
  if (b.uneven_on) add(b.uneven);
  return GroupSandwichCovariance(problem, blocks, b.run_residuals);
}

// Fills out's stds of the ring, the free masses, the free contact law (and the law
// itself) and the drum artefacts' blocks, each from its covariance (model-based or
// the runs' sandwich, the larger).
void RingStds(ceres::Problem& problem, const ceres::Solver::Summary& summary, RingBlocks& b, int n_res,
              RingFit& out) {
  const double s2 = std::max(1.0, 2 * summary.final_cost / std::max(1, n_res - 8));
  // A block's covariance: the model-based one scaled by s2, or the runs'
  // sandwich where that is larger (RunSandwich); empty when not usable.
  const auto covariance = [&](double* block, int n) {
    std::vector<double> c = summary.IsSolutionUsable() ? BlockCovariance(problem, block, n) : std::vector<double>{};
    for (double& v : c) v *= s2;
    if (!c.empty()) c = LargerOfTheTwo(c, RunSandwich(problem, b, block), static_cast<std::size_t>(n));
    return c;
  };
  const std::vector<double> c = covariance(b.q, 8);
  for (int i = 0; i < 8; ++i)
    out.std[static_cast<std::size_t>(i)] =
        c.empty() || out.held[static_cast<std::size_t>(i)] ? NAN : std::sqrt(c[i * 9]);
  out.mass_std.fill(NAN);
  if (b.any_mass) {
    const std::vector<double> cm = covariance(b.mass, 3);
    for (std::size_t i = 0; i < 3; ++i)
      if (b.free_mass[i] && !cm.empty()) out.mass_std[i] = std::sqrt(cm[i * 4]);
  }
  const auto on_bound = [&](const double* block, int i) {
    return OnBound(block[i], problem.GetParameterLowerBound(block, i), problem.GetParameterUpperBound(block, i));
  };
  for (int i = 0; i < 8; ++i) out.at_bound[static_cast<std::size_t>(i)] = on_bound(b.q, i);
  for (int i = 0; i < 3; ++i)
    out.mass_at_bound[static_cast<std::size_t>(i)] = b.any_mass && b.free_mass[static_cast<std::size_t>(i)] && on_bound(b.mass, i);
  out.contact_law = {b.law[0], b.law[1]};
  out.contact_law_std.fill(NAN);
  if (b.law_free) {
    const std::vector<double> cl = covariance(b.law, 2);
    for (std::size_t i = 0; i < 2 && !cl.empty(); ++i) out.contact_law_std[i] = std::sqrt(cl[i * 3]);
  }
  // A rig artefact's block fitted: its stds and bounds.
  const auto artefact = [&](bool on, double* block, auto& stds, auto& at_bound) {
    const int n = static_cast<int>(stds.size());
    stds.fill(NAN);
    if (!on || problem.IsParameterBlockConstant(block)) return;
    for (int i = 0; i < n; ++i) at_bound[static_cast<std::size_t>(i)] = on_bound(block, i);
    const std::vector<double> cr = covariance(block, n);
    for (int i = 0; i < n && !cr.empty(); ++i) stds[static_cast<std::size_t>(i)] = std::sqrt(cr[i * (n + 1)]);
  };
  artefact(b.rig_on, b.rig, out.rig_std, out.rig_at_bound);
  artefact(b.uneven_on, b.uneven, out.uneven_std, out.uneven_at_bound);
}

// The start of the rig's mode: on a grid of frequencies (10 Hz to an
// eighth of the sample rate, 2 % apart) and damping ratios, each channel's
// gain by linear least squares of the runs' weighted residuals under `ring`
// (timing `starts`) on the mode's part of the simulated force,
// RigModeResponse(F) - F, linear in the gain; the point that removes the
// most of the residual's square. A mode the ring does not have shows as a
// common line in every run's residual; one the ring has, removes little.
std::array<double, 5> SearchRigMode(const std::vector<DrumMeasurement>& runs, const model::RingParams<double>& ring,
                                    const std::vector<double>& starts, const double* uneven) {
  struct Channel {
    std::vector<double> sim, residual;  // weighted by 1 / noise
    int gain;                           // index of its gain in the rig block
    double fs;
  };
  std::vector<Channel> channels;
  double fs_min = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const DrumMeasurement& r = runs[j];
    sim::DrumRun s = SimulateDrumRun(r, ring, starts[j], nullptr, uneven);
    AsRecorded(r, nullptr, uneven != nullptr, s);
    if (!s.ok) continue;
    fs_min = std::min(fs_min, r.cleat.fs);
    using Trace = std::tuple<const std::vector<double>*, const std::vector<double>*, int>;
    for (const auto& [meas, simv, gain] : {Trace{&r.fx, &s.fx, 2}, Trace{&r.fy, &s.fy, 3}, Trace{&r.fz, &s.fz, 4}}) {
      if (gain == 3 && !Cambered(r)) continue;
      const double w = 1 / std::max(RobustNoise(*meas), 1e-6);
      Channel c{{}, {}, gain, r.cleat.fs};
      for (std::size_t i = 0; i < meas->size() && i < simv->size(); ++i) {
        c.sim.push_back(w * (*simv)[i]);
        c.residual.push_back(w * ((*meas)[i] - (*simv)[i]));
      }
      channels.push_back(std::move(c));
    }
  }
  std::array<double, 5> best{model::Spec(model::P::rig_hz).default_value,
                             model::Spec(model::P::rig_zeta).default_value, 0, 0, 0};
  double best_cut = 0;
  if (channels.empty()) return best;
  for (double hz = 10; hz <= fs_min / 8; hz *= 1.02)
    for (double zeta : {0.02, 0.05, 0.12, 0.3}) {
      double be[5] = {}, bb[5] = {};
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const std::vector<double> through = model::RigModeResponse(channels[c].sim, channels[c].fs, hz, zeta, 1.0);
        for (std::size_t i = 0; i < through.size(); ++i) {
          const double part = through[i] - channels[c].sim[i];
          be[channels[c].gain] += part * channels[c].residual[i];
          bb[channels[c].gain] += part * part;
        }
      }
      double cut = 0;
      std::array<double, 5> here{hz, zeta, 0, 0, 0};
      for (int g = 2; g < 5; ++g) {
        if (!(bb[g] > 0)) continue;
        here[static_cast<std::size_t>(g)] = std::clamp(be[g] / bb[g], -2.9, 2.9);
        cut += be[g] * be[g] / bb[g];
      }
      if (cut > best_cut) best_cut = cut, best = here;
    }
  return best;
}

// What building a campaign's drum runs needs besides the measurements and r.
struct DrumContext {
  model::Switches sw;
  std::optional<model::MagicFormula> mf;
  double f_max;  // the start's highest ring frequency
  model::StructuralStiffness structural;  // (Measurements)
};

// A campaign's drum runs: fitted and held out, with their experiments' indices.
struct DrumRunSets {
  std::vector<DrumMeasurement> runs, held;
  std::vector<std::size_t> index, held_index;
};

// Why a run cannot identify the ring; empty when it can.
std::string NotIdentifiable(const DrumRunData& d, double f_max) {
  const double record = static_cast<double>(d.fz.size()) / d.fs;
  std::string why;
  if (record - d.arrival < 0.03)
    why = "the record ends " + std::to_string(1e3 * (record - d.arrival)) + " ms after the cleat, before the decay";
  else if (d.fs < 4 * f_max)
    why = "the sample rate " + std::to_string(d.fs) + " Hz is below four times the highest ring frequency (" +
          std::to_string(f_max) + " Hz)";
  for (const auto* ch : {&d.fx, &d.fy, &d.fz}) {
    // Clipping: a run of equal samples at the channel's extreme.
    const auto [lo, hi] = std::minmax_element(ch->begin(), ch->end());
    std::size_t at_edge = 0;
    for (double v : *ch) at_edge += (v == *hi || v == *lo) && *hi > *lo;
    if (why.empty() && at_edge > std::max<std::size_t>(5, ch->size() / 200))
      why = "a force channel is clipped (" + std::to_string(at_edge) + " samples at its extreme)";
  }
  return why;
}

// The run of experiment `id`: its contact from x, the cleat's position at t = 0 from the record's arrival.
DrumMeasurement MakeDrumMeasurement(const std::string& id, const DrumRunData& d, const model::ParamVector& x,
                                    const DrumContext& c, double nominal_load) {
  DrumMeasurement dm;
  dm.id = id;
  dm.source = {x, c.sw, d.fz0, d.speed, nominal_load, c.mf, c.structural};
  dm.contact.camber = d.camber;  // DrumSetupFrom's operating point: the source's and the camber
  const model::DrumSetup setup = DrumSetupFrom(dm, x);
  dm.contact = setup.contact;
  dm.tandem = setup.tandem;
  dm.cleat.cleat_height = d.cleat_height;
  dm.cleat.cleat_length = d.cleat_length;
  dm.cleat.fs = d.fs;
  if (d.drum_radius > 0) dm.cleat.drum_radius = d.drum_radius;
  dm.cleat.tyre_radius = x[model::Idx(model::P::R0)];
  dm.cleat.duration = static_cast<double>(d.fz.size() - 1) / d.fs;
  // Where the road starts to rise under the drum's tandem, and so where
  // the cleat was at t = 0 for the force to leave its noise at `arrival`.
  model::Tandem<double> t = setup.tandem;
  t.ls *= dm.cleat.TandemFactor();
  const model::Road road = model::Road::Cleat(d.cleat_height, d.cleat_length);
  const double w_threshold = 10 * RobustNoise(d.fz) / std::max(1.0, setup.contact.k_static.zz);
  double x_touch = -1.0;
  while (x_touch < 0.5 && model::TandemEnvelope(t, road, x_touch).w <= w_threshold) x_touch += 2e-4;
  dm.cleat.start = x_touch - d.speed * d.arrival;
  dm.fx = d.fx;
  dm.fy = d.fy;
  dm.fz = d.fz;
  dm.mx = d.mx;
  dm.my = d.my;
  dm.mz = d.mz;
  return dm;
}

// The identifiable runs with their contact from w's state; the others' experiments noted with why.
DrumRunSets CollectDrumRuns(const Measurements& m, const DrumContext& c, DrumWork& w) {
  DrumRunSets s;
  for (std::size_t i = 0; i < m.experiments.size(); ++i) {
    const ExperimentData& e = m.experiments[i];
    for (const DrumRunData& d : e.drum_runs) {
      const std::string why = NotIdentifiable(d, c.f_max);
      if (!why.empty()) {  // Score leaves drum runs unfitted; the note says why
        FindingOf(w.out.experiments, i).note = "not identifiable: " + why;
        continue;
      }
      (e.holdout ? s.held : s.runs).push_back(MakeDrumMeasurement(e.id, d, w.state.value, c, m.nominal_load));
      (e.holdout ? s.held_index : s.index).push_back(i);
    }
  }
  return s;
}

// Whether `--free` lists q_ag1 or q_ag2: the notch's law refitted with the ring.
bool LawAskedFree(const DrumOptions& o) {
  return Listed(o.also_free, model::P::q_ag1) || Listed(o.also_free, model::P::q_ag2);
}

// Whether the notch's camber law became the contact length's start in w (the notch evidence goes in anyway).
// With camber_contact_length on and nothing else to identify its law (no
// footprints), the notch's camber law of the tandem length is the contact
// length's (ls = p_ls 2a): the contact built again with it, and held in
// the ring's fit unless asked free (FitAndStoreRing).
bool AdoptNotchLaw(const DrumRunSets& s, const DrumOptions& o, const model::Switches& sw, DrumWork& w) {
  NotchEvidence(s.runs, s.index, w);
  ParameterState& r = w.state;
  DrumNotch& notch = w.out.report;
  const std::size_t k1 = model::Idx(model::P::q_ag1), k2 = model::Idx(model::P::q_ag2);
  if (!(sw.camber_contact_length && notch.fitted && !r.identified[k1] && !r.identified[k2] &&
        !o.IsFixed(model::P::q_ag1) && !o.IsFixed(model::P::q_ag2)))
    return false;
  r.value[k1] = notch.q_ag1;
  r.value[k2] = notch.q_ag2;
  r.std[k1] = notch.q_ag1_std;
  r.std[k2] = notch.q_ag2_std;
  r.free[k1] = r.free[k2] = r.identified[k1] = r.identified[k2] = true;
  w.Determine(model::P::q_ag1);
  w.Determine(model::P::q_ag2);
  notch.sets_contact_length = true;
  if (o.progress)
    o.progress(std::string("camber_contact_length: q_ag1, q_ag2 from the drum runs (no footprints identify them): "
                           "the notch's law, ") +
               (LawAskedFree(o)
                    ? "then fitted with the ring (--free)"
                    : "held in the ring's fit (--free q_ag1,q_ag2 fits it with the ring)"));
  return true;
}

// A drum rig artefact's parameters as fitted into w's state.
template <std::size_t N>
void StoreArtefact(const model::P (&params)[N], const DrumArtefactBlock<N>& a, const std::array<double, N>& std,
                   const std::array<bool, N>& at_bound, DrumWork& w) {
  ParameterState& r = w.state;
  for (std::size_t i = 0; i < N && a.on; ++i) {
    const std::size_t j = model::Idx(params[i]);
    r.value[j] = a.value[i];
    r.std[j] = std[i];
    r.free[j] = true;
    r.at_bound[j] = at_bound[i];
    r.identified[j] = std::isfinite(std[i]) && !at_bound[i];
    w.Determine(params[i]);
  }
}

// Fills w's state with the fitted ring, the free masses, (fit_law) the
// contact law and the drum's rig artefacts that are on, with their stds.
void StoreRing(const RingFit& f, const std::array<bool, 3>& free_mass, bool fit_law, DrumWork& w) {
  ParameterState& r = w.state;
  StoreArtefact(kRigModeParams, f.rig, f.rig_std, f.rig_at_bound, w);
  StoreArtefact(kDrumUnevennessParams, f.uneven, f.uneven_std, f.uneven_at_bound, w);
  if (fit_law) {  // asked free: the law the whole drum response prefers, the notch's its start
    for (std::size_t i = 0; i < 2; ++i) {
      const model::P q = i == 0 ? model::P::q_ag1 : model::P::q_ag2;
      const std::size_t j = model::Idx(q);
      r.value[j] = f.contact_law[i];
      r.std[j] = f.contact_law_std[i];
      r.identified[j] = std::isfinite(f.contact_law_std[i]);
      w.Determine(q);
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!free_mass[i]) continue;
    const std::size_t j = model::Idx(kRingMasses[i].param);
    r.value[j] = f.value.*kRingMasses[i].field;
    r.std[j] = f.mass_std[i];
    r.free[j] = true;
    r.at_bound[j] = f.mass_at_bound[i];
    r.identified[j] = std::isfinite(f.mass_std[i]);
    w.Determine(kRingMasses[i].param);
  }
  for (int k = 0; k < 8; ++k) {
    const std::size_t j = model::Idx(kRingFitted[k].param);
    r.value[j] = f.value.*kRingFitted[k].field;
    r.std[j] = f.std[static_cast<std::size_t>(k)];
    r.free[j] = !f.held[static_cast<std::size_t>(k)];
    r.at_bound[j] = f.at_bound[static_cast<std::size_t>(k)];
    // A mode whose damping ratio sits on its bound is not resolved by the
    // runs: its frequency is where the fit stopped, not an estimate (seen:
    // f_gp 324 Hz +- 2.7 with zeta_gp on 0.0001, truth 110 / 0.04, on a
    // campaign with a rig mode). Frequencies are entries 0-3, their damping 4-7.
    const bool unresolved = k < 4 && f.at_bound[static_cast<std::size_t>(k + 4)];
    r.identified[j] = std::isfinite(f.std[static_cast<std::size_t>(k)]) && !unresolved && r.free[j];
    w.Determine(kRingFitted[k].param);
  }
}

// A drum rig artefact of a state: on with its extension, at the state's values.
template <std::size_t N>
DrumArtefactBlock<N> ArtefactOf(const ParameterState& state, model::Extension e, const model::P (&params)[N]) {
  DrumArtefactBlock<N> a;
  a.on = state.model.Has(e);
  for (std::size_t i = 0; i < N; ++i) a.value[i] = state.value[model::Idx(params[i])];
  return a;
}
RigMode RigModeOf(const ParameterState& state) {
  return ArtefactOf(state, model::Extension::rig_resonance, kRigModeParams);
}
DrumUnevenness UnevennessOf(const ParameterState& state) {
  return ArtefactOf(state, model::Extension::drum_unevenness, kDrumUnevennessParams);
}

// The ring fitted to the runs (and the masses asked free, and the notch's law), also stored into w.
RingFit FitAndStoreRing(const std::vector<DrumMeasurement>& runs, const DrumOptions& o, DrumWork& w) {
  if (o.progress) o.progress("fitting the rigid ring to " + std::to_string(runs.size()) + " drum cleat runs");
  std::array<bool, 3> free_mass{};
  for (std::size_t i = 0; i < 3; ++i)
    free_mass[i] = Listed(o.also_free, kRingMasses[i].param);
  // The notch's law held, its uncertainty carried into the ring's stds
  // (AddHeldUncertainty), unless asked free: refitted with the ring, the
  // law bends to whatever else of the drum's response the contact does not
  // have (on the independent simulator's data: q_ag2 0.652 +- 0.011 against
  // the notch's 0.590 +- 0.006 and the truth's 0.596, the ring the same
  // within its stds either way).
  const bool fit_law = w.out.report.sets_contact_length && LawAskedFree(o);
  w.out.report.law_fitted_with_ring = fit_law;
  RingFit f = FitRing(runs, model::RingOf(w.state.value), o.threads, false, free_mass, fit_law, RigModeOf(w.state),
                      UnevennessOf(w.state));
  // The ring's stds with the uncertainty of the contact it was fitted
  // through: without it they claim a known static contact (at camber, c_y
  // 1 % off moves f_y by three of its stds; RingFit.TheRingsStdsCountTheHeldContact).
  AddHeldUncertainty(RingSensitivityToHeld(runs, f, free_mass, fit_law, w.state), w.state, f);
  StoreRing(f, free_mass, fit_law, w);
  if (o.progress) o.progress("rigid ring: " + f.message + ", " + std::to_string(f.iterations) + " iterations");
  return f;
}

// Fills f with the run's score, modal estimates and note for the ring and the run's fitted start.
void ScoreDrumRun(const DrumMeasurement& run, const RingFit& fit, double start, bool fitted, bool hold_tyre,
                  const std::string& slip, ExperimentFinding& f) {
  const RigMode& rig = fit.rig;
  sim::DrumRun s = SimulateDrumRun(run, fit.value, start, nullptr, fit.uneven.on ? fit.uneven.value.data() : nullptr);
  AsRecorded(run, rig.on ? rig.value.data() : nullptr, fit.uneven.on, s);
  ExperimentScore e;
  using Channel = std::tuple<const char*, const std::vector<double>*, const std::vector<double>*>;
  for (const auto& [name, meas, simv] :
       {Channel{"fx", &run.fx, &s.fx}, {"fy", &run.fy, &s.fy}, {"fz", &run.fz, &s.fz}, {"mx", &run.mx, &s.mx},
        {"my", &run.my, &s.my}, {"mz", &run.mz, &s.mz}}) {
    if (meas->empty()) continue;  // a moment not recorded
    std::vector<double> res;
    for (std::size_t i = 0; i < meas->size() && i < simv->size(); ++i) res.push_back((*simv)[i] - (*meas)[i]);
    e.channels.push_back(MakeChannel(name, res, *meas, s.t, "t"));
  }
  std::string modes;
  ModalEstimates(run, s, start, rig.on ? rig.value[0] : 0.0, f.estimates, modes);
  e.rms = 0;
  e.rms_unit = "N";
  for (const ChannelScore& c : e.channels)
    if (std::isfinite(c.nrmse) && c.channel[0] == 'f') e.rms = std::max(e.rms, c.rms);  // the forces' (N)
  e.nrmse = CombinedNrmse(e.channels);
  e.n = static_cast<int>(run.fz.size());
  e.fitted = fitted;
  char note[200];
  std::snprintf(note, sizeof note, "; cleat %.1f mm ahead at t = 0 (fitted; %.1f mm from the record's arrival)",
                -1e3 * start, -1e3 * run.cleat.start);
  f.note = (hold_tyre ? "simulated: the ring held, only the timing fitted; "
            : e.fitted ? ""
                       : "held out: the fitted ring, only the timing fitted; ") +
           slip + note + modes;
  f.score = std::move(e);
}

// The stage's result: what w determined, rescored when the stage ran to the end.
DrumFit Finish(DrumWork& w, bool ran) {
  for (model::P p : w.determined) w.out.params.push_back(EstimateOf(w.state, p));
  w.out.rescoring = ran ? StageOutput::Rescoring::after_findings : StageOutput::Rescoring::none;
  return std::move(w.out);
}

// A run with its contact and tandem built again from x (as
// MakeDrumMeasurement built them from the state), its record and timing kept.
DrumMeasurement WithContactFrom(const DrumMeasurement& r, const model::ParamVector& x) {
  DrumMeasurement out = r;
  out.source.x = x;
  const model::DrumSetup s = DrumSetupFrom(r, x);
  out.contact = s.contact;
  out.tandem = s.tandem;
  return out;
}

// The weighted residuals of the runs at f's fitted blocks and, with
// jacobian, their derivatives in the blocks a ring fit frees, in this order:
// the ring (8), each run's timing, the free masses, the contact law (when
// free), the rig's mode and the drum's unevenness (when on).
Eigen::VectorXd RingResidualsAt(const std::vector<DrumMeasurement>& runs, const RingFit& f,
                                const std::array<bool, 3>& free_mass, bool law_free, Eigen::MatrixXd* jacobian) {
  RingBlocks b;
  FillRingBlocks(f.value, free_mass, free_mass[0] || free_mass[1] || free_mass[2], law_free,
                 law_free ? f.contact_law : LawOf(runs[0]), f.rig, f.uneven, b);
  ceres::Problem problem;
  AddDrumResiduals(runs, f.value, b, problem);
  for (std::size_t j = 0; j < runs.size() && j < f.starts.size(); ++j) b.starts[j] = f.starts[j];
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks.push_back(b.q);
  for (double& s : b.starts) eo.parameter_blocks.push_back(&s);
  if (b.any_mass) {
    HoldMassesNotFree(b, problem);
    eo.parameter_blocks.push_back(b.mass);
  }
  if (law_free) eo.parameter_blocks.push_back(b.law);
  if (b.rig_on) eo.parameter_blocks.push_back(b.rig);
  if (b.uneven_on) eo.parameter_blocks.push_back(b.uneven);
  std::vector<double> r;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, nullptr, &r, nullptr, jacobian ? &crs : nullptr);
  if (jacobian) *jacobian = DenseOf(crs);
  return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

}  // namespace

HeldSensitivity RingSensitivityToHeld(const std::vector<DrumMeasurement>& runs, const RingFit& f,
                                      std::array<bool, 3> free_mass, bool fit_contact_length,
                                      const ParameterState& state) {
  HeldSensitivity out;
  if (runs.empty() || f.starts.size() < runs.size()) return out;
  // What the ring fit determines is not held: the ring, its masses, the
  // law when fitted, the drum artefacts.
  std::vector<bool> fitted(model::kNumParams, false);
  for (int k = 0; k < 8; ++k) fitted[model::Idx(kRingFitted[k].param)] = true;
  for (int k = 0; k < 3; ++k) fitted[model::Idx(kRingMasses[k].param)] = true;
  if (fit_contact_length) fitted[model::Idx(model::P::q_ag1)] = fitted[model::Idx(model::P::q_ag2)] = true;
  for (model::P p : kRigModeParams) fitted[model::Idx(p)] = true;
  for (model::P p : kDrumUnevennessParams) fitted[model::Idx(p)] = true;
  std::vector<Eigen::VectorXd> columns;
  for (std::size_t k = 0; k < model::kNumParams; ++k) {
    if (fitted[k] || !state.identified[k] || !(state.std[k] > 0)) continue;
    const double h = 0.1 * state.std[k];
    const auto at = [&](double step) {
      std::vector<DrumMeasurement> moved;
      for (const DrumMeasurement& r : runs) {
        model::ParamVector x = r.source.x;
        x[k] += step;
        moved.push_back(WithContactFrom(r, x));
      }
      return RingResidualsAt(moved, f, free_mass, fit_contact_length, nullptr);
    };
    const Eigen::VectorXd col = (at(h) - at(-h)) / (2 * h);
    if (col.squaredNorm() == 0 || !col.allFinite()) continue;
    out.held.push_back(k);
    columns.push_back(col);
  }
  if (out.held.empty()) return out;
  Eigen::MatrixXd jq;
  RingResidualsAt(runs, f, free_mass, fit_contact_length, &jq);
  Eigen::MatrixXd jh(jq.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) jh.col(static_cast<Eigen::Index>(c)) = columns[c];
  const Eigen::MatrixXd s = TwoStepSensitivity(jq, jh);
  if (!s.allFinite()) return {};
  // Where each block's rows are (RingResidualsAt's order).
  Eigen::Index next = 8 + static_cast<Eigen::Index>(runs.size());
  const auto take = [&next](bool on, Eigen::Index n) {
    if (!on) return Eigen::Index{-1};
    const Eigen::Index at = next;
    next += n;
    return at;
  };
  const Eigen::Index n_mass = std::count(free_mass.begin(), free_mass.end(), true);
  out.free_mass = free_mass;
  out.mass = take(n_mass > 0, n_mass);
  out.law = take(fit_contact_length, 2);
  out.rig = take(f.rig.on, 5);
  out.uneven = take(f.uneven.on, 4);
  out.s = s;
  return out;
}

void AddHeldUncertainty(const HeldSensitivity& h, const ParameterState& state, RingFit& f) {
  if (h.held.empty()) return;
  const Eigen::MatrixXd add = h.s * HeldCovariance(state, h.held) * h.s.transpose();
  if (!add.allFinite()) return;
  // A block's stds from its first row on; with `in`, only the entries it
  // marks have rows (the free masses).
  const auto grow = [&add](Eigen::Index first, auto& stds, const std::array<bool, 3>* in = nullptr) {
    if (first < 0) return;
    Eigen::Index row = first;
    for (std::size_t k = 0; k < stds.size(); ++k) {
      if (in && !(*in)[k]) continue;
      if (std::isfinite(stds[k]) && row < add.rows()) stds[k] = std::sqrt(stds[k] * stds[k] + add(row, row));
      ++row;
    }
  };
  grow(0, f.std);
  grow(h.mass, f.mass_std, &h.free_mass);
  grow(h.law, f.contact_law_std);
  grow(h.rig, f.rig_std);
  grow(h.uneven, f.uneven_std);
}

RingFit FitRing(const std::vector<DrumMeasurement>& runs, model::RingParams<double> start, int threads,
                bool timing_only, std::array<bool, 3> free_mass, bool fit_contact_length, const RigMode& rig,
                const DrumUnevenness& uneven) {
  RingFit out;
  out.value = start;
  out.rig = rig;
  out.rig_std.fill(NAN);
  out.uneven = uneven;
  out.uneven_std.fill(NAN);
  if (runs.empty()) {
    out.message = "no drum runs";
    return out;
  }
  if (!timing_only) out.loaded_vertical_hz = SeedVerticalFromLoadedMode(runs, start);
  RingBlocks b;
  FillRingBlocks(start, free_mass, !timing_only && (free_mass[0] || free_mass[1] || free_mass[2]),
                 !timing_only && fit_contact_length, LawOf(runs[0]), rig, uneven, b);
  ceres::Problem problem;
  const int n_res = AddDrumResiduals(runs, start, b, problem);
  BoundRingBlocks(b, problem);
  // At camber 0 alone the runs hold nothing of the out-of-plane modes: a
  // symmetric tyre's fy, mx and mz stay still by symmetry, and their
  // residuals are not taken. f_y, f_gp, zeta_y and zeta_gp then stay at
  // their start, not fitted (a fit had moved f_y to 37 Hz with a std of
  // 2e12 and called it identified).
  if (!timing_only && std::none_of(runs.begin(), runs.end(), Cambered)) {
    std::vector<int> held;
    for (int k : {1, 2, 5, 6}) out.held[static_cast<std::size_t>(k)] = true, held.push_back(k);
    problem.SetManifold(b.q, new ceres::SubsetManifold(8, held));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.num_threads = threads;
  so.max_num_line_search_step_size_iterations = 0;  // as in the static fit (static_fit.cc says why)
  ceres::Solver::Summary summary;
  // First the timing alone, the ring held: a timing error of a few samples
  // at the start otherwise sends the yaw/camber mode into a wrong basin
  // (seen: f_gp at its bound, zeta_gp at zero). The drum's unevenness with
  // it: slow beside the ring's modes, and linear, but a swell the ring
  // would otherwise bend to.
  problem.SetParameterBlockConstant(b.q);
  if (b.uneven_on && !timing_only) problem.SetParameterBlockVariable(b.uneven);
  ceres::Solve(so, &problem, &summary);
  if (timing_only) {
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.message = summary.message;
    out.starts = b.starts;
    out.std.fill(NAN);
    out.rms = std::sqrt(2 * summary.final_cost / std::max(1, n_res));  // in units of the noise
    return out;
  }
  // Then the frequencies by a coordinate search, then everything free together.
  SweepFrequencies(problem, b.q, out.held);
  problem.SetParameterBlockVariable(b.q);
  if (b.any_mass) problem.SetParameterBlockVariable(b.mass);
  if (b.law_free) problem.SetParameterBlockVariable(b.law);
  ceres::Solve(so, &problem, &summary);
  // The rig's mode last: its start searched for in the residuals of the
  // ring fitted without it when none is given, then fitted with the ring.
  if (b.rig_on) {
    if (b.rig[2] == 0 && b.rig[3] == 0 && b.rig[4] == 0) {
      const std::array<double, 5> found = SearchRigMode(runs, WithRingMasses(WithRingQ(start, b.q), b.mass), b.starts,
                                                        b.uneven_on ? b.uneven : nullptr);
      std::copy(found.begin(), found.end(), b.rig);
      // The ring fitted without the mode has bent to it (seen: f_gp at
      // 324 Hz, zeta_gp on its bound, truth 110 / 0.04): the frequencies
      // are searched again from the start with the mode in, by the same
      // two grids.
      for (int k = 0; k < 8; ++k) b.q[k] = start.*kRingFitted[k].field;
      SweepFrequencies(problem, b.q, out.held);
    }
    problem.SetParameterBlockVariable(b.rig);
    ceres::Solve(so, &problem, &summary);
    std::copy(b.rig, b.rig + 5, out.rig.value.begin());
  }
  std::copy(b.uneven, b.uneven + 4, out.uneven.value.begin());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.message = summary.message;
  out.value = WithRingMasses(WithRingQ(start, b.q), b.mass);
  out.starts = b.starts;
  RingStds(problem, summary, b, n_res, out);
  out.rms = std::sqrt(2 * summary.final_cost / std::max(1, n_res));  // in units of the noise
  return out;
}

DrumFit FitDrumRuns(const Measurements& m, const DrumOptions& o, const ParameterState& state) {
  DrumWork w{state, {}, {}};
  const model::Switches sw = model::Switches::From(state.model);
  const std::optional<model::MagicFormula> mf = o.linear_slip ? std::nullopt : m.magic_formula;
  const double f_max = std::max({state.value[model::Idx(model::P::f_xz)], state.value[model::Idx(model::P::f_theta)],
                                 state.value[model::Idx(model::P::f_gp)], state.value[model::Idx(model::P::f_y)]});
  const DrumContext c{sw, mf, f_max, m.structural};
  // The runs with their contact from the state (built again when the notch
  // sets the camber law of the contact length).
  DrumRunSets s = CollectDrumRuns(m, c, w);
  // The runs again with the notch's contact; the notch estimates stand (they
  // are read from the records, and the law was fitted to them).
  if (!s.runs.empty() && !o.hold_tyre && AdoptNotchLaw(s, o, sw, w)) s = CollectDrumRuns(m, c, w);
  if (o.hold_tyre) {  // simulation: every run is scored like a held-out one
    s.held.insert(s.held.begin(), s.runs.begin(), s.runs.end());
    s.held_index.insert(s.held_index.begin(), s.index.begin(), s.index.end());
    s.runs.clear();
    s.index.clear();
  }
  if (!o.fit_ring || (s.runs.empty() && !o.hold_tyre)) return Finish(w, false);
  RingFit f;
  f.value = model::RingOf(w.state.value);
  f.rig = RigModeOf(w.state);
  f.uneven = UnevennessOf(w.state);
  if (!s.runs.empty()) {
    f = FitAndStoreRing(s.runs, o, w);
    // Every run's contact with the fitted law, for the scores.
    if (w.out.report.law_fitted_with_ring) s = CollectDrumRuns(m, c, w);
  }
  // The held-out runs: the fitted ring, each run's timing alone fitted.
  if (!s.held.empty()) {
    const RingFit h = FitRing(s.held, f.value, o.threads, true, {}, false, f.rig, f.uneven);
    for (std::size_t j = 0; j < s.held.size(); ++j) {
      s.runs.push_back(std::move(s.held[j]));
      s.index.push_back(s.held_index[j]);
      f.starts.push_back(h.starts[j]);
    }
  }
  const std::string slip = mf ? std::string(mf->camber_shift ? "MF 6.1 " : "Magic Formula ") + "slip forces of " +
                                    m.base_property_file
                              : std::string("linear slip stiffnesses (20, 12, 0.9 per unit load)");
  // Scores with the fitted ring and timing.
  for (std::size_t j = 0; j < s.runs.size(); ++j)
    ScoreDrumRun(s.runs[j], f, f.starts[j], !m.experiments[s.index[j]].holdout && !o.hold_tyre, o.hold_tyre, slip,
                 FindingOf(w.out.experiments, s.index[j]));
  return Finish(w, true);
}

}  // namespace mcswift::fit
