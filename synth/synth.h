// Synthetic campaigns from known parameters (`mcswift synth`): the ground
// truth every recovery test and the diagnosis are scored against. Seeded and
// deterministic; realistic rig behaviour (loading loops with hysteresis,
// three circumferential positions of slightly different stiffness, sensor
// noise on forces and axle height).
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "model/extensions.h"
#include "model/magic_formula.h"
#include "model/params.h"
#include "model/rigid_ring.h"

namespace mcswift::synth {

struct Noise {
  double fz = 5.0;               // N (1 sigma)
  double fy = 3.0;               // N
  double mx = 0.3;               // Nm
  double axle_height = 0.02e-3;  // m
  double re = 0.1e-3;            // m
  // The rig's own loading loop (2 %, as the seed's Flatplank loops),
  // sin-shaped along a branch: a shape the hysteresis artefact's model
  // (--artefact hysteresis) does not have. A fraction of the force,
  // + loading / - unloading; --loop-hysteresis sets it.
  double hysteresis = 0.02;
  double position_spread = 0.015;  // relative stiffness difference between positions
  double footprint = 0.01;         // print-to-print scatter of a and b (relative, 1 sigma)
  double fx = 3.0;                 // N, cleat runs
  double air_spring = 2e3;         // N/m: the step rig's air spring, load rise per axle rise
  double air_spring_lag = 0.15;    // m: travel over which its regulator restores the load

  Noise Scaled(double level) const;
};


enum class Format { csv, tdx };  // channel files: CSV or TYDEX 1.3

struct Options {
  model::ParamVector truth = model::DefaultParams();
  model::ExtensionSet effects;           // planted mechanisms (default: none)
  std::vector<std::string> experiments;  // types to write; empty = every supported type
  std::uint32_t seed = 1;
  Noise noise;               // the rig's noise and artefacts
  double noise_level = 1.0;  // multiplies every entry of noise
  double nominal_load = 1300.0;
  double width = 0.120;
  std::vector<double> cambers_deg{0, 5, 10, 15, 30, 45};
  std::vector<char> load_cases{'Z', 'R'};
  // Experiments whose id is listed here get `holdout: true`.
  std::vector<std::string> holdout;
  Format format = Format::csv;
  // Drum runs: the slip forces' truth (written as base.tir, the campaign's
  // base property file). A rig resonance and an out-of-round drum are the
  // rig artefacts rig_resonance and drum_unevenness (effects and truth,
  // PlantArtefacts).
  model::MagicFormula slip = model::TypicalMotorcycleFront();
  // ... and the tyre's static longitudinal and yaw stiffnesses (written to
  // base.tir as LONGITUDINAL_STIFFNESS, YAW_STIFFNESS): the drum contact's
  // longitudinal and yaw residual springs. 0: none, not written.
  model::StructuralStiffness structural;
  // Drum runs: also the moments mx, my, mz (W axes at the wheel centre,
  // noise Noise::mx).
  bool drum_moments = false;
  // The drum runs' cambers and speeds (every pair a run): the seed's 18.
  std::vector<double> drum_cambers_deg{0, 5, 10, 15, 30, 40}, drum_speeds_kmh{30, 50, 70};
};

// The experiment types synth can write in this version, and the ones it
// writes without --experiments (all but drum_cleat: 18 drum runs make every
// fit of a default campaign a rigid-ring fit too, minutes in the diagnosis).
const std::vector<std::string>& SupportedTypes();
const std::vector<std::string>& DefaultTypes();

// Relative path -> file content. Nothing touches the disk here, so the caller
// can write all of it or nothing.
using FileSet = std::map<std::string, std::string>;

// Throws std::invalid_argument for an unknown experiment type.
FileSet MakeCampaign(const Options& options);

// The truth a campaign is made from: o.truth, where each planted effect
// whose own parameters are all zero gets the registry's nominal size
// (model/mechanisms.def).
model::ParamVector PlantedTruth(const Options& o);

// Plants extension e in o with truth values drawn uniformly from the
// registry's ranges (model/mechanisms.def). Returns the parameters it set:
// the ones a diagnosis must recover.
std::vector<model::P> PlantDrawn(model::Extension e, std::mt19937& rng, Options& o);

// `synth --artefact NAME[=VALUE][,NAME...]`: plants rig artefacts (registry
// entries of kind rig_artefact) in o the way --effect plants tyre
// mechanisms; VALUE (SI) sets the artefact's first planted parameter,
// without it the registry's nominal size is planted. Throws
// std::invalid_argument naming the entry that is not a rig artefact or the
// value that is not a number.
void PlantArtefacts(std::string_view text, Options& o);

// `synth --vary PARAM~CONDITION[^2]=K`: plants a law beyond the catalogue
// (mechanism parameter_variation), PARAM of model::kVariationTargets times
// 1 + K (x - x0) (or + K (x - x0)^2 with ^2), x the load (fz, N, x0 the
// nominal load) or |camber| (rad, x0 = 0): K the relative change per unit
// of the condition, as diagnosis.json's `variations` reports it. Throws
// std::invalid_argument naming what is wrong.
void PlantVariation(std::string_view text, Options& o);

}  // namespace mcswift::synth
