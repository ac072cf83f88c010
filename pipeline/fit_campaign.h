// The order of the fitting stages over one campaign's typed measurements,
// and the campaign's aggregate of their results: the static fit, the
// contact-patch laws, the tandem, the relaxation laws and the rigid ring on
// the drum, each on the parameter state the stages before it left. The
// stages (fit/) only return what they determined; Apply writes a stage's
// result into the aggregate and scores every experiment again.
#pragma once

#include <string>
#include <vector>

#include "fit/contact_fit.h"
#include "fit/enveloping.h"
#include "fit/measurements.h"
#include "fit/relaxation.h"
#include "fit/ring_fit.h"
#include "fit/stage.h"
#include "fit/static_fit.h"
#include "model/params.h"

namespace mcswift::pipeline {

struct CampaignOptions {
  // The static fit's settings; its model, fixed, also_free, threads and
  // progress are also every later stage's.
  fit::StaticOptions static_fit;
  fit::EnvelopingSearch enveloping;
  bool fit_ring = true;      // drum runs: fit the rigid ring (else only the notch evidence)
  bool linear_slip = false;  // drum runs: linear slip stiffnesses even with a base file's Magic Formula
  // Simulation (`mcswift simulate`): every tyre parameter held at the given
  // values; only each run's own nuisances are fitted (a relaxation run's
  // Fy_ss, Fy_nl and x0, a drum run's timing), never the tyre.
  bool hold_tyre = false;
};

// How far a fit's residual is above the measurements' own noise
// (NoiseLevels): the worst group of channels (experiment type and channel,
// static runs per load case), rms residual over rms noise.
struct Misfit {
  std::string group;  // e.g. "static_load case R, fy"; empty when no channel has a known noise
  double ratio = 0;   // 1: the residual is the noise
  bool far = false;   // ratio > kFar: the model misses something (`mcswift diagnose` says what)
  static constexpr double kFar = 2.0;  // as the diagnosis's "unexplained" (Options::noise_factor)
};

// A campaign's fit: every parameter, every experiment's score, and each
// stage's report.
struct CampaignFit : fit::ParameterState {
  std::vector<fit::ExperimentScore> experiments;
  double nrmse = 0;  // mean experiment nrmse over the fitted experiments
  fit::StaticReport static_fit;  // the static solver's (converged, usable, message, costs, positions)
  fit::Repeatability footprint_repeatability;
  fit::EnvelopingReport enveloping;
  fit::RelaxationReport relaxation;
  fit::DrumNotch drum_notch;
  Misfit misfit;  // of the fitted experiments, after the last stage
};

// Noise level per experiment and channel (same order as the fit's
// channels), from the measurements alone: robust second differences of
// the channel with its abscissa's noise through the model's slope
// (fit::NoiseWithAbscissa), the pooled scatter of repeated footprints; NaN
// where they cannot say.
std::vector<std::vector<double>> NoiseLevels(const fit::Measurements& m, const CampaignFit& any_fit);

// The group of experiment e's channels in residual analyses: its type, and
// a static run's load case ("static_load case R").
std::string GroupOf(const fit::ExperimentData& e);

// r's misfit against the noise levels (NoiseLevels of r).
Misfit MisfitOf(const fit::Measurements& m, const CampaignFit& r, const std::vector<std::vector<double>>& noise);

// The whole campaign: FitStatic, FitContactLaws, FitEnveloping (on the
// radial law and the contact length the first two found), FitRelaxation,
// FitDrumRuns.
CampaignFit FitCampaign(const fit::Measurements& m, const CampaignOptions& o);

// The campaign simulated with the parameters x (`mcswift simulate`): every
// experiment scored against the model, nothing of the tyre fitted (only the
// runs' own nuisances, see CampaignOptions::hold_tyre). identified is false
// throughout: these values were given, not found.
CampaignFit SimulateCampaign(const fit::Measurements& m, const model::ParamVector& x, CampaignOptions o);

// Writes a stage's result into c: its parameters and correlations, its
// findings about single experiments, its report; when the stage ran, every
// experiment of m is scored again with c's parameters (keeping the estimates
// and notes the stages attached, and the scores of the experiments a stage
// scored itself) and c.nrmse recomputed.
void Apply(const fit::Measurements& m, const fit::ContactLawFit& f, CampaignFit& c);
void Apply(const fit::Measurements& m, const fit::EnvelopingFit& f, CampaignFit& c);
void Apply(const fit::Measurements& m, const fit::RelaxationFit& f, CampaignFit& c);
void Apply(const fit::Measurements& m, const fit::DrumFit& f, CampaignFit& c);

// The drum stage's options in a campaign fit with options o (the diagnosis
// fits the drum runs after its selection, on a campaign fit without them).
fit::DrumOptions DrumOptionsOf(const CampaignOptions& o);

}  // namespace mcswift::pipeline
