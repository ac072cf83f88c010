#include "pipeline/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "data/error.h"
#include "fit/modal.h"
#include "footprints/footprint.h"

namespace mcswift::pipeline {

using fit::DrumRunData;
using fit::EnvelopeRun;
using fit::EnvelopeSample;
using fit::ExperimentData;
using fit::FootprintSample;
using fit::Measurements;
using fit::StaticSample;

namespace {
model::LoadCase ToModel(data::LoadCaseTag t) {
  switch (t) {
    case data::LoadCaseTag::Z: return model::LoadCase::Z;
    case data::LoadCaseTag::R: return model::LoadCase::R;
    case data::LoadCaseTag::C: return model::LoadCase::C;
  }
  return model::LoadCase::Z;
}
// The image of a footprint experiment through footprints/: a scan (scale or
// dpi), a photograph (checkerboard marker) or a pressure map (pitch; an image
// in counts of pressure_scale, or a .csv grid), with the outline image when
// asked. A failed analysis is the user's input error, naming the image.
footprints::Footprint AnalyseFootprint(const data::Experiment& ex, bool debug_image) {
  footprints::AnalysisOptions o;
  o.debug_image = debug_image;
  if (ex.q.count("heading")) o.heading_deg = ex.Get("heading") * 180 / 3.14159265358979323846;
  o.edge_fraction = ex.GetOr("edge_fraction", o.edge_fraction);
  o.scale_m_per_px = ex.GetOr("scale", 0.0);
  if (ex.q.count("marker.size"))
    o.board = footprints::Checkerboard{static_cast<int>(ex.Get("marker.cols")),
                                       static_cast<int>(ex.Get("marker.rows")), ex.Get("marker.size")};
  try {
    return footprints::AnalyseFile(ex.image_file, o, ex.GetOr("pitch", 0.0), ex.GetOr("pressure_scale", 1.0));
  } catch (const footprints::FootprintError& e) {
    data::Fail(ex.image_file, 0, "", "", std::string(e.what()) + " (experiment '" + ex.id + "')");
  }
}

// The outline image at the 360 px the report shows it, as PNG (the
// full-size image is not kept).
FootprintOutline Outline(const std::string& id, const footprints::Footprint& print) {
  cv::Mat small;
  const double k = 360.0 / print.debug.cols;
  cv::resize(print.debug, small, cv::Size(), k, k, cv::INTER_AREA);
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s: 2a = %.1f mm, 2b = %.1f mm", id.c_str(), 2e3 * print.a_m, 2e3 * print.b_m);
  return {caption, footprints::EncodePng(small)};
}

// Travel channels must increase: the tyre rolls once over the rig.
const std::vector<double>& IncreasingX(const data::Experiment& ex, const std::string& what,
                                       const std::string& channel = "x") {
  const data::ChannelTable& ch = ex.channels;
  const auto& x = ch.Get(channel);
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1]))
      data::Fail(ch.file, ch.lines[i], channel, std::to_string(x[i]),
                 "the " + what + " must increase monotonically (experiment '" + ex.id + "')");
  return x;
}

// A step or cleat run: x must increase (the tyre rolls over the obstacle
// once); the level before the obstacle comes from the run's first 5 cm.
EnvelopeRun EnvelopeRunOf(const data::Experiment& ex) {
  const data::ChannelTable& ch = ex.channels;
  const auto& x = IncreasingX(ex, "axle travel");
  const auto& z = ch.Get("axle_height");
  const auto& fz = ch.Get("fz");
  EnvelopeRun run;
  run.fixed_axle = ex.type == data::ExperimentType::cleat_fixed_axle;
  run.road = run.fixed_axle ? model::Road::Cleat(ex.Get("height"), ex.Get("length"))
                            : model::Road::Step(ex.Get("height"));
  run.camber = ex.GetOr("camber", 0.0);
  run.has_fx = ch.Has("fx");
  double z0 = 0, f0 = 0;
  int n0 = 0;
  for (std::size_t i = 0; i < x.size() && x[i] < x[0] + 0.05; ++i) z0 += z[i], f0 += fz[i], ++n0;
  z0 /= n0;
  f0 /= n0;
  if (x.front() > -0.05)
    data::Fail(ch.file, ch.lines[0], "x", std::to_string(x.front()),
               "the run must start at least 5 cm before the obstacle (experiment '" + ex.id + "')");
  run.fz0 = run.fixed_axle ? ex.Get("load") : f0;
  for (std::size_t i = 0; i < x.size(); ++i)
    run.samples.push_back({x[i], fz[i], z[i] - z0, run.has_fx ? ch.Get("fx")[i] : 0.0});
  return run;
}

// Uniform sampling is required (the rate sets the simulation's output);
// forces are taken about the static level before the cleat.
DrumRunData DrumRunOf(const data::Experiment& ex) {
  const data::ChannelTable& ch = ex.channels;
  const auto& t = IncreasingX(ex, "time", "t");
  DrumRunData d;
  d.fz0 = ex.Get("load");
  d.camber = ex.GetOr("camber", 0.0);
  d.speed = ex.Get("speed");
  d.cleat_height = ex.Get("cleat.height");
  d.cleat_length = ex.Get("cleat.length");
  d.drum_radius = ex.Get("drum_radius");
  const std::size_t n = t.size();
  if (n < 100)
    data::Fail(ch.file, 0, "t", std::to_string(n) + " rows",
               "a drum run needs at least 100 samples (experiment '" + ex.id + "')");
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  for (std::size_t i = 1; i < n; ++i)
    if (std::abs(t[i] - t[i - 1] - dt) > 0.01 * dt)
      data::Fail(ch.file, ch.lines[i], "t", std::to_string(t[i]),
                 "drum runs must be sampled uniformly (experiment '" + ex.id + "')");
  d.fs = 1 / dt;
  const std::size_t head = fit::HeadSamples(n);
  using Record = std::pair<const char*, std::vector<double>*>;
  for (const auto& [name, out] : {Record{"fx", &d.fx}, Record{"fy", &d.fy}, Record{"fz", &d.fz}, Record{"mx", &d.mx},
                                  Record{"my", &d.my}, Record{"mz", &d.mz}}) {
    if (name[0] == 'm' && !ch.Has(name)) continue;  // the moments are optional
    const auto& v = ch.Get(name);
    double mean = 0;
    for (std::size_t i = 0; i < head; ++i) mean += v[i];
    mean /= static_cast<double>(head);
    for (double x : v) out->push_back(x - mean);
  }
  // The cleat's arrival: the first sample where fz leaves its noise band
  // (the noise from second differences, blind to the slow signal).
  const double s = fit::RobustNoise(d.fz);
  d.arrival = static_cast<double>(n) * dt;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(d.fz[i]) > 10 * s + 1e-9) {
      d.arrival = static_cast<double>(i) * dt;
      break;
    }
  return d;
}

}  // namespace

void UseMagicFormulaOf(const data::TirFile& tir, const std::string& file, Measurements& m) {
  m.base_property_file = file;
  m.magic_formula_missing.clear();
  m.magic_formula.reset();
  model::MagicFormula mf;
  for (const model::MagicFormulaKey& k : model::kMagicFormulaKeys) {
    if (const auto v = tir.Si(k.section, k.key))
      mf.*k.field = *v;
    else if (k.required)
      m.magic_formula_missing.push_back(std::string("[") + k.section + "] " + k.key);
  }
  // A car-form file (no PCY2): MF 6.1's camber through the slip angle's shift.
  mf.camber_shift = !tir.Si("LATERAL_COEFFICIENTS", "PCY2");
  mf.sin_camber = tir.Si("MODEL", "FITTYP").value_or(0.0) >= 61;
  if (m.magic_formula_missing.empty()) m.magic_formula = mf;
  m.structural.longitudinal = tir.Si("STRUCTURAL", "LONGITUDINAL_STIFFNESS").value_or(0.0);
  m.structural.yaw = tir.Si("STRUCTURAL", "YAW_STIFFNESS").value_or(0.0);
}

void RequireSlipModel(const Measurements& m, bool linear_slip) {
  if (linear_slip || m.magic_formula_missing.empty()) return;
  bool drum = false;
  for (const ExperimentData& e : m.experiments) drum = drum || !e.drum_runs.empty();
  if (!drum) return;
  std::string keys;
  for (const std::string& k : m.magic_formula_missing) keys += (keys.empty() ? "" : ", ") + k;
  throw data::InputError(data::Where(m.base_property_file, 0, keys, "",
                                     "missing: the drum cleat's Magic Formula slip forces need these keys (or "
                                     "--linear-slip for linear slip stiffnesses)"));
}

Measurements FromCampaign(const data::Campaign& campaign, std::vector<FootprintOutline>* outlines) {
  const bool keep_outlines = outlines != nullptr;
  Measurements m;
  m.tire_name = campaign.tire.name;
  m.nominal_load = campaign.tire.nominal_load;
  m.unloaded_radius = campaign.tire.unloaded_radius;
  m.width = campaign.tire.width;
  if (!campaign.tire.base_property_file.empty()) {
    const data::TirFile tir = data::TirFile::Read(campaign.tire.base_property_file);
    const auto pky1 = tir.Si("LATERAL_COEFFICIENTS", "PKY1"), pky2 = tir.Si("LATERAL_COEFFICIENTS", "PKY2");
    const auto fz0 = tir.Si("VERTICAL", "FNOMIN");
    if (pky1 && pky2 && fz0 && *pky2 != 0 && *fz0 > 0)
      m.cornering = model::CorneringStiffnessLaw{*pky1, *pky2, tir.Si("LATERAL_COEFFICIENTS", "PKY4").value_or(2.0), *fz0};
    UseMagicFormulaOf(tir, campaign.tire.base_property_file, m);
  }
  for (const data::Experiment& ex : campaign.experiments) {
    ExperimentData e;
    e.id = ex.id;
    e.type = ex.type;
    e.holdout = ex.holdout;
    e.camber = ex.GetOr("camber", 0.0);
    const data::ChannelTable& ch = ex.channels;
    if (ex.type == data::ExperimentType::static_load) {
      const bool from_height = ch.Has("axle_height");
      const auto& v = ch.Get(from_height ? "axle_height" : "deflection");
      const auto& fz = ch.Get("fz");
      const auto& fy = ch.Get("fy");
      const bool has_mx = ch.Has("mx");
      for (std::size_t i = 0; i < ch.rows(); ++i) {
        StaticSample s;
        s.load_case = ToModel(*ex.load_case);
        s.camber = e.camber;
        s.hub_height = ex.GetOr("hub_rotation_height", 0.0);
        s.from_axle_height = from_height;
        s.axle_height_or_deflection = v[i];
        s.fz = fz[i];
        s.fy = fy[i];
        s.has_mx = has_mx;
        s.mx = has_mx ? ch.Get("mx")[i] : 0.0;
        if (ch.Has("position")) {
          const double pv = ch.Get("position")[i];
          auto it = std::find(m.position_values.begin(), m.position_values.end(), pv);
          if (it == m.position_values.end()) {
            if (static_cast<int>(m.position_values.size()) == fit::kMaxPositions)
              data::Fail(ch.file, ch.lines[i], "position", std::to_string(pv),
                         "more than " + std::to_string(fit::kMaxPositions) +
                             " circumferential positions in the campaign");
            m.position_values.push_back(pv);
            it = m.position_values.end() - 1;
          }
          s.position = static_cast<int>(it - m.position_values.begin());
        }
        e.static_samples.push_back(s);
      }
      MarkBranches(e.static_samples);
    } else if (ex.type == data::ExperimentType::rolling_radius) {
      const auto& fz = ch.Get("fz");
      const auto& camber = ch.Get("camber");
      const auto& re = ch.Get("re");
      for (std::size_t i = 0; i < ch.rows(); ++i) e.rolling_samples.push_back({fz[i], camber[i], re[i]});
    } else if (ex.type == data::ExperimentType::step || ex.type == data::ExperimentType::cleat_fixed_axle) {
      e.envelope_runs.push_back(EnvelopeRunOf(ex));
    } else if (ex.type == data::ExperimentType::relaxation) {
      const auto& x = IncreasingX(ex, "travelled distance");
      e.relaxation_runs.push_back(
          {ex.Get("load"), e.camber, x, ch.Get("fy"), ch.Has("fz") ? ch.Get("fz") : std::vector<double>{}});
    } else if (ex.type == data::ExperimentType::footprint) {
      const footprints::Footprint print = AnalyseFootprint(ex, keep_outlines);
      e.footprint_samples.push_back({ex.Get("load"), e.camber, print});  // the measures, not the image
      if (keep_outlines && !print.debug.empty()) outlines->push_back(Outline(e.id, print));
    } else if (ex.type == data::ExperimentType::drum_cleat) {
      e.drum_runs.push_back(DrumRunOf(ex));
    } else {
      e.supported = false;
    }
    m.experiments.push_back(std::move(e));
  }
  m.num_positions = std::max<int>(1, static_cast<int>(m.position_values.size()));
  return m;
}

void MarkBranches(std::vector<fit::StaticSample>& samples) {
  const std::size_t n = samples.size();
  if (n < 8) return;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = samples[i].axle_height_or_deflection;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double noise = fit::RobustNoise(x);
  const double band = std::max(5 * (std::isfinite(noise) ? noise : 0.0), 0.02 * (*hi - *lo));
  if (!(band > 0)) return;
  // The turning points: a zig-zag with a dead band.
  std::vector<std::size_t> turns;
  int dir = 0;
  std::size_t ext = 0, lo_i = 0, hi_i = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (dir == 0) {
      if (x[i] < x[lo_i]) lo_i = i;
      if (x[i] > x[hi_i]) hi_i = i;
      if (x[i] - x[lo_i] > band) dir = +1, turns.push_back(lo_i), ext = hi_i;
      else if (x[hi_i] - x[i] > band) dir = -1, turns.push_back(hi_i), ext = lo_i;
      continue;
    }
    if ((x[i] - x[ext]) * dir > 0) ext = i;
    else if ((x[ext] - x[i]) * dir > band) turns.push_back(ext), dir = -dir, ext = i;
  }
  if (turns.empty()) return;
  // Each segment from a turning point to the next; its direction, and which
  // direction loads (Fz grows along it).
  double loads = 0;
  for (std::size_t k = 0; k < turns.size(); ++k) {
    const std::size_t a = turns[k], b = k + 1 < turns.size() ? turns[k + 1] : n - 1;
    loads += (x[b] > x[a] ? 1.0 : -1.0) * (samples[b].fz - samples[a].fz);
  }
  const int loading_dir = loads >= 0 ? 1 : -1;
  for (std::size_t k = 0; k < turns.size(); ++k) {
    const std::size_t a = turns[k], b = k + 1 < turns.size() ? turns[k + 1] : n;
    const int d = (k + 1 < turns.size() ? x[turns[k + 1]] > x[a] : x[n - 1] > x[a]) ? 1 : -1;
    // From this reversal to the next (the last branch: to its last sample).
    const double end = b < n ? x[b] : x[n - 1];
    const double span = std::abs(end - x[a]) > 0 ? std::abs(end - x[a]) : 1.0;
    for (std::size_t i = a; i < b; ++i) {
      samples[i].branch = d * loading_dir;
      samples[i].branch_position = std::min(1.0, std::abs(x[i] - x[a]) / span);
    }
  }
}

}  // namespace mcswift::pipeline
