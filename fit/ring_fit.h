// The rigid ring's frequencies and damping ratios from drum cleat runs, fitted
// through the model (MODEL.md section 8: spectral peaks of the loaded tyre are
// not the FREQ_* values). Each run is simulated by sim::SimulateDrumCleat with
// its own contact (speed, camber, load); the residuals are the simulated minus
// measured axle forces fx, fy, fz, each channel weighted by its noise; Ceres
// (the Jacobian by forward-mode automatic differentiation through the RK4
// run, fit/drum_residual.h) fits f_xz, f_y, f_gp, f_theta and the
// four damping ratios of all runs jointly, with standard deviations from the
// covariance. The start comes from the modal estimates of the free decays
// (harminv, loaded frequencies mapped back through the contact stiffness).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/measurements.h"
#include "fit/stage.h"
#include "model/drum_contact.h"
#include "model/params.h"
#include "model/rigid_ring.h"
#include "model/tandem.h"
#include "sim/drum.h"

namespace mcswift::fit {

struct DrumMeasurement {
  std::string id;
  model::RingContact contact;
  model::Tandem<double> tandem;
  sim::DrumCleat cleat;  // cleat.start: the start of the run's timing nuisance, fitted within +-20 samples
  std::vector<double> fx, fy, fz;  // measured axle forces about the static state, sampled at cleat.fs from t = 0
  std::vector<double> mx, my, mz;  // ... and moments, when recorded (else empty)
  // What the contact was built from (model::MakeDrumSetup), so a fit of the
  // contact length's camber law (q_ag1, q_ag2) can build it again.
  struct Source {
    model::ParamVector x{};
    model::Switches sw;
    double fz0 = 0, speed = 0, fz_nominal = 0;
    std::optional<model::MagicFormula> mf;
    model::StructuralStiffness structural;  // the base file's (model::RingContact::k_static_structural)
  } source;
};

// A rig artefact of the drum runs in a ring fit: on, its parameters fitted
// with the ring's (held in a timing-only fit).
template <std::size_t N>
struct DrumArtefactBlock {
  bool on = false;
  std::array<double, N> value{};
};

// rig_resonance (model::RigModeResponse): every run's channels are read
// through the rig's mode, its parameters fit/drum_residual.h
// kRigModeParams (hz, zeta, gain_fx, gain_fy, gain_fz). A start whose
// gains are all zero is searched for in the residuals of the ring fitted
// without the mode.
using RigMode = DrumArtefactBlock<5>;

// drum_unevenness (sim::DrumHarmonics): every run rolls on the same
// out-of-round drum, its harmonics fit/drum_residual.h
// kDrumUnevennessParams (once and twice per revolution, cos and sin, from
// the cleat), fitted with the runs' timing first (the response is linear
// in them), then with the ring.
using DrumUnevenness = DrumArtefactBlock<4>;

struct RingFit {
  model::RingParams<double> value{};
  std::array<double, 8> std{};  // f_xz, f_y, f_gp, f_theta, zeta_xz, zeta_y, zeta_gp, zeta_theta
  std::array<double, 3> mass_std{};  // m_b, I_bx, I_by (NaN when held)
  std::array<bool, 8> at_bound{};     // the ring's, on a bound of its search window
  std::array<bool, 8> held{};         // not fitted: no run holds information on it (FitRing)
  std::array<bool, 3> mass_at_bound{};
  std::array<double, 2> contact_law{}, contact_law_std{};  // q_ag1, q_ag2 when fitted (std NaN otherwise)
  bool converged = false;
  int iterations = 0;
  double rms = 0;  // N, over the fitted channels
  std::string message;
  std::vector<double> starts;  // fitted cleat position at t = 0 per run (m)
  double loaded_vertical_hz = 0;  // the belt's vertical mode on the drum found by harminv (0 if none)
  RigMode rig;                    // as fitted (as given when held)
  std::array<double, 5> rig_std{};  // NaN when off or held
  std::array<bool, 5> rig_at_bound{};
  DrumUnevenness uneven;            // as fitted (as given when held)
  std::array<double, 4> uneven_std{};  // NaN when off or held
  std::array<bool, 4> uneven_at_bound{};
};

// start: masses and inertias (held) and the start frequencies/damping ratios.
// timing_only: the ring is held at start and only each run's timing is
// fitted (held-out runs are scored so: their timing is the record's, not
// the tyre's).
// free_mass: also fit m_b, I_bx, I_by (DrumOptions::also_free in a campaign
// fit); a fixed axle sees them only through the loaded modes, where the
// contact's stiffnesses join the belt's.
// fit_contact_length: also fit q_ag1, q_ag2 (camber_contact_length), the
// contacts built again from each run's source at every evaluation: the drum
// response sees the contact length at camber through the whole record,
// not only through the obstacle notch.
// rig, uneven: the rig's mode and the drum's unevenness (held at their
// values in a timing-only fit).
RingFit FitRing(const std::vector<DrumMeasurement>& runs, model::RingParams<double> start, int threads = 1,
                bool timing_only = false, std::array<bool, 3> free_mass = {}, bool fit_contact_length = false,
                const RigMode& rig = {}, const DrumUnevenness& uneven = {});

// Two-step estimation, as the tandem's (fit/enveloping.cc): the drum runs'
// contacts are built from parameters earlier stages identified (the
// static contact, the contact length and the tandem, the relaxation law),
// and the ring fit holds them. S = -(J_q^T J_q)^-1 J_q^T J_h is the fitted
// blocks' linearised response to them: J_q over every block the ring fit
// frees (the ring, each run's timing, the free masses and contact law, the
// drum artefacts on), J_h by central differences of the residuals at f's
// blocks with each held parameter moved by a tenth of its std and every
// run's contact built again. Rows of s: every free block's (the ring's
// eight first, in kRingFitted order; the others at the offsets below, -1
// where the block was not fitted); columns: `held`.
struct HeldSensitivity {
  std::vector<std::size_t> held;  // model::Idx of each held parameter that moves the residuals
  Eigen::MatrixXd s;
  // First rows of the free masses (in kRingMasses order, the held ones
  // skipped), q_ag1/q_ag2, the rig's mode, the drum's harmonics.
  Eigen::Index mass = -1, law = -1, rig = -1, uneven = -1;
  std::array<bool, 3> free_mass{};
};
HeldSensitivity RingSensitivityToHeld(const std::vector<DrumMeasurement>& runs, const RingFit& f,
                                      std::array<bool, 3> free_mass, bool fit_contact_length,
                                      const ParameterState& state);

// f's stds of the ring (and of the free masses, the fitted law and the drum artefacts) with the
// held parameters' uncertainty: c += S Sigma_h S^T, Sigma_h from the
// state's stds and correlations.
void AddHeldUncertainty(const HeldSensitivity& h, const ParameterState& state, RingFit& f);

struct DrumOptions {
  bool fit_ring = true;      // fit the rigid ring (else only the notch evidence)
  bool linear_slip = false;  // linear slip stiffnesses even with a base file's Magic Formula
  // Simulation: the ring and the contact held at the state's values; only
  // each run's timing is fitted, every run scored like a held-out one.
  bool hold_tyre = false;
  std::vector<model::P> fixed;      // q_ag1, q_ag2 listed: the notch's law is not taken as their start
  std::vector<model::P> also_free;  // m_b, I_bx, I_by, q_ag1, q_ag2 (the notch's law) listed: fitted with the ring
  int threads = 1;
  Progress progress;

  bool IsFixed(model::P p) const { return Listed(fixed, p); }
};

// The tandem length per drum run from the obstacle filter's notch
// (f = V / (2 ls)), and its growth with camber fitted as
// ls(g) / ls(0) = 1 + q_ag1 |g| + q_ag2 g^2: evidence for
// camber_contact_length from drum data alone.
struct DrumNotch {
  int runs = 0;       // runs with a notch
  double ls0 = 0;     // m, mean over the camber-0 runs (drum length, after the 85 % factor)
  double q_ag1 = 0, q_ag2 = 0, q_ag1_std = 0, q_ag2_std = 0;
  bool fitted = false;  // needs three distinct camber magnitudes including 0
  bool sets_contact_length = false;  // q_ag1/q_ag2 from it (no footprints): held in the ring's fit unless --free
  bool law_fitted_with_ring = false;  // --free q_ag1/q_ag2: the law refitted with the ring, the notch's its start
};

// The ring's frequencies and damping ratios (and the masses asked free, and
// q_ag1, q_ag2 when the notch's law set them), every run's score, modal and
// notch estimates and note, and the notch evidence as the report.
struct DrumFit : StageOutput {
  DrumNotch report;
};

// The campaign's drum cleat runs (a campaign fit's last stage): contact from
// the state (model::MakeDrumSetup, the base file's Magic Formula or
// linear slip stiffnesses), the cleat's timing from each record, FitRing on
// the runs not held out, then f_*/zeta_* with their stds and every
// run scored (fx, fy, fz against time; held-out runs with the fitted ring,
// only their timing fitted). A run whose record ends
// before its decay (less than 30 ms after the cleat) is not identifiable.
DrumFit FitDrumRuns(const Measurements& m, const DrumOptions& o, const ParameterState& state);

}  // namespace mcswift::fit
