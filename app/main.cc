// The mcswift command line (INTERFACES.md). Links the libraries as an outside
// user would; all physics and fitting live in them.
#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "data/campaign.h"
#include "data/error.h"
#include "data/text.h"
#include "data/tir.h"
#include "data/units.h"
#include "fit/measurements.h"
#include "fit/static_fit.h"
#include "footprints/footprint.h"
#include "model/extensions.h"
#include "reports/diagnosis_json.h"
#include "reports/findings.h"
#include "reports/fit_source.h"
#include "reports/html_report.h"
#include "reports/results.h"
#include "reports/tir_eval.h"
#include "synth/synth.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"
#include "pipeline/parallel.h"

namespace fs = std::filesystem;
using namespace mcswift;

// The demo campaign, embedded at build time (demo_files.cc, generated).
struct EmbeddedFile {
  const char* path;
  const char* content;
};
extern const EmbeddedFile kDemoFiles[];
extern const std::size_t kNumDemoFiles;

namespace {

struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Why dir cannot take a run's outputs, or "" when it can: it, or the
// nearest of its parents that exists, must be a directory this process may
// write in. Nothing is created. Called before a fit starts, so that a
// read-only or mistaken --out costs no fit.
std::string OutputDirProblem(const fs::path& dir) {
  std::error_code ec;
  fs::path p = dir;
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  if (!fs::is_directory(p, ec))
    return "output directory '" + dir.string() + "': '" + p.string() + "' exists and is not a directory";
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    return "output directory '" + dir.string() + "': cannot write in '" + p.string() + "'";
  return "";
}

void RequireOutputDir(const fs::path& dir) {
  if (const std::string why = OutputDirProblem(dir); !why.empty()) throw UserError(why);
}

// SIGINT, SIGTERM and SIGHUP held back for the object's life (delivered
// when it ends): what runs meanwhile finishes whole.
class HeldSignals {
 public:
  HeldSignals() {
    sigemptyset(&held_);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&held_, sig);
    pthread_sigmask(SIG_BLOCK, &held_, &before_);
  }
  ~HeldSignals() { pthread_sigmask(SIG_SETMASK, &before_, nullptr); }
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;

 private:
  sigset_t held_, before_;
};

// An exclusive flock(2) on a directory, for as long as the object lives:
// one mcswift run at a time publishes into it. A second one says that it
// waits, and waits (interruptible: it holds nothing yet).
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw UserError("cannot open output directory '" + dir.string() + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    std::cerr << "mcswift: waiting for another mcswift run that is writing into '" << dir.string() << "'\n";
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw UserError("cannot lock output directory '" + dir.string() + "': " + std::strerror(errno));
  }
  ~DirectoryLock() { ::close(fd_); }  // closing releases the lock
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

// Writes every file or none, a run's outputs as one set.
// - Everything is first written into a staging directory of a name unique
//   to the process and the call (concurrent runs do not collide), with
//   SIGINT, SIGTERM and SIGHUP held back until the end. Any failure (a full
//   disk, a destination that is a directory) removes the staging directory
//   before any destination is touched.
// - A new output directory is then published by one rename of the staging
//   directory (a sibling of it): it appears whole or not at all, even if
//   the process is killed.
// - Into an existing directory (which may hold the user's own files, so it
//   cannot be swapped whole), the files are renamed over their destinations
//   one by one, under an exclusive lock of the directory (a second run
//   waits), with the signals held: an interrupt cannot leave a new fit.json
//   beside an old tire.tir; only a SIGKILL between two renames could.
void WriteAll(const fs::path& out, const std::map<std::string, std::string>& files) {
  RequireOutputDir(out);
  fs::path dir = fs::absolute(out).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "out/"
  static int serial = 0;
  const std::string tag = ".mcswift-stage-" + std::to_string(::getpid()) + "-" + std::to_string(++serial);
  std::error_code ec;
  const bool fresh = !fs::exists(dir, ec);
  std::optional<DirectoryLock> lock;
  if (!fresh) lock.emplace(dir);  // before the signals are held: waiting stays interruptible
  // Parents of a new directory that this call creates, removed again on failure.
  std::vector<fs::path> created;
  if (fresh)
    for (fs::path p = dir.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) created.push_back(p);
  const fs::path stage = fresh ? dir.parent_path() / ("." + dir.filename().string() + tag) : dir / tag;
  HeldSignals held;
  const auto fail = [&](const std::string& why) {
    fs::remove_all(stage, ec);
    for (const fs::path& p : created) fs::remove(p, ec);  // innermost first; only if still empty
    throw UserError(why);
  };
  fs::create_directories(stage, ec);
  if (ec) fail("cannot create output directory '" + dir.string() + "': " + ec.message());
  for (const auto& [rel, content] : files) {
    const fs::path dst = dir / rel;
    if (!fresh && fs::is_directory(dst, ec)) fail("cannot write '" + dst.string() + "': it is a directory");
    const fs::path tmp = stage / rel;
    fs::create_directories(tmp.parent_path(), ec);
    std::ofstream o(tmp, std::ios::binary);
    o << content;
    o.close();
    if (!o || ec) fail("cannot write '" + dst.string() + "' (disk full, or no permission)");
  }
  if (fresh) {
    fs::rename(stage, dir, ec);
    if (!ec) return;
    // Another run created the directory meanwhile: publish file by file.
    if (!fs::is_directory(dir)) fail("cannot create output directory '" + dir.string() + "': " + ec.message());
    created.clear();
    lock.emplace(dir);
  }
  std::string failed;
  for (const auto& [rel, content] : files) {
    const fs::path dst = dir / rel;
    fs::create_directories(dst.parent_path(), ec);
    fs::rename(stage / rel, dst, ec);
    if (ec && failed.empty()) failed = "cannot write '" + dst.string() + "': " + ec.message();
  }
  fs::remove_all(stage, ec);
  if (!failed.empty()) throw UserError(failed);
}

struct Common {
  bool verbose = false;
  bool drop_bad_rows = false;
  bool allow_outside_paths = false;
  bool linear_slip = false;
  int threads = 1;
  double max_input_mb = 512;       // data::InputLimits::max_file_bytes
  double max_image_mpixels = 100;  // data::InputLimits::max_image_pixels
};

data::ReadOptions ReadOpts(const Common& c) {
  data::ReadOptions r;
  r.drop_bad_rows = c.drop_bad_rows;
  r.allow_outside_paths = c.allow_outside_paths;
  r.warn = [](const std::string& m) { std::cerr << m << "\n"; };
  return r;
}

std::vector<model::P> ParamList(const std::string& text) {
  std::vector<model::P> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto p = model::ParamByName(item);
    if (!p) throw UserError("unknown parameter '" + item + "' (see fit.json names)");
    out.push_back(*p);
  }
  return out;
}

struct FitRun {
  pipeline::CampaignFit result;
  reports::RunInfo info;
};

reports::RunInfo InfoOf(const data::Campaign& campaign, const std::string& label) {
  reports::RunInfo info;
  info.campaign_file = label;
  info.tire_name = campaign.tire.name;
  info.nominal_load = campaign.tire.nominal_load;
  info.width = campaign.tire.width.value_or(0.0);
  return info;
}

// Where every fit of a campaign starts, and what it holds where the
// campaign does not inform a parameter (INTERFACES.md): the base property
// file's values for the keys it has (each brought inside the fit's
// bounds), the defaults for the rest; none without a base file.
std::optional<model::ParamVector> StartOf(const data::Campaign& campaign) {
  if (campaign.tire.base_property_file.empty()) return std::nullopt;
  const data::TirFile tir = data::TirFile::Read(campaign.tire.base_property_file);
  reports::TirParams p = reports::ParamsFromTir(tir, campaign.tire.nominal_load);
  if (!p.present[model::Idx(model::P::R0)] && campaign.tire.unloaded_radius)
    p.value[model::Idx(model::P::R0)] = *campaign.tire.unloaded_radius;
  for (std::size_t i = 0; i < model::kNumParams; ++i)
    p.value[i] = std::clamp(p.value[i], model::kParamSpecs[i].lower, model::kParamSpecs[i].upper);
  return p.value;
}

FitRun RunFit(const data::Campaign& campaign, const pipeline::CampaignOptions& options) {
  const fit::Measurements m = pipeline::FromCampaign(campaign);
  pipeline::RequireSlipModel(m, options.linear_slip);
  FitRun run;
  run.info = InfoOf(campaign, campaign.file);
  for (const auto& e : m.experiments)
    if (!e.supported)
      std::cerr << "note: experiment '" << e.id << "' (" << model::TypeName(e.type)
                << ") is not used: no model for this type in this version\n";
  run.result = pipeline::FitCampaign(m, options);
  return run;
}

std::string DefaultOut(const std::string& name) {
  std::string s;
  for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return "reports/" + (s.empty() ? std::string("campaign") : s);
}

int CmdFit(const std::string& campaign_path, const std::string& model_text, std::string out,
           const std::string& free_text, const std::string& fixed_text, const std::string& loss,
           const Common& c) {
  pipeline::CampaignOptions o;
  fit::StaticOptions& so = o.static_fit;
  so.model = model::ExtensionSet::Parse(model_text);
  so.also_free = ParamList(free_text);
  so.fixed = ParamList(fixed_text);
  so.loss = loss == "huber" ? fit::Loss::huber : loss == "cauchy" ? fit::Loss::cauchy : fit::Loss::none;
  so.threads = c.threads;
  so.verbose = c.verbose;
  so.progress = [](const std::string& m) { std::cerr << m << "\n"; };
  o.linear_slip = c.linear_slip;
  const data::Campaign campaign = data::LoadCampaign(campaign_path, ReadOpts(c));
  so.start = StartOf(campaign);
  if (out.empty()) out = DefaultOut(campaign.tire.name);
  RequireOutputDir(out);
  const FitRun run = RunFit(campaign, o);
  WriteAll(out, {{"fit.json", reports::FitJson(run.result, run.info)},
                 {"tire.tir", reports::TirFile(run.result, run.info, campaign.tire.base_property_file)}});
  std::cout << reports::Summary(run.result, run.info) << "results written to " << out << "/\n";
  return 0;
}

// `mcswift simulate`: the campaign's experiments through the model with the
// parameters of a property file; nothing of the tyre is fitted.
int CmdSimulate(const std::string& campaign_path, const std::string& tir_path, const std::string& model_text,
                std::string out, const Common& c) {
  const data::Campaign campaign = data::LoadCampaign(campaign_path, ReadOpts(c));
  const data::TirFile tir = data::TirFile::Read(tir_path);
  fit::Measurements m = pipeline::FromCampaign(campaign);
  pipeline::UseMagicFormulaOf(tir, tir_path, m);  // the simulated file's slip forces, not the base file's
  pipeline::RequireSlipModel(m, c.linear_slip);
  reports::TirParams p = reports::ParamsFromTir(tir, campaign.tire.nominal_load);
  if (!p.present[model::Idx(model::P::R0)] && m.unloaded_radius) p.value[model::Idx(model::P::R0)] = *m.unloaded_radius;
  pipeline::CampaignOptions o;
  o.static_fit.model = model::ExtensionSet::Parse(model_text);
  o.static_fit.threads = c.threads;
  o.static_fit.progress = [](const std::string& s) { std::cerr << s << "\n"; };
  o.linear_slip = c.linear_slip;
  const pipeline::CampaignFit r = pipeline::SimulateCampaign(m, p.value, o);
  reports::RunInfo info = InfoOf(campaign, campaign.file);
  std::map<std::string, std::string> files{{"simulation.json", reports::FitJson(r, info)}};
  for (const fit::ExperimentScore& e : r.experiments)
    for (const fit::ChannelScore& ch : e.channels)
      files["simulated/" + e.id + "_" + ch.channel + ".csv"] = reports::SimulatedChannelCsv(e, ch);
  if (out.empty()) out = DefaultOut(campaign.tire.name) + "/simulation";
  WriteAll(out, files);
  std::cout << reports::Summary(r, info) << "simulation written to " << out << "/ (simulation.json, "
            << files.size() - 1 << " channel files in simulated/)\n";
  return 0;
}

// Diagnoses a loaded campaign and writes diagnosis.json, fit.json and
// tire.tir of the selected model, fit_baseline.json and index.html.
void DiagnoseAndReport(const data::Campaign& campaign, const std::string& campaign_label, const std::string& out,
                       int threads, bool linear_slip) {
  std::vector<pipeline::FootprintOutline> outlines;
  const fit::Measurements m = pipeline::FromCampaign(campaign, &outlines);
  pipeline::RequireSlipModel(m, linear_slip);
  diagnosis::Options o;
  o.fit.linear_slip = linear_slip;
  o.fit.static_fit.start = StartOf(campaign);
  o.threads = threads;
  o.source = campaign.file;
  o.progress = [](const std::string& s) { std::cerr << s << "\n"; };
  const diagnosis::Diagnosis d = diagnosis::Diagnose(m, o);
  const reports::RunInfo info = InfoOf(campaign, campaign_label);
  reports::ReportInput report;
  report.info = info;
  report.baseline = &d.baseline.fit;
  report.model = &d.final.fit;
  report.diagnosis = &d;
  for (pipeline::FootprintOutline& f : outlines) report.footprints.push_back({f.caption, std::move(f.png)});
  std::cerr << "drawing the report\n";
  WriteAll(out, {{"diagnosis.json", reports::DiagnosisJson(d)},
                 {"fit.json", reports::FitJson(d.final.fit, info)},
                 {"fit_baseline.json", reports::FitJson(d.baseline.fit, info)},
                 {"tire.tir", reports::TirFile(d.final.fit, info, campaign.tire.base_property_file)},
                 {"index.html", reports::HtmlReport(report)}});
  for (const std::string& f : reports::Findings(d)) std::cout << "- " << f << "\n";
  std::cout << "results written to " << out << "/ (report: " << out << "/index.html)\n";
}

int CmdDiagnose(const std::string& campaign_path, std::string out, const Common& c, int threads) {
  const data::Campaign campaign = data::LoadCampaign(campaign_path, ReadOpts(c));
  if (out.empty()) out = DefaultOut(campaign.tire.name);
  RequireOutputDir(out);
  DiagnoseAndReport(campaign, campaign.file, out, threads, c.linear_slip);
  return 0;
}

int CmdDemo(std::string out, const Common& c, int threads) {
  // Unpack the embedded campaign into a scratch folder and diagnose it: the
  // baseline, what it gets wrong, the extensions that fix it, the report.
  const fs::path scratch = fs::temp_directory_path() /
                           ("mcswift-demo-" + std::to_string(std::random_device{}()));
  std::map<std::string, std::string> files;
  for (std::size_t i = 0; i < kNumDemoFiles; ++i) files[kDemoFiles[i].path] = kDemoFiles[i].content;
  WriteAll(scratch, files);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{scratch};
  const data::Campaign campaign = data::LoadCampaign((scratch / "campaign.yaml").string(), ReadOpts(c));
  if (out.empty()) out = "reports/demo";
  DiagnoseAndReport(campaign, "embedded demo campaign (data/demo/campaign.yaml)", out, threads, c.linear_slip);
  return 0;
}

// `mcswift synth`'s options.
struct SynthArgs {
  std::string effects, artefacts, vary, experiments, format = "csv", holdout;
  unsigned seed = 1;
  double noise = 1.0;
  std::vector<std::string> sets;
  double rig_hz = 0, unevenness_mm = 0, loop_hysteresis = -1;
  model::StructuralStiffness structural;
  bool drum_moments = false;
};

int CmdSynth(const SynthArgs& a, const std::string& out) {
  synth::Options o;
  // CLI11's NonNegativeNumber lets NaN through.
  if (!(a.structural.longitudinal >= 0))
    throw UserError("--longitudinal-stiffness must be >= 0 (N/m; 0: none)");
  if (!(a.structural.yaw >= 0)) throw UserError("--yaw-stiffness must be >= 0 (N m/rad; 0: none)");
  o.structural = a.structural;
  o.drum_moments = a.drum_moments;
  if (a.loop_hysteresis >= 0) o.noise.hysteresis = a.loop_hysteresis;
  if (a.format == "tdx") o.format = synth::Format::tdx;
  else if (a.format != "csv") throw UserError("--format " + a.format + ": must be csv or tdx");
  o.effects = a.effects.empty() ? model::ExtensionSet::Baseline() : model::ExtensionSet::Parse(a.effects);
  try {
    synth::PlantArtefacts(a.artefacts, o);
    if (!a.vary.empty()) synth::PlantVariation(a.vary, o);
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
  if (a.rig_hz > 0) {  // the rig artefact rig_resonance at this frequency, the registry's nominal gains
    o.effects = o.effects.With(model::Extension::rig_resonance);
    o.truth[model::Idx(model::P::rig_hz)] = a.rig_hz;
  }
  if (a.unevenness_mm > 0) {  // the rig artefact drum_unevenness, once per revolution only
    o.effects = o.effects.With(model::Extension::drum_unevenness);
    o.truth[model::Idx(model::P::drum_h1_cos)] = a.unevenness_mm * 1e-3;
  }
  o.seed = a.seed;
  o.noise_level = a.noise;
  if (!(a.noise >= 0)) throw UserError("--noise must be >= 0");
  std::stringstream ss(a.experiments);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) o.experiments.push_back(item);
  std::stringstream hs(a.holdout);
  while (std::getline(hs, item, ','))
    if (!item.empty()) o.holdout.push_back(item);
  for (const std::string& s : a.sets) {
    const auto eq = s.find('=');
    const auto p = eq == std::string::npos ? std::nullopt : model::ParamByName(s.substr(0, eq));
    if (!p) throw UserError("--set " + s + ": expected NAME=VALUE with a fit.json parameter name");
    char* end = nullptr;
    const double v = std::strtod(s.c_str() + eq + 1, &end);
    if (*end != '\0' || !std::isfinite(v)) throw UserError("--set " + s + ": value is not a number");
    o.truth[model::Idx(*p)] = v;
  }
  try {
    WriteAll(out, synth::MakeCampaign(o));
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
  std::cerr << "synthetic campaign written to " << out << "/campaign.yaml (truth in truth.json)\n";
  return 0;
}

// `mcswift tir check FILE`: parse, validate, list unknown keys.
int CmdTirCheck(const std::string& path) {
  const data::TirFile tir = data::TirFile::Read(path);
  const std::vector<std::string> problems = data::CheckTir(tir);
  for (const std::string& p : problems) std::cerr << "mcswift: error: " << p << "\n";
  for (const std::string& w : tir.warnings()) std::cerr << "mcswift: warning: " << w << "\n";
  const std::vector<std::string> unknown = tir.UnknownKeys();
  std::cout << path << ": " << tir.lines().size() << " lines, "
            << (problems.empty() ? "valid" : std::to_string(problems.size()) + " error(s)") << ", "
            << tir.warnings().size() << " warning(s)\n";
  if (!unknown.empty()) {
    std::cout << unknown.size() << " key(s) kept as text (no unit conversion known to mcswift):";
    for (const std::string& k : unknown) std::cout << " " << k;
    std::cout << "\n";
  }
  return problems.empty() ? 0 : 1;
}

// `mcswift tir eval FILE [--fz N,...]`: what an MF reader computes from it.
int CmdTirEval(const std::string& path, const std::vector<double>& loads) {
  for (double fz : loads)
    if (!(fz > 0)) throw UserError("--fz " + std::to_string(fz) + ": loads must be positive (N)");
  std::cout << reports::TirEvalText(data::TirFile::Read(path), loads);
  return 0;
}

// `mcswift tir merge BASE FIT --out FILE`: fitted keys replace, all else untouched.
int CmdTirMerge(const std::string& base, const std::string& fit_path, const std::string& out) {
  const reports::FitSource src = reports::ReadFitSource(fit_path);
  const pipeline::CampaignFit& r = src.result;
  const reports::RunInfo& info = src.info;
  if (!fs::exists(base)) throw UserError(base + ": property file not found");
  const std::string text = reports::TirFile(r, info, base);
  const fs::path dst(out);
  WriteAll(dst.parent_path().empty() ? fs::path(".") : dst.parent_path(), {{dst.filename().string(), text}});
  std::cerr << "merged " << fit_path << " into " << base << " -> " << out << "\n";
  return 0;
}

struct FootprintArgs {
  std::vector<std::string> images;
  std::string scale, board, square, pitch, pressure_scale = "1 Pa", json, debug;
  double dpi = 0, heading = NAN, edge_fraction = 0.5;
};

// `mcswift footprint`: every image analysed, one line each on stdout, the
// JSON (when asked) listing failures with their reason; exit 1 if any failed.
int CmdFootprint(const FootprintArgs& a, int threads) {
  footprints::AnalysisOptions o;
  const auto quantity = [](const std::string& text, data::Dimension d, const char* name) {
    try {
      return data::ParseQuantityGlued(text, d);
    } catch (const std::invalid_argument& e) {
      throw UserError(std::string(name) + " '" + text + "': " + e.what());
    }
  };
  if (!a.scale.empty()) o.scale_m_per_px = quantity(a.scale, data::Dimension::image_scale, "--scale");
  if (a.dpi > 0) o.scale_m_per_px = 0.0254 / a.dpi;
  if (!a.board.empty()) {
    int cols = 0, rows = 0;
    char x = 0;
    if (std::sscanf(a.board.c_str(), "%d%c%d", &cols, &x, &rows) != 3 || (x != 'x' && x != 'X'))
      throw UserError("--board '" + a.board + "': expected inner corners COLSxROWS, e.g. 9x6");
    if (a.square.empty()) throw UserError("--board needs --square (the checkerboard's square size)");
    o.board = footprints::Checkerboard{cols, rows, quantity(a.square, data::Dimension::length, "--square")};
  }
  if (std::isfinite(a.heading)) o.heading_deg = a.heading;
  o.edge_fraction = a.edge_fraction;
  o.debug_image = !a.debug.empty();
  const double pitch = a.pitch.empty() ? 0 : quantity(a.pitch, data::Dimension::length, "--pitch");
  const double pscale = quantity(a.pressure_scale, data::Dimension::pressure, "--pressure-scale");
  // The images are independent: `threads` workers take them in turn; the
  // lines, messages and files come out in the order of the command line.
  const std::size_t n = a.images.size();
  std::vector<reports::FootprintReport> reports(n);
  std::vector<std::string> debug_png(n);
  // Any other exception (a failed allocation, OpenCV's) reaches main's
  // handlers through pipeline::Parallel, the first image's first.
  pipeline::Parallel(n, threads, [&](std::size_t i) {
    reports::FootprintReport& r = reports[i];
    r.image = a.images[i];
    try {
      const footprints::Footprint print = footprints::AnalyseFile(r.image, o, pitch, pscale);
      if (o.debug_image) debug_png[i] = footprints::EncodePng(print.debug);
      r.print = print;
    } catch (const footprints::FootprintError& e) {
      r.error = e.what();
    }
  });
  std::map<std::string, std::string> debug_files;
  bool failed = false;
  for (std::size_t i = 0; i < n; ++i) {
    const reports::FootprintReport& r = reports[i];
    if (!r.error.empty()) {
      failed = true;
      std::cerr << "mcswift: error: " << data::Where(r.image, 0, "", "", r.error) << "\n";
    } else if (o.debug_image) {
      debug_files[fs::path(r.image).stem().string() + "_outline.png"] = std::move(debug_png[i]);
    }
    std::cout << reports::FootprintLine(r) << "\n";
  }
  if (!a.json.empty()) {
    const fs::path dst(a.json);
    WriteAll(dst.parent_path().empty() ? fs::path(".") : dst.parent_path(),
             {{dst.filename().string(), reports::FootprintJson(reports)}});
  }
  if (!debug_files.empty()) WriteAll(a.debug, debug_files);
  return failed ? 1 : 0;
}

// Every option of every subcommand, and the subcommands themselves.
struct Args {
  Common common;
  std::string out, model_text = "mcswift", campaign, free_text, fixed_text, loss = "none";
  SynthArgs syn;
  std::string sim_tir;
  FootprintArgs fp;
  std::string tir_file, tir_base, tir_fit, tir_out;
  std::vector<double> eval_loads;
  CLI::App *demo = nullptr, *fit = nullptr, *diagnose = nullptr, *simulate = nullptr, *synth = nullptr,
           *footprint = nullptr, *check = nullptr, *eval = nullptr, *merge = nullptr;
};

void AddCommonOptions(CLI::App& app, Common& common) {
  app.require_subcommand(1);
  // The common options are accepted after the subcommand too
  // (`mcswift diagnose CAMPAIGN --threads 2`, as the README shows them):
  // subcommands inherit this and pass unmatched options up to the app.
  app.fallthrough();
  app.add_flag("-v,--verbose", common.verbose, "solver progress on stderr");
  app.add_flag("--drop-bad-rows", common.drop_bad_rows, "drop NaN/out-of-range rows with a warning");
  app.add_flag("--allow-outside-paths", common.allow_outside_paths,
               "let a campaign's data, image and base property file paths lead outside its folder");
  app.add_option("--threads", common.threads, "threads for the solver")->check(CLI::PositiveNumber);
  app.add_option("--max-input-mb", common.max_input_mb, "largest input file read, MB (default 512)")
      ->check(CLI::Range(1e-6, 1e7));
  app.add_option("--max-image-mpixels", common.max_image_mpixels,
                 "largest footprint image decoded, megapixels (default 100: a 600-dpi A3 scan is 70)")
      ->check(CLI::Range(1e-6, 1e5));
  app.add_flag("--linear-slip", common.linear_slip,
               "drum runs: linear slip stiffnesses instead of the property file's Magic Formula");
}

// demo, fit, diagnose, simulate: the commands on a campaign.
void AddCampaignCommands(CLI::App& app, Args& a) {
  a.demo = app.add_subcommand("demo", "fit the embedded default campaign (baseline and mcswift)");
  a.demo->add_option("--out", a.out, "output directory (default reports/demo)");
  a.fit = app.add_subcommand("fit", "fit a campaign");
  a.fit->add_option("campaign", a.campaign, "campaign YAML")->required();
  a.fit->add_option("--model", a.model_text, "baseline, mcswift or NAME,NAME... (default mcswift)");
  a.fit->add_option("--out", a.out, "output directory (default reports/<tire name>)");
  a.fit->add_option("--free", a.free_text, "also free these parameters (e.g. R0)");
  a.fit->add_option("--fix", a.fixed_text, "hold these parameters at their defaults");
  a.fit->add_option("--loss", a.loss, "robust loss: none, huber, cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}));
  a.diagnose = app.add_subcommand("diagnose", "what the baseline gets wrong, why, and the gain");
  a.diagnose->add_option("campaign", a.campaign, "campaign YAML")->required();
  a.diagnose->add_option("--out", a.out, "output directory (default reports/<tire name>)");
  a.simulate = app.add_subcommand("simulate", "the campaign's experiments through the model of a property file");
  a.simulate->add_option("campaign", a.campaign, "campaign YAML")->required();
  a.simulate->add_option("--tir", a.sim_tir, "property file with the parameters")->required();
  a.simulate->add_option("--model", a.model_text, "baseline, mcswift or NAME,NAME... (default mcswift)");
  a.simulate->add_option("--out", a.out, "output directory (default reports/<tire name>/simulation)");
}

void AddSynthCommand(CLI::App& app, Args& a) {
  SynthArgs& y = a.syn;
  CLI::App* syn = a.synth = app.add_subcommand("synth", "write a synthetic campaign from known parameters");
  syn->add_option("--effect", y.effects, "planted extensions NAME[,NAME] (default none)");
  syn->add_option("--artefact", y.artefacts, "planted rig artefacts NAME[=VALUE in SI][,NAME...] (default none)");
  syn->add_option("--vary", y.vary,
                  "a law beyond the catalogue PARAM~CONDITION[^2]=K: PARAM (c_z0, c_y, b_s, c_s) times 1 + K (x - x0), "
                  "x the load fz (N, x0 the nominal load) or |camber| (rad, x0 = 0)");
  syn->add_option("--experiments", y.experiments, "experiment types TYPE,... (default all supported)");
  syn->add_option("--seed", y.seed, "random seed");
  syn->add_option("--noise", y.noise, "noise level, 1 = default rig noise");
  syn->add_option("--set", y.sets, "true value NAME=VALUE in SI (repeatable)");
  syn->add_option("--holdout", y.holdout, "experiment ids to mark holdout: true");
  syn->add_option("--format", y.format, "channel files: csv (default) or tdx (TYDEX 1.3)");
  syn->add_option("--rig-resonance", y.rig_hz, "drum runs: a rig mode at this frequency in the forces (Hz): --artefact rig_resonance at that rig_hz")
      ->check(CLI::NonNegativeNumber);
  syn->add_option("--drum-unevenness", y.unevenness_mm, "drum runs: the drum out of round once per revolution by this amplitude (mm): --artefact drum_unevenness at that drum_h1_cos")
      ->check(CLI::NonNegativeNumber);
  syn->add_option("--loop-hysteresis", y.loop_hysteresis,
                  "static loops: the rig's own sin-shaped loop, a fraction of the force (default 0.02)")
      ->check(CLI::Range(0.0, 0.5));
  syn->add_option("--longitudinal-stiffness", y.structural.longitudinal,
                  "drum runs: the tyre's static longitudinal stiffness (N/m), a longitudinal residual spring in the "
                  "runs and LONGITUDINAL_STIFFNESS in base.tir (default 0: none)")
      ->check(CLI::NonNegativeNumber);
  syn->add_option("--yaw-stiffness", y.structural.yaw,
                  "drum runs: the tyre's static yaw stiffness (N m/rad), a yaw residual spring in the runs and "
                  "YAW_STIFFNESS in base.tir (default 0: none)")
      ->check(CLI::NonNegativeNumber);
  syn->add_flag("--drum-moments", y.drum_moments, "drum runs: also write the moments mx, my, mz");
  syn->add_option("--out", a.out, "output directory")->required();
}

void AddFootprintCommand(CLI::App& app, Args& a) {
  FootprintArgs& fp = a.fp;
  CLI::App* foot = a.footprint =
      app.add_subcommand("footprint", "analyse footprint images (scans, photos, pressure maps)");
  foot->add_option("images", fp.images, "images (PNG, JPEG, TIFF) or pressure grids (.csv)")->required();
  foot->add_option("--scale", fp.scale, "scan scale, e.g. 0.1mm/px");
  foot->add_option("--dpi", fp.dpi, "scan resolution in dots per inch")->check(CLI::PositiveNumber);
  foot->add_option("--board", fp.board, "checkerboard inner corners COLSxROWS (photographed prints)");
  foot->add_option("--square", fp.square, "checkerboard square size, e.g. 10mm");
  foot->add_option("--pitch", fp.pitch, "pressure map sensel pitch, e.g. 2.54mm");
  foot->add_option("--pressure-scale", fp.pressure_scale, "pressure of one map unit (default 1 Pa)");
  foot->add_option("--edge-fraction", fp.edge_fraction, "pressure maps: edge at this fraction of the mean")
      ->check(CLI::Range(0.01, 1.0));
  foot->add_option("--heading", fp.heading, "rolling direction in the image, deg (default: estimated)");
  foot->add_option("--json", fp.json, "write the results as JSON");
  foot->add_option("--debug", fp.debug, "write an outline image per input into this folder");
}

void AddTirCommands(CLI::App& app, Args& a) {
  CLI::App* tirc = app.add_subcommand("tir", "property-file tools");
  tirc->require_subcommand(1);
  a.check = tirc->add_subcommand("check", "parse, validate, report unknown keys");
  a.check->add_option("file", a.tir_file, "property file")->required();
  a.eval = tirc->add_subcommand("eval", "what an MF 6.1/6.2 reader computes from a property file");
  a.eval->add_option("file", a.tir_file, "property file")->required();
  a.eval->add_option("--fz", a.eval_loads, "loads in N (default 0.25-2 x FNOMIN)")->delimiter(',');
  a.merge = tirc->add_subcommand("merge",
                                 "fitted keys replace, all else untouched (FIT: fit.json, synth's truth.json or .tir)");
  a.merge->add_option("base", a.tir_base, "base property file")->required();
  a.merge->add_option("fit", a.tir_fit, "fit.json or a .tir with the fitted values")->required();
  a.merge->add_option("--out", a.tir_out, "merged property file")->required();
}

// The parsed command, run; its errors as exit status 1 (the user's) or 2.
int Run(const CLI::App& app, const Args& a) {
  // CLI11's Range lets NaN through.
  for (const auto& [name, v] : {std::pair{"--max-input-mb", a.common.max_input_mb},
                                {"--max-image-mpixels", a.common.max_image_mpixels}})
    if (!std::isfinite(v)) {
      std::cerr << "mcswift: error: " << name << ": value '" << v << "': not a finite number\n";
      return 1;
    }
  data::Limits().max_file_bytes = static_cast<std::uintmax_t>(a.common.max_input_mb * (1 << 20));
  data::Limits().max_image_pixels = static_cast<std::uintmax_t>(a.common.max_image_mpixels * 1e6);
  try {
    // The diagnosis refits its candidates in parallel, and `footprint` analyses
    // its images in parallel: every core unless --threads says otherwise.
    const int diag_threads = app.count("--threads") ? a.common.threads
                                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (*a.demo) return CmdDemo(a.out, a.common, diag_threads);
    if (*a.diagnose) return CmdDiagnose(a.campaign, a.out, a.common, diag_threads);
    if (*a.fit) return CmdFit(a.campaign, a.model_text, a.out, a.free_text, a.fixed_text, a.loss, a.common);
    if (*a.check) return CmdTirCheck(a.tir_file);
    if (*a.eval) return CmdTirEval(a.tir_file, a.eval_loads);
    if (*a.merge) return CmdTirMerge(a.tir_base, a.tir_fit, a.tir_out);
    if (*a.synth)
      return CmdSynth(a.syn, a.out);
    if (*a.simulate) return CmdSimulate(a.campaign, a.sim_tir, a.model_text, a.out, a.common);
    if (*a.footprint) return CmdFootprint(a.fp, diag_threads);
  } catch (const data::InputError& e) {
    std::cerr << "mcswift: error: " << e.what() << "\n";
    return 1;
  } catch (const UserError& e) {
    std::cerr << "mcswift: error: " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mcswift: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mcswift: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcswift: identify MC-Swift motorcycle tyre parameters from rig measurements"};
  Args a;
  AddCommonOptions(app, a.common);
  AddCampaignCommands(app, a);
  AddSynthCommand(app, a);
  AddFootprintCommand(app, a);
  AddTirCommands(app, a);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 3;  // Ceres' messages off: fits report rank deficiency and failures in their results
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  return Run(app, a);
}
