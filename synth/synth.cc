#include "synth/synth.h"

#include "model/drum_contact.h"
#include "sim/drum.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "data/channels.h"
#include "data/tydex.h"
#include "footprints/codec.h"
#include "footprints/render.h"
#include "model/contact_patch.h"
#include "model/relaxation.h"
#include "model/tandem.h"

#include "model/static_contact.h"

namespace mcswift::synth {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kFzTop = 3000.0;   // loading loops 0..3000 N (issue: rig behaviour)
constexpr double kFzLow = 50.0;     // the rig keeps a small preload
constexpr int kLoops = 3;
constexpr int kStepsPerRamp = 24;
constexpr int kPositions = 3;

model::LoadCase Case(char c) {
  return c == 'R' ? model::LoadCase::R : (c == 'C' ? model::LoadCase::C : model::LoadCase::Z);
}

// Loading coordinate at which the truth gives fz = target (bisection: the
// static response is monotonic in delta for positive stiffnesses).
// One synthetic channel file before formatting.
struct Table {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> cols;  // SI
};

Table StaticTable(const Options& o, const model::ParamVector& truth, const Noise& noise, char load_case,
                  double camber, std::mt19937& rng) {
  const model::Switches sw = model::Switches::From(o.effects);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<double>> cols(6);
  double t = 0;
  const model::LoadCase lc = Case(load_case);
  for (int pos = 0; pos < kPositions; ++pos) {
    model::ParamVector xp = truth;
    const double k = 1.0 + noise.position_spread * (pos - 1);
    xp[model::Idx(model::P::c_z0)] *= k;
    xp[model::Idx(model::P::c_z1)] *= k;
    xp[model::Idx(model::P::c_y)] *= k;
    const model::TireParams<double> p = model::Unpack(xp.data());
    const double set = model::RigCamber(p, sw, lc, camber);  // the file records `camber`
    // A planted law beyond the catalogue (--vary): the parameter at the
    // tyre's own load, the response and the load solved together.
    const auto varied = [&](double fz) {
      model::TireParams<double> q = p;
      model::ApplyVariation(sw, fz, set, q);
      return q;
    };
    const auto respond = [&](double delta) {
      model::StaticResponse<double> y = model::StaticLoad(p, sw, lc, set, 0.0, delta);
      for (int pass = 0; sw.parameter_variation && pass < 2 * model::kVariationPasses; ++pass)
        y = model::StaticLoad(varied(y.fz), sw, lc, set, 0.0, delta);
      return y;
    };
    const double d_lo = model::TravelForLoad(varied(kFzLow), sw, lc, set, kFzLow);
    const double d_hi = model::TravelForLoad(varied(kFzTop), sw, lc, set, kFzTop);
    // Where each branch starts and ends, on the recorded abscissa (the axle height).
    const double h_lo = respond(d_lo).axle_height;
    const double h_hi = respond(d_hi).axle_height;
    for (int loop = 0; loop < kLoops; ++loop) {
      for (int i = 0; i < 2 * kStepsPerRamp; ++i) {
        const bool loading = i < kStepsPerRamp;
        const double s = loading ? double(i) / kStepsPerRamp
                                 : double(2 * kStepsPerRamp - i) / kStepsPerRamp;
        const double delta = d_lo + s * (d_hi - d_lo);
        const model::StaticResponse<double> y = respond(delta);
        // The hysteresis artefact (planted with --artefact hysteresis): the
        // registry's model; beside it, the rig's own loop (Noise::hysteresis,
        // a shape the model does not have): forces higher while loading,
        // lower while unloading, the loop closed at both ends.
        const double artefact = model::RigHysteresis(
            p, sw, loading ? 1 : -1, std::abs(y.axle_height - (loading ? h_lo : h_hi)) / std::abs(h_hi - h_lo));
        const double h = artefact * (1 + (loading ? 1.0 : -1.0) * noise.hysteresis * std::sin(3.14159265 * s)) - 1;
        cols[0].push_back(t);
        cols[1].push_back(pos);
        cols[2].push_back(y.fz * (1 + h) + noise.fz * g(rng));
        // The crosstalk artefact (--artefact load_cell_crosstalk) reads a part of Fz as Fy.
        cols[3].push_back((y.fy + model::RigCrosstalk(p, sw, y.fz)) * (1 + h) + noise.fy * g(rng));
        cols[4].push_back(y.mx * (1 + h) + noise.mx * g(rng));
        cols[5].push_back(y.axle_height + noise.axle_height * g(rng));
        t += 0.5;
      }
    }
  }
  return {{"t", "position", "fz", "fy", "mx", "axle_height"}, {"s", "-", "N", "N", "Nm", "mm"}, cols};
}

Table RollingTable(const Options& o, const model::ParamVector& truth, const Noise& noise, std::mt19937& rng) {
  const model::Switches sw = model::Switches::From(o.effects);
  const model::TireParams<double> p = model::Unpack(truth.data());
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<double>> cols(4);
  for (double camber_deg = 0; camber_deg <= 45.0; camber_deg += 5.0) {
    for (double fz = 300; fz <= 3000.0; fz += 300.0) {
      const double camber = camber_deg * kDeg;
      cols[0].push_back(fz);
      cols[1].push_back(camber);
      model::TireParams<double> q = p;
      model::ApplyVariation(sw, fz, camber, q);
      cols[2].push_back(model::EffectiveRollingRadius(q, sw, camber, fz, o.nominal_load) + noise.re * g(rng));
      cols[3].push_back(10.0);
    }
  }
  return {{"fz", "camber", "re", "speed"}, {"N", "deg", "mm", "m/s"}, cols};
}

// Step with an air spring (seed section 3.3): the load stays near fz0 but
// lags: it rises with the axle and the regulator restores it over
// noise.air_spring_lag of travel. The axle rise and the load solve the
// step model together (a few fixed-point passes per sample).
Table StepTable(const model::ParamVector& truth, const model::ExtensionSet& effects, const Noise& noise,
                double height, double fz0, std::mt19937& rng) {
  const model::TireParams<double> p = model::Unpack(truth.data());
  const model::Switches sw = model::Switches::From(effects);
  const model::Tandem<double> t = model::MakeTandem(p, model::ContactHalfLength(p, sw, fz0, 0.0));
  const model::Road road = model::Road::Step(height);
  std::normal_distribution<double> g(0.0, 1.0);
  const double z0 = p.R0 - model::RadialDeflection(p, fz0), dx = 2e-3;
  std::vector<std::vector<double>> cols(3);
  double lag = 0;
  for (double x = -0.35; x <= 0.45 + 1e-9; x += dx) {
    double rise = model::TandemEnvelope(t, road, x).w, fz = fz0;
    for (int it = 0; it < 4; ++it) {
      fz = fz0 + noise.air_spring * (rise - lag);
      rise = model::StepAxleRise(p, t, road, x, fz, fz0);
    }
    lag += (rise - lag) * dx / noise.air_spring_lag;
    cols[0].push_back(x);
    cols[1].push_back(z0 + rise + noise.axle_height * g(rng));
    cols[2].push_back(fz + noise.fz * g(rng));
  }
  return {{"x", "axle_height", "fz"}, {"m", "mm", "N"}, cols};
}

// Fixed-axle cleat at low speed: the axle held at its height under fz0.
Table CleatTable(const model::ParamVector& truth, const model::ExtensionSet& effects, const Noise& noise,
                 double height, double length, double fz0, double camber, std::mt19937& rng) {
  const model::TireParams<double> p = model::Unpack(truth.data());
  const model::Switches sw = model::Switches::From(effects);
  const model::Tandem<double> t = model::MakeTandem(p, model::ContactHalfLength(p, sw, fz0, camber));
  const model::Road road = model::Road::Cleat(height, length);
  std::normal_distribution<double> g(0.0, 1.0);
  const double z0 = p.R0 - model::RadialDeflection(p, fz0);
  std::vector<std::vector<double>> cols(4);
  for (double x = -0.3; x <= 0.35 + 1e-9; x += 1e-3) {
    const model::CleatForces<double> f = model::CleatResponse(p, t, road, x, fz0);
    cols[0].push_back(x);
    cols[1].push_back(z0);
    cols[2].push_back(f.fz + noise.fz * g(rng));
    cols[3].push_back(f.fx + noise.fx * g(rng));
  }
  return {{"x", "axle_height", "fz", "fx"}, {"m", "mm", "N", "N"}, cols};
}

// An uneven plank (--artefact plank_unevenness): a lateral-force
// disturbance along the plank, the same for every run, three sines of 230,
// 110 and 47 mm wavelength (a shape the fit's cubic B-spline does not
// have), scaled to the planted rms about its mean over [lo, hi], the
// stretch every run crosses. Zero when not planted.
class PlankShape {
 public:
  PlankShape(double rms, double lo, double hi) {
    if (!(rms > 0)) return;
    double acc = 0, acc2 = 0;
    int n = 0;
    for (double x = lo; x <= hi; x += 1e-4, ++n) acc += Raw(x), acc2 += Raw(x) * Raw(x);
    const double mean = acc / n;
    scale_ = rms / std::sqrt(acc2 / n - mean * mean);
  }
  double operator()(double x) const { return scale_ * Raw(x); }

 private:
  static double Raw(double x) {
    constexpr double k = 2 * 3.14159265358979323846;
    return std::sin(k * x / 0.23 + 0.4) + 0.7 * std::sin(k * x / 0.11 + 1.9) + 0.4 * std::sin(k * x / 0.047 + 4.1);
  }
  double scale_ = 0;
};

// A relaxation run starts 20 mm before the tyre rolls and ends 5 sigma_y
// after, at least 0.4 m.
constexpr double kRelaxationStart = -0.02;
double RelaxationEnd(double sigma) { return std::max(0.4, 5 * sigma); }

// Relaxation run on the Flatplank (45 mm/s from standstill, fixed axle):
// Fy starts at the static model's non-lagging force at this load and camber
// and relaxes over sigma_y of the truth's law to the camber thrust
// Fy_ss = 0.9 Fz g (a motorcycle tyre's camber stiffness, about 0.9 N/N/rad),
// with the plank's disturbance on top.
Table RelaxationTable(const model::ParamVector& truth, const model::ExtensionSet& effects, const Noise& noise,
                      double fz, double camber, double fz0, const PlankShape& plank, std::mt19937& rng) {
  const model::TireParams<double> p = model::Unpack(truth.data());
  const model::Switches sw = model::Switches::From(effects);
  const double sigma = model::RelaxationLength(p, sw, fz, camber, fz0);
  const double delta = model::TravelForLoad(p, sw, model::LoadCase::Z, camber, fz);
  const double fy_nl = model::StaticLoad(p, sw, model::LoadCase::Z, camber, 0.0, delta).fy;
  const double fy_ss = 0.9 * fz * camber;
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<double>> cols(3);
  for (double x = kRelaxationStart; x <= RelaxationEnd(sigma) + 1e-9; x += 1e-3) {
    cols[0].push_back(x);
    // Fz at the fixed axle follows the lateral force through the carcass.
    const double fy = model::RelaxationFy(fy_ss, fy_nl, 0.0, sigma, x);
    cols[1].push_back(fy + plank(x) + noise.fy * g(rng));
    cols[2].push_back(model::FixedAxleFz(p, sw, camber, delta, fy) + noise.fz * g(rng));
  }
  return {{"x", "fy", "fz"}, {"m", "N", "N"}, cols};
}

// The rig's resonance (rig_resonance planted) in a force channel sampled at
// fs: F + gain (u - F), u'' + 2 zeta w u' + w^2 u = w^2 F, by semi-implicit
// Euler at 400 steps per sample, F linear between samples (the fit's
// model::RigModeResponse integrates the mode exactly: a second
// implementation). The scheme is first order: at one step per 5 kHz sample
// a 37 Hz mode came out 0.34 % high, a hundred times the fit's std.
std::vector<double> RigResonance(const std::vector<double>& f, double fs, const Options& o,
                                 const model::ParamVector& truth, model::P gain_of_channel) {
  const double gain = truth[model::Idx(gain_of_channel)];
  if (!o.effects.Has(model::Extension::rig_resonance) || gain == 0) return f;
  const double w = 2 * 3.14159265358979323846 * truth[model::Idx(model::P::rig_hz)], dt = 1 / fs;
  const double zeta = truth[model::Idx(model::P::rig_zeta)];
  constexpr int kSteps = 400;
  const double h = dt / kSteps;
  double u = f.empty() ? 0 : f[0], v = 0;
  std::vector<double> out;
  for (std::size_t k = 0; k < f.size(); ++k) {
    for (int j = 1; k > 0 && j <= kSteps; ++j) {
      const double x = f[k - 1] + (f[k] - f[k - 1]) * j / kSteps;
      v += h * (w * w * (x - u) - 2 * zeta * w * v);
      u += h * v;
    }
    out.push_back(f[k] + gain * (u - f[k]));
  }
  return out;
}

// The drum's radius in synth's drum campaigns (the seed's).
constexpr double kDrumRadius = 1.25;  // m

// A drum cleat run at the seed's conditions (cleat 6 x 25 mm, drum 1.25 m):
// the rigid ring on the drum from the truth with the Magic Formula slip
// forces of o.slip, 0.2 s at 5 kHz (the cleat 0.3 m ahead at the start),
// the drum's unevenness (drum_unevenness planted: its harmonics from the
// cleat, the ring rolled in them for 0.15 s before the record, longer than
// a fit's pre-roll; the record keeps the swell's level at its start, which
// the campaign's reader takes off), the rig's resonance and force noise.
Table DrumTable(const Options& o, const model::ParamVector& truth, const Noise& noise, double camber, double speed,
                std::mt19937& rng) {
  const double fz0 = o.nominal_load;
  const model::DrumSetup setup =
      model::MakeDrumSetup(truth, model::Switches::From(o.effects), fz0, camber, speed, o.slip, {}, 0, o.structural);
  sim::DrumCleat cleat;
  cleat.drum_radius = kDrumRadius;
  cleat.tyre_radius = truth[model::Idx(model::P::R0)];
  cleat.start = -0.3;
  cleat.duration = 0.2;
  cleat.fs = 5000;
  std::normal_distribution<double> g(0.0, 1.0);
  if (o.effects.Has(model::Extension::drum_unevenness)) {
    cleat.unevenness = sim::DrumHarmonics(model::DrumHarmonicsOf(truth).data(), 2, kDrumRadius);
    cleat.preroll = 0.15;
  }
  const sim::DrumRun run = sim::SimulateDrumCleat(model::RingOf(truth), setup.contact, setup.tandem, cleat);
  const std::vector<double> fx = RigResonance(run.fx, cleat.fs, o, truth, model::P::rig_gain_fx),
                            fy = RigResonance(run.fy, cleat.fs, o, truth, model::P::rig_gain_fy),
                            fz = RigResonance(run.fz, cleat.fs, o, truth, model::P::rig_gain_fz);
  // The static level in W axes, as the rig reports it: the load along the
  // road's normal and the rolling tyre's lateral force (its camber thrust).
  const model::RingForces<double> f0 = model::StaticContactForces(setup.contact, model::RingOf(truth));
  const model::YZ<double> level = model::RoadFromWheel(f0.fy, f0.fz, camber);
  std::vector<std::vector<double>> cols(o.drum_moments ? 7 : 4);
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    cols[0].push_back(run.t[i]);
    cols[1].push_back(fx[i] + f0.fx + noise.fx * g(rng));
    cols[2].push_back(fy[i] + level.y + noise.fy * g(rng));
    cols[3].push_back(fz[i] + level.z + noise.fz * g(rng));
  }
  if (!o.drum_moments) return {{"t", "fx", "fy", "fz"}, {"s", "N", "N", "N"}, cols};
  // The moments at the wheel centre, W axes (the rig's mode is in the
  // force channels only), with the static moment of the contact's forces.
  const model::YZ<double> moment = model::RoadFromWheel(f0.my, f0.mz, camber);
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    cols[4].push_back(run.mx[i] + f0.mx + noise.mx * g(rng));
    cols[5].push_back(run.my[i] + moment.y + noise.mx * g(rng));
    cols[6].push_back(run.mz[i] + moment.z + noise.mx * g(rng));
  }
  return {{"t", "fx", "fy", "fz", "mx", "my", "mz"}, {"s", "N", "N", "N", "Nm", "Nm", "Nm"}, cols};
}

// The base property file of a drum campaign: the slip forces' truth.
std::string BasePropertyFile(const Options& o) {
  std::ostringstream f;
  f << "[MDI_HEADER]\nFILE_TYPE                ='tir'\nFILE_VERSION             = 3.0\nFILE_FORMAT              ='ASCII'\n"
    << "$ Written by mcswift synth (seed " << o.seed << "): the Magic Formula behind the drum runs' slip forces\n"
    << "[UNITS]\nLENGTH                   ='meter'\nFORCE                    ='newton'\nANGLE                    ='radian'\n"
    << "MASS                     ='kg'\nTIME                     ='second'\n";
  std::string section;
  for (const model::MagicFormulaKey& k : model::kMagicFormulaKeys) {
    if (section != k.section) {
      section = k.section;
      f << "[" << section << "]\n";
    }
    std::string key = k.key;
    key.resize(25, ' ');
    f << key << "= " << data::ShortestNumber(o.slip.*k.field) << "\n";
  }
  if (o.structural.longitudinal > 0 || o.structural.yaw > 0) f << "[STRUCTURAL]\n";
  if (o.structural.longitudinal > 0)
    f << "LONGITUDINAL_STIFFNESS   = " << data::ShortestNumber(o.structural.longitudinal) << "\n";
  if (o.structural.yaw > 0) f << "YAW_STIFFNESS            = " << data::ShortestNumber(o.structural.yaw) << "\n";
  return f.str();
}

// The file name and text of a table in the campaign's channel format.
std::pair<std::string, std::string> ChannelFile(const Options& o, const std::string& stem,
                                                const std::string& id, const Table& t) {
  if (o.format == Format::csv)
    return {stem + ".csv", data::FormatChannelCsv(t.names, t.units, t.cols)};
  data::TydexMeta meta;
  meta.measid = id;
  meta.supplier = "mcswift synth";
  meta.comments = {"Synthetic measurement written by mcswift synth (seed " +
                   std::to_string(o.seed) + "); the planted truth is in truth.json."};
  return {stem + ".tdx", data::FormatTydex(meta, t.names, t.units, t.cols)};
}

}  // namespace

Noise Noise::Scaled(double level) const {
  Noise n = *this;
  n.fz *= level;
  n.fy *= level;
  n.mx *= level;
  n.axle_height *= level;
  n.re *= level;
  n.hysteresis *= level;
  n.position_spread *= level;
  n.footprint *= level;
  n.fx *= level;
  return n;
}

const std::vector<std::string>& SupportedTypes() {
  static const std::vector<std::string> types{"static_load", "rolling_radius", "footprint", "step",
                                              "cleat_fixed_axle", "relaxation", "drum_cleat"};
  return types;
}

const std::vector<std::string>& DefaultTypes() {
  static const std::vector<std::string> types{"static_load", "rolling_radius", "footprint", "step",
                                              "cleat_fixed_axle", "relaxation"};
  return types;
}

namespace {

// Throws std::invalid_argument for an experiment type synth cannot write.
void CheckTypes(const std::vector<std::string>& types) {
  for (const std::string& t : types)
    if (std::find(SupportedTypes().begin(), SupportedTypes().end(), t) == SupportedTypes().end())
      throw std::invalid_argument("synth cannot write experiment type '" + t +
                                  "' in this version (supported: static_load, rolling_radius, footprint, step, "
                                  "cleat_fixed_axle, relaxation, drum_cleat)");
}

// What every experiment family needs while it writes its part of the
// campaign: its channel or image files into `files`, its entries into the
// campaign.yaml text `yaml`.
struct CampaignContext {
  const Options& o;
  const Noise& noise;
  const model::ParamVector& truth;  // the planted truth (PlantedTruth)
  FileSet& files;
  std::ostringstream& yaml;
};

// Stores a table as a channel file of the campaign; returns its path.
std::string AddChannelFile(const CampaignContext& c, const std::string& stem, const std::string& id, const Table& t) {
  const auto [path, text] = ChannelFile(c.o, stem, id, t);
  c.files[path] = text;
  return path;
}

// Marks experiment `id` as held out in campaign.yaml when the options list it.
void MarkHoldout(const CampaignContext& c, const std::string& id) {
  if (std::find(c.o.holdout.begin(), c.o.holdout.end(), id) != c.o.holdout.end()) c.yaml << "    holdout: true\n";
}

// campaign.yaml up to its experiment list: the tyre (and the base property
// file when there are drum runs).
std::string CampaignHeader(const Options& o, bool base_property_file) {
  std::ostringstream y;
  y << "# Synthetic campaign written by mcswift synth (seed " << o.seed << ", noise level "
    << data::ShortestNumber(o.noise_level) << ").\n# The planted truth is in truth.json.\n";
  y << "tire:\n  name: synthetic 120/70ZR17 front (seed " << o.seed << ")\n";
  y << "  unloaded_radius: " << data::ShortestNumber(o.truth[model::Idx(model::P::R0)]) << " m\n";
  y << "  width: " << data::ShortestNumber(o.width) << " m\n  pressure: 250 kPa\n";
  y << "  nominal_load: " << data::ShortestNumber(o.nominal_load) << " N\n";
  if (base_property_file) y << "  base_property_file: base.tir\n";
  y << "experiments:\n";
  return y.str();
}

// Adds the static loading loops: every load case at every camber.
void AddStaticLoops(const CampaignContext& c, std::mt19937& rng) {
  for (char lc : c.o.load_cases) {
    for (double camber : c.o.cambers_deg) {
      const std::string id = std::string("static_") + char(std::tolower(lc)) + "_" + data::ShortestNumber(camber);
      const std::string path =
          AddChannelFile(c, "static/" + id, id, StaticTable(c.o, c.truth, c.noise, lc, camber * kDeg, rng));
      c.yaml << "  - id: " << id << "\n    type: static_load\n    load_case: " << lc
             << "\n    camber: " << data::ShortestNumber(camber) << " deg\n    data: " << path << "\n";
      MarkHoldout(c, id);
    }
  }
}

// Adds the rolling radius sweep.
void AddRollingRadius(const CampaignContext& c, std::mt19937& rng) {
  const std::string path = AddChannelFile(c, "rolling/re", "re_sweep", RollingTable(c.o, c.truth, c.noise, rng));
  c.yaml << "  - id: re_sweep\n    type: rolling_radius\n    data: " << path << "\n";
  MarkHoldout(c, "re_sweep");
}

// Adds the footprint scans.
void AddFootprints(const CampaignContext& c) {
  // Scans at 0.2 mm/px (JPEG): four loads at four cambers, and repeated prints of
  // two conditions for the repeatability. Their own random stream, so the
  // other experiments do not change when footprints are asked for.
  std::mt19937 frng(c.o.seed * 7919u + 17u);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const model::TireParams<double> p = model::Unpack(c.truth.data());
  const model::Switches sw = model::Switches::From(c.o.effects);
  const double k = std::sqrt(3.14159265358979323846 / 4);
  struct Print {
    double fz, camber_deg;
    char copy;
  };
  std::vector<Print> prints;
  for (double fz : {700.0, 1300.0, 2000.0, 2600.0})
    for (double camber : {0.0, 15.0, 30.0, 45.0}) prints.push_back({fz, camber, 'a'});
  for (char copy : {'b', 'c'}) prints.push_back({1300, 0, copy});
  prints.push_back({1300, 30, 'b'});
  for (const Print& pr : prints) {
    footprints::PrintStyle s;
    const double a = model::ContactHalfLength(p, sw, pr.fz, pr.camber_deg * kDeg) * (1 + c.noise.footprint * g(frng));
    const double b = model::ContactHalfWidth(p, pr.fz) * (1 + c.noise.footprint * g(frng));
    s.length_m = 2 * a / k;
    s.width_m = 2 * b / k;
    s.scale_m_per_px = 2e-4;
    s.groove_width_m = 3e-3;
    s.heading_deg = -10 + 20 * u(frng);
    s.void_ratio = 0.22 + 0.16 * u(frng);
    s.noise = 0.03 * std::max(1.0, c.o.noise_level);
    s.blur_px = 0.8;
    s.seed = static_cast<std::uint32_t>(frng());
    const std::string id = "fp_" + data::ShortestNumber(pr.fz) + "_" + data::ShortestNumber(pr.camber_deg) +
                           "_" + std::string(1, pr.copy);
    // JPEG as a scanner saves it: a tenth of the PNG's size with this noise.
    const std::vector<uchar> jpg = footprints::EncodeJpegBytes(footprints::RenderPrint(s).image, 92);
    const std::string path = "footprints/" + id + ".jpg";
    c.files[path] = std::string(jpg.begin(), jpg.end());
    c.yaml << "  - id: " << id << "\n    type: footprint\n    image: " << path << "\n    load: "
           << data::ShortestNumber(pr.fz) << " N\n    camber: " << data::ShortestNumber(pr.camber_deg)
           << " deg\n    load_case: Z\n    scale: 0.2 mm/px\n";
    MarkHoldout(c, id);
  }
}

// Adds the steps and the fixed-axle cleats (either or both), load by load.
void AddStepsAndCleats(const CampaignContext& c, bool steps, bool cleats) {
  // Seed conditions: steps of 10, 20, 30 mm at 700, 1300, 2000 N; a cleat
  // of 10 x 25 mm at cambers 0-15 deg. Their own random stream.
  std::mt19937 erng(c.o.seed * 104729u + 3u);
  for (double fz0 : {700.0, 1300.0, 2000.0}) {
    if (steps)
      for (double h_mm : {10.0, 20.0, 30.0}) {
        const std::string id = "step_" + data::ShortestNumber(h_mm) + "_" + data::ShortestNumber(fz0);
        const std::string path = AddChannelFile(c, "envelope/" + id, id,
                                                StepTable(c.truth, c.o.effects, c.noise, h_mm * 1e-3, fz0, erng));
        c.yaml << "  - id: " << id << "\n    type: step\n    height: " << data::ShortestNumber(h_mm)
               << " mm\n    load: " << data::ShortestNumber(fz0) << " N\n    camber: 0 deg\n    data: " << path << "\n";
        MarkHoldout(c, id);
      }
    if (cleats)
      for (double camber : {0.0, 5.0, 10.0, 15.0}) {
        const std::string id = "cleat_10_" + data::ShortestNumber(fz0) + "_" + data::ShortestNumber(camber);
        const std::string path =
            AddChannelFile(c, "envelope/" + id, id,
                           CleatTable(c.truth, c.o.effects, c.noise, 0.01, 0.025, fz0, camber * kDeg, erng));
        c.yaml << "  - id: " << id << "\n    type: cleat_fixed_axle\n    height: 10 mm\n    length: 25 mm\n    load: "
               << data::ShortestNumber(fz0) << " N\n    camber: " << data::ShortestNumber(camber)
               << " deg\n    data: " << path << "\n";
        MarkHoldout(c, id);
      }
  }
}

// Adds the relaxation runs.
void AddRelaxation(const CampaignContext& c) {
  // Seed conditions (table 3.4): cambers 5, 10, 15 deg at 700, 1300, 2000 N.
  constexpr std::array<double, 3> kCambers{5.0, 10.0, 15.0}, kLoads{700.0, 1300.0, 2000.0};
  std::mt19937 rrng(c.o.seed * 15485863u + 11u);
  const model::TireParams<double> p = model::Unpack(c.truth.data());
  const model::Switches sw = model::Switches::From(c.o.effects);
  double common_end = std::numeric_limits<double>::infinity();
  for (double camber : kCambers)
    for (double fz : kLoads)
      common_end = std::min(common_end,
                            RelaxationEnd(model::RelaxationLength(p, sw, fz, camber * kDeg, c.o.nominal_load)));
  const PlankShape plank(
      c.o.effects.Has(model::Extension::plank_unevenness) ? c.truth[model::Idx(model::P::plank_unevenness)] : 0.0,
      kRelaxationStart, common_end);
  for (double camber : kCambers)
    for (double fz : kLoads) {
      const std::string id = "relax_" + data::ShortestNumber(camber) + "_" + data::ShortestNumber(fz);
      const std::string path =
          AddChannelFile(c, "relaxation/" + id, id,
                         RelaxationTable(c.truth, c.o.effects, c.noise, fz, camber * kDeg, c.o.nominal_load, plank, rrng));
      c.yaml << "  - id: " << id << "\n    type: relaxation\n    load: " << data::ShortestNumber(fz)
             << " N\n    camber: " << data::ShortestNumber(camber) << " deg\n    speed: 45 mm/s\n    data: " << path
             << "\n";
      MarkHoldout(c, id);
    }
}

// Adds the drum cleat runs.
void AddDrumRuns(const CampaignContext& c) {
  std::mt19937 drng(c.o.seed * 2654435761u + 17u);
  for (double camber : c.o.drum_cambers_deg)
    for (double kmh : c.o.drum_speeds_kmh) {
      const std::string id = "drum_" + data::ShortestNumber(camber) + "_" + data::ShortestNumber(kmh);
      const std::string path =
          AddChannelFile(c, "drum/" + id, id, DrumTable(c.o, c.truth, c.noise, camber * kDeg, kmh / 3.6, drng));
      c.yaml << "  - id: " << id << "\n    type: drum_cleat\n    load: " << data::ShortestNumber(c.o.nominal_load)
             << " N\n    camber: " << data::ShortestNumber(camber) << " deg\n    speed: " << data::ShortestNumber(kmh)
             << " km/h\n    drum_radius: " << data::ShortestNumber(kDrumRadius)
             << " m\n    cleat: {height: 6 mm, length: 25 mm}\n    data: " << path << "\n";
      MarkHoldout(c, id);
    }
}

// truth.json: the seed, the planted mechanisms, the planted truth and the noise.
std::string TruthJson(const Options& o, const model::ParamVector& truth_x, const Noise& noise) {
  nlohmann::ordered_json truth;
  truth["seed"] = o.seed;
  truth["extensions"] = o.effects.Names(model::MechanismKind::tyre_mechanism);
  truth["artefacts"] = o.effects.Names(model::MechanismKind::rig_artefact);
  // A planted law beyond the catalogue, as diagnosis.json's `variations`
  // reports one: the relative change per unit of the condition.
  nlohmann::ordered_json variations = nlohmann::ordered_json::array();
  if (const std::optional<model::Variation>& v = o.effects.variation()) {
    const model::VariationCoefficient c = model::CoefficientOf(*v, truth_x);
    variations.push_back({{"parameter", std::string(model::Spec(v->target).name)},
                          {"with", std::string(model::ConditionKey(v->with))},
                          {"form", v->order > 1 ? "quadratic" : "linear"},
                          {"coefficient", {{"value", c.value}, {"unit", c.unit}}}});
  }
  truth["variations"] = variations;
  nlohmann::ordered_json params;
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    const model::ParamSpec& s = model::kParamSpecs[i];
    params[std::string(s.name)] = {{"value", truth_x[i]}, {"unit", std::string(s.unit)}};
  }
  truth["parameters"] = params;
  truth["noise"] = {{"level", o.noise_level},       {"fz_N", noise.fz},
                    {"fy_N", noise.fy},             {"mx_Nm", noise.mx},
                    {"axle_height_m", noise.axle_height}, {"re_m", noise.re},
                    {"hysteresis", noise.hysteresis}, {"position_spread", noise.position_spread},
                    {"footprint_rel", noise.footprint}, {"fx_N", noise.fx},
                    {"air_spring_N_per_m", noise.air_spring}, {"air_spring_lag_m", noise.air_spring_lag}};
  return truth.dump(2) + "\n";
}

}  // namespace

FileSet MakeCampaign(const Options& o) {
  const std::vector<std::string> types = o.experiments.empty() ? DefaultTypes() : o.experiments;
  CheckTypes(types);
  const auto want = [&](const std::string& t) {
    return std::find(types.begin(), types.end(), t) != types.end();
  };
  const Noise noise = o.noise.Scaled(o.noise_level);
  std::mt19937 rng(o.seed);
  const model::ParamVector truth_x = PlantedTruth(o);
  FileSet files;
  std::ostringstream y;
  y << CampaignHeader(o, want("drum_cleat"));
  if (want("drum_cleat")) files["base.tir"] = BasePropertyFile(o);
  const CampaignContext c{o, noise, truth_x, files, y};
  // The static loops and the rolling radius share the campaign's random
  // stream (in this order); every other family has its own.
  if (want("static_load")) AddStaticLoops(c, rng);
  if (want("rolling_radius")) AddRollingRadius(c, rng);
  if (want("footprint")) AddFootprints(c);
  if (want("step") || want("cleat_fixed_axle")) AddStepsAndCleats(c, want("step"), want("cleat_fixed_axle"));
  if (want("relaxation")) AddRelaxation(c);
  if (want("drum_cleat")) AddDrumRuns(c);
  files["campaign.yaml"] = y.str();
  files["truth.json"] = TruthJson(o, truth_x, noise);
  return files;
}

model::ParamVector PlantedTruth(const Options& o) {
  model::ParamVector truth = o.truth;
  for (std::size_t k = 0; k < model::kNumExtensions; ++k) {
    const model::ExtensionSpec& spec = model::Catalogue()[k];
    if (!o.effects.Has(static_cast<model::Extension>(k)) || spec.params.empty()) continue;
    if (spec.kind == model::MechanismKind::parameter_variation) continue;  // PlantVariation sets its size
    // Its sizes (the planted parameters whose default is zero: no effect)
    // all zero: the nominal size, and the nominal of every other planted
    // parameter still at its default (a rig mode's frequency).
    const auto is_size = [](const model::Plant& plant) { return model::Spec(plant.param).default_value == 0; };
    if (!std::all_of(spec.plants.begin(), spec.plants.end(), [&](const model::Plant& plant) {
          return !is_size(plant) || truth[model::Idx(plant.param)] == 0;
        }))
      continue;
    for (const model::Plant& plant : spec.plants) {
      const model::ParamSpec& ps = model::Spec(plant.param);
      if (ps.owner == static_cast<model::Extension>(k) &&
          (is_size(plant) || truth[model::Idx(plant.param)] == ps.default_value))
        truth[model::Idx(plant.param)] = plant.nominal;
    }
  }
  return truth;
}

std::vector<model::P> PlantDrawn(model::Extension e, std::mt19937& rng, Options& o) {
  std::uniform_real_distribution<double> u(0, 1);
  o.effects = o.effects.With(e);
  std::vector<model::P> set;
  for (const model::Plant& plant : model::Spec(e).plants) {
    o.truth[model::Idx(plant.param)] = plant.lower + (plant.upper - plant.lower) * u(rng);
    set.push_back(plant.param);
  }
  return set;
}

void PlantArtefacts(std::string_view text, Options& o) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    const std::string_view name = item.substr(0, eq);
    const std::optional<model::Extension> e = model::ExtensionByName(name);
    if (!e || model::Spec(*e).kind != model::MechanismKind::rig_artefact) {
      std::string known;
      for (const model::ExtensionSpec& spec : model::Catalogue())
        if (spec.kind == model::MechanismKind::rig_artefact) known += " " + std::string(spec.name);
      throw std::invalid_argument("unknown rig artefact '" + std::string(name) + "' (known:" +
                                  (known.empty() ? " none" : known) + ")");
    }
    o.effects = o.effects.With(*e);
    if (eq != std::string_view::npos) {
      const std::string value(item.substr(eq + 1));
      char* rest = nullptr;
      const double v = std::strtod(value.c_str(), &rest);
      if (value.empty() || *rest != '\0' || !std::isfinite(v) || model::Spec(*e).plants.empty())
        throw std::invalid_argument("--artefact " + std::string(item) + ": '" + value + "' is not a number in SI");
      o.truth[model::Idx(model::Spec(*e).plants.front().param)] = v;
    }
    start = end + 1;
  }
}

void PlantVariation(std::string_view text, Options& o) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("--vary " + std::string(text) + ": " + why);
  };
  const std::size_t tilde = text.find('~'), eq = text.find('=');
  if (tilde == std::string_view::npos || eq == std::string_view::npos || eq < tilde)
    fail("expected PARAM~CONDITION=K, e.g. c_y~fz=3e-4 (K per N of load, or per rad of camber)");
  const std::string name(text.substr(0, tilde));
  std::string cond(text.substr(tilde + 1, eq - tilde - 1));
  model::Variation v;
  if (cond.size() > 2 && cond.compare(cond.size() - 2, 2, "^2") == 0) v.order = 2, cond.resize(cond.size() - 2);
  const std::optional<model::P> target = model::ParamByName(name);
  if (!target || std::find(model::kVariationTargets.begin(), model::kVariationTargets.end(), *target) ==
                     model::kVariationTargets.end()) {
    std::string known;
    for (model::P p : model::kVariationTargets) known += " " + std::string(model::Spec(p).name);
    fail("'" + name + "' is not a parameter a variation acts on (known:" + known + ")");
  }
  v.target = *target;
  if (cond == "fz") v.with = model::Condition::load, v.x0 = o.nominal_load;
  else if (cond == "camber") v.with = model::Condition::camber;
  else fail("'" + cond + "' is not a condition of the static experiments (known: fz, camber)");
  const std::string value(text.substr(eq + 1));
  char* rest = nullptr;
  const double k = std::strtod(value.c_str(), &rest);
  if (value.empty() || *rest != '\0' || !std::isfinite(k)) fail("'" + value + "' is not a number");
  // K is the relative change per unit of the condition (INTERFACES.md); the
  // model's coefficient is per unit of its argument u (model::CoefficientOf).
  o.effects = o.effects.With(v);
  o.truth[model::Idx(v.order > 1 ? model::P::var_k2 : model::P::var_k1)] =
      k / model::CoefficientOf(v, o.truth).per_model_unit;
}

}  // namespace mcswift::synth
