#include "reports/html_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "data/text.h"
#include "fit/modal.h"
#include "model/drum_contact.h"
#include "reports/findings.h"
#include "reports/plots.h"

namespace mcswift::reports {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

using data::Significant;
using pipeline::CampaignFit;

// Display scale and unit of a channel or abscissa.
struct Scale {
  double factor;
  const char* unit;
};
Scale ScaleOf(const std::string& name) {
  if (name == "fz" || name == "fy" || name == "fx") return {1.0, "N"};
  if (name == "mx") return {1.0, "N m"};
  if (name == "t") return {1e3, "ms"};
  return {1e3, "mm"};  // re, a, b, rise, deflection, axle_height, x
}

std::vector<double> Scaled(const std::vector<double>& v, double k) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = v[i] * k;
  return o;
}

std::vector<double> Sum(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> o(std::min(a.size(), b.size()));
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = a[i] + b[i];
  return o;
}

const fit::ChannelScore* Channel(const fit::ExperimentScore& e, const std::string& name) {
  for (const fit::ChannelScore& c : e.channels)
    if (c.channel == name) return &c;
  return nullptr;
}

Series Curve(const fit::ChannelScore& c, const std::vector<double>* residual, const std::string& title,
             Series::Style style) {
  Series s;
  s.title = title;
  s.style = style;
  const Scale sx = ScaleOf(c.abscissa_name), sy = ScaleOf(c.channel);
  s.x = Scaled(c.abscissa, sx.factor);
  s.y = Scaled(residual ? Sum(c.measured, *residual) : c.measured, sy.factor);
  Thin(s.x, s.y);
  return s;
}

// The experiment's representative load: the peak of a measured fz channel,
// else the mean of an fz abscissa; NaN when the results do not say.
double LoadOf(const fit::ExperimentScore& e) {
  if (const fit::ChannelScore* c = Channel(e, "fz"); c && !c->measured.empty())
    return *std::max_element(c->measured.begin(), c->measured.end());
  for (const fit::ChannelScore& c : e.channels)
    if (c.abscissa_name == "fz" && !c.abscissa.empty()) {
      double acc = 0;
      for (double v : c.abscissa) acc += v;
      return acc / static_cast<double>(c.abscissa.size());
    }
  return NAN;
}

std::string ModelLabel(const CampaignFit& r) {
  if (r.model.Empty()) return "baseline";
  const auto names = r.model.Names();
  if (names.size() == model::kNumExtensions) return "MC-Swift";
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : "+") + n;
  return s;
}

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    o += k[(v >> 18) & 63];
    o += k[(v >> 12) & 63];
    o += k[(v >> 6) & 63];
    o += k[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    o += k[(v >> 18) & 63];
    o += k[(v >> 12) & 63];
    o += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    o += '=';
  }
  return o;
}

namespace {

// The spectra of a drum run's channels: measured, model and baseline, Welch
// PSDs (segments of 512 samples or fewer) up to 250 Hz, where the
// rigid ring's modes are.
Figure DrumSpectra(const fit::ExperimentScore& e, const fit::ExperimentScore* base, const std::string& model_label) {
  Figure f;
  for (const fit::ChannelScore& c : e.channels) {
    if (c.abscissa.size() < 64 || c.measured.size() != c.abscissa.size()) continue;
    const double fs = 1 / (c.abscissa[1] - c.abscissa[0]);
    int segment = 512;
    while (segment > static_cast<int>(c.measured.size())) segment /= 2;
    const auto spectrum = [&](const std::vector<double>* residual, const std::string& title, Series::Style style) {
      const fit::Psd p = fit::WelchPsd(residual ? Sum(c.measured, *residual) : c.measured, fs, segment);
      Series s{{}, {}, title, style};
      for (std::size_t k = 1; k < p.f.size() && p.f[k] <= 250; ++k)
        if (p.p[k] > 0) s.x.push_back(p.f[k]), s.y.push_back(p.p[k]);
      return s;
    };
    Panel p;
    p.title = c.channel + " PSD";
    p.xlabel = "f [Hz]";
    p.ylabel = c.channel + " PSD [N^2/Hz]";
    p.log_y = true;
    p.series.push_back(spectrum(nullptr, "measured", Series::Style::measured));
    p.series.push_back(spectrum(&c.residual, model_label, Series::Style::model));
    if (base)
      if (const fit::ChannelScore* bc = Channel(*base, c.channel))
        if (bc->residual.size() == c.residual.size())
          p.series.push_back(spectrum(&bc->residual, "baseline", Series::Style::baseline));
    f.panels.push_back(std::move(p));
  }
  return f;
}

// The report's figures and their captions, in page order.
struct FigureList {
  std::vector<Figure> figures;
  std::vector<std::string> captions;
};

// The panel of one channel: measured, the model and, where `base` scored the
// same channel, the baseline.
Panel ChannelPanel(const fit::ChannelScore& c, const fit::ExperimentScore* base, const std::string& model_label) {
  Panel p;
  p.title = c.channel + ": nrmse " + Significant(c.nrmse) + " (" + model_label + ")";
  p.xlabel = c.abscissa_name + " [" + ScaleOf(c.abscissa_name).unit + "]";
  p.ylabel = c.channel + " [" + ScaleOf(c.channel).unit + "]";
  p.series.push_back(Curve(c, nullptr, "measured", Series::Style::measured));
  p.series.push_back(Curve(c, &c.residual, model_label, Series::Style::model));
  if (base)
    if (const fit::ChannelScore* bc = Channel(*base, c.channel))
      if (bc->residual.size() == c.residual.size()) {
        p.series.push_back(Curve(c, &bc->residual, "baseline", Series::Style::baseline));
        p.title += ", baseline " + Significant(bc->nrmse);
      }
  return p;
}

// The figure of one experiment: its first three sampled channels side by side.
Figure ExperimentFigure(const fit::ExperimentScore& e, const fit::ExperimentScore* base,
                        const std::string& model_label) {
  Figure f;
  for (const fit::ChannelScore& c : e.channels) {
    if (c.abscissa.empty() || f.panels.size() == 3) continue;
    f.panels.push_back(ChannelPanel(c, base, model_label));
  }
  return f;
}

// The caption of a drum run's spectra, with the obstacle notch where it was estimated.
std::string DrumSpectraCaption(const fit::ExperimentScore& e) {
  std::string caption = e.id + ": Welch PSDs of the axle forces up to 250 Hz";
  for (const fit::Estimate& est : e.estimates)
    if (est.name == "notch_hz") caption += "; the obstacle notch at " + Significant(est.value) + " Hz";
  return caption;
}

// Adds one figure per experiment (footprints excepted), a drum run's spectra after its own.
void AddExperimentFigures(const CampaignFit& r, const CampaignFit* b, const std::string& model_label, FigureList* out) {
  for (std::size_t i = 0; i < r.experiments.size(); ++i) {
    const fit::ExperimentScore& e = r.experiments[i];
    if (e.channels.empty() || e.type == model::ExperimentType::footprint) continue;
    const fit::ExperimentScore* base = b && i < b->experiments.size() ? &b->experiments[i] : nullptr;
    Figure f = ExperimentFigure(e, base, model_label);
    if (f.panels.empty()) continue;
    out->figures.push_back(std::move(f));
    out->captions.push_back(e.id + " (" + std::string(model::TypeName(e.type)) + ", camber " +
                            Significant(e.camber * kRadToDeg) + " deg" + (e.holdout ? ", held out" : "") + ")");
    if (e.type != model::ExperimentType::drum_cleat) continue;
    Figure psd = DrumSpectra(e, base, model_label);
    if (psd.panels.empty()) continue;
    out->figures.push_back(std::move(psd));
    out->captions.push_back(DrumSpectraCaption(e));
  }
}

// The footprint figure: 2a and 2b against the load over every print (no
// panels when the campaign has no footprints).
Figure FootprintFigure(const CampaignFit& r, const CampaignFit* b, const std::string& model_label) {
  Figure f;
  for (const char* ch : {"a", "b"}) {
    Panel p;
    p.title = std::string("2") + ch + " against the load";
    p.xlabel = "Fz [N]";
    p.ylabel = std::string("2") + ch + " [mm]";
    Series meas{{}, {}, "measured", Series::Style::points}, mod{{}, {}, model_label, Series::Style::model_points},
        base{{}, {}, "baseline", Series::Style::open_points};
    for (std::size_t i = 0; i < r.experiments.size(); ++i) {
      const fit::ChannelScore* c = Channel(r.experiments[i], ch);
      if (!c || r.experiments[i].type != model::ExperimentType::footprint) continue;
      const fit::ChannelScore* bc = b && i < b->experiments.size() ? Channel(b->experiments[i], ch) : nullptr;
      for (std::size_t k = 0; k < c->measured.size() && k < c->abscissa.size(); ++k) {
        meas.x.push_back(c->abscissa[k]);
        meas.y.push_back(2e3 * c->measured[k]);
        mod.x.push_back(c->abscissa[k]);
        mod.y.push_back(2e3 * (c->measured[k] + c->residual[k]));
        if (bc && k < bc->residual.size()) {
          base.x.push_back(c->abscissa[k]);
          base.y.push_back(2e3 * (c->measured[k] + bc->residual[k]));
        }
      }
    }
    if (meas.x.empty()) break;
    p.series = {meas, mod};
    if (!base.x.empty()) p.series.push_back(base);
    f.panels.push_back(std::move(p));
  }
  return f;
}

// The residual figure: each experiment's nrmse against its camber and its load.
Figure ResidualFigure(const CampaignFit& r, const CampaignFit* b, const std::string& model_label) {
  Figure f;
  for (const char* var : {"camber", "load"}) {
    Panel p;
    p.title = std::string("experiment nrmse against ") + var;
    p.xlabel = std::string(var) == "camber" ? "|camber| [deg]" : "load [N]";
    p.ylabel = "nrmse";
    Series mod{{}, {}, model_label, Series::Style::model_points}, base{{}, {}, "baseline", Series::Style::open_points};
    for (std::size_t i = 0; i < r.experiments.size(); ++i) {
      const fit::ExperimentScore& e = r.experiments[i];
      const double x = std::string(var) == "camber" ? std::abs(e.camber) * kRadToDeg : LoadOf(e);
      if (!std::isfinite(x) || !std::isfinite(e.nrmse)) continue;
      mod.x.push_back(x);
      mod.y.push_back(e.nrmse);
      if (b && i < b->experiments.size() && std::isfinite(b->experiments[i].nrmse)) {
        base.x.push_back(x);
        base.y.push_back(b->experiments[i].nrmse);
      }
    }
    p.series = {mod};
    if (!base.x.empty()) p.series.push_back(base);
    f.panels.push_back(std::move(p));
  }
  return f;
}

// The rig artefacts' evidence, "the rig, not the tyre": one figure per
// artefact of r's model that has one (b, the baseline, where it shows).

std::vector<const fit::ExperimentScore*> OfType(const CampaignFit& f, model::ExperimentType t) {
  std::vector<const fit::ExperimentScore*> v;
  for (const fit::ExperimentScore& e : f.experiments)
    if (e.type == t && !e.channels.empty()) v.push_back(&e);
  return v;
}

// plank_unevenness: the fitted disturbance d(x) +- 1 std along the plank,
// over every relaxation run's measured-minus-baseline lateral force against
// plank position (the common-mode residual).
void AddPlankFigure(const CampaignFit& r, const CampaignFit* b, FigureList* out) {
  const fit::PlankProfile& pk = r.relaxation.plank;
  if (pk.x.empty()) return;
  Panel p;
  p.title = "plank disturbance along the plank";
  p.xlabel = "plank position x [m]";
  p.ylabel = "Fy [N]";
  if (b)
    for (const fit::ExperimentScore* e : OfType(*b, model::ExperimentType::relaxation)) {
      const fit::ChannelScore* c = Channel(*e, "fy");
      if (!c || c->abscissa.size() != c->residual.size()) continue;
      Series s{c->abscissa, Scaled(c->residual, -1), p.series.empty() ? "measured - baseline, every run" : "",
               Series::Style::open_points};
      Thin(s.x, s.y, 150);
      p.series.push_back(std::move(s));
    }
  std::vector<double> hi, lo;
  for (std::size_t k = 0; k < pk.fy.size(); ++k) hi.push_back(pk.fy[k] + pk.fy_std[k]), lo.push_back(pk.fy[k] - pk.fy_std[k]);
  p.series.push_back({pk.x, pk.fy, "d(x), fitted", Series::Style::model});
  p.series.push_back({pk.x, hi, "+- 1 std", Series::Style::baseline});
  p.series.push_back({pk.x, lo, "", Series::Style::baseline});
  Figure f;
  f.panels.push_back(std::move(p));
  out->figures.push_back(std::move(f));
  out->captions.push_back("the rig, not the tyre: plank_unevenness, rms " + Significant(pk.rms) + " +- " +
                          Significant(pk.rms_std) + " N over " + std::to_string(pk.runs) +
                          " runs: the disturbance every relaxation run shares at the same plank position");
}

// hysteresis: the static loops' measured-minus-model vertical force against
// deflection, loading and unloading apart (the sign follows the
// direction), under the baseline and under r.
void AddHysteresisFigure(const CampaignFit& r, const CampaignFit* b, const std::string& model_label,
                         FigureList* out) {
  Figure f;
  for (const CampaignFit* fit : {b, &r}) {
    if (!fit) continue;
    Panel p;
    p.title = "static loops, fz: " + (fit == b ? std::string("baseline") : model_label);
    p.xlabel = "deflection or axle travel [mm]";
    p.ylabel = "measured - model fz [N]";
    Series up{{}, {}, "loading", Series::Style::model_points}, down{{}, {}, "unloading", Series::Style::open_points};
    for (const fit::ExperimentScore* e : OfType(*fit, model::ExperimentType::static_load)) {
      const fit::ChannelScore* c = Channel(*e, "fz");
      if (!c || c->abscissa.size() != c->residual.size()) continue;
      for (std::size_t i = 1; i < c->abscissa.size(); ++i) {
        Series& to = c->abscissa[i] > c->abscissa[i - 1] ? up : down;
        to.x.push_back(1e3 * c->abscissa[i]);
        to.y.push_back(-c->residual[i]);
      }
    }
    Thin(up.x, up.y, 300);
    Thin(down.x, down.y, 300);
    p.series = {up, down};
    if (!up.x.empty() || !down.x.empty()) f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) return;
  out->figures.push_back(std::move(f));
  out->captions.push_back(
      "the rig, not the tyre: hysteresis: the static residual split by loading direction (one sign loading, "
      "the other unloading, where the tyre's own law would leave noise)");
}

// rig_resonance: the drum runs' mean residual spectrum per channel,
// baseline and r.
void AddRigResonanceFigure(const CampaignFit& r, const CampaignFit* b, const std::string& model_label,
                           FigureList* out) {
  Figure f;
  for (const char* channel : {"fx", "fy", "fz"}) {
    Panel p;
    p.title = std::string(channel) + " residual PSD, mean over the drum runs";
    p.xlabel = "f [Hz]";
    p.ylabel = std::string(channel) + " PSD [N^2/Hz]";
    p.log_y = true;
    for (const CampaignFit* fit : {b, &r}) {
      if (!fit) continue;
      std::vector<double> freq, mean;
      int runs = 0;
      for (const fit::ExperimentScore* e : OfType(*fit, model::ExperimentType::drum_cleat)) {
        const fit::ChannelScore* c = Channel(*e, channel);
        if (!c || c->abscissa.size() < 64 || (channel[1] == 'y' && std::abs(e->camber) < 1e-3)) continue;
        int segment = 512;
        while (segment > static_cast<int>(c->residual.size())) segment /= 2;
        const fit::Psd psd = fit::WelchPsd(c->residual, 1 / (c->abscissa[1] - c->abscissa[0]), segment);
        if (runs == 0) freq = psd.f, mean.assign(psd.p.size(), 0.0);
        if (psd.p.size() != mean.size()) continue;
        for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += psd.p[k];
        ++runs;
      }
      Series s{{}, {}, fit == b ? "baseline" : model_label, fit == b ? Series::Style::baseline : Series::Style::model};
      for (std::size_t k = 1; k < freq.size() && freq[k] <= 250; ++k)
        if (mean[k] > 0) s.x.push_back(freq[k]), s.y.push_back(mean[k] / runs);
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty()) f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) return;
  out->figures.push_back(std::move(f));
  out->captions.push_back("the rig, not the tyre: rig_resonance at " +
                          Significant(r.value[model::Idx(model::P::rig_hz)]) +
                          " Hz: the line every drum run's residual shares at one frequency, whatever the "
                          "speed and camber, gone with the rig's mode");
}

// drum_unevenness: every drum run's slow fz residual (its 20 ms means)
// against time, under the baseline and under r, beside the drum's fitted
// radius deviation around one revolution from the cleat.
void AddDrumUnevennessFigure(const CampaignFit& r, const CampaignFit* b, const std::string& model_label,
                             FigureList* out) {
  Figure f;
  for (const CampaignFit* fit : {b, &r}) {
    if (!fit) continue;
    Panel p;
    p.title = "drum runs, slow fz residual: " + (fit == b ? std::string("baseline") : model_label);
    p.xlabel = "t [s]";
    p.ylabel = "measured - model fz, 20 ms means [N]";
    Series s{{}, {}, "every run", Series::Style::open_points};
    for (const fit::ExperimentScore* e : OfType(*fit, model::ExperimentType::drum_cleat)) {
      const fit::ChannelScore* c = Channel(*e, "fz");
      if (!c || c->abscissa.size() != c->residual.size() || c->abscissa.size() < 2) continue;
      const double dt = c->abscissa[1] - c->abscissa[0];
      const auto window = static_cast<std::size_t>(std::max(1.0, std::round(0.02 / dt)));
      for (std::size_t i = 0; i + window <= c->residual.size(); i += window) {
        double mean = 0;
        for (std::size_t k = i; k < i + window; ++k) mean -= c->residual[k] / static_cast<double>(window);
        s.x.push_back(c->abscissa[i + window / 2]);
        s.y.push_back(mean);
      }
    }
    if (s.x.empty()) continue;
    p.series.push_back(std::move(s));
    f.panels.push_back(std::move(p));
  }
  const std::array<double, 4> h = model::DrumHarmonicsOf(r.value);
  Panel radius;
  radius.title = "the drum's radius deviation, fitted";
  radius.xlabel = "drum angle from the cleat [deg]";
  radius.ylabel = "dR [mm]";
  Series dr{{}, {}, "dR(theta)", Series::Style::model};
  for (int deg = 0; deg <= 360; deg += 5) {
    const double t = deg * 3.14159265358979323846 / 180;
    dr.x.push_back(deg);
    dr.y.push_back(1e3 * model::DrumRadiusDeviation(h, t));
  }
  radius.series.push_back(std::move(dr));
  f.panels.push_back(std::move(radius));
  const double rms = std::sqrt((h[0] * h[0] + h[1] * h[1] + h[2] * h[2] + h[3] * h[3]) / 2);
  out->figures.push_back(std::move(f));
  out->captions.push_back("the rig, not the tyre: drum_unevenness, " + Significant(1e3 * rms) +
                          " mm rms out of round: the slow swell of fz every drum run shares, tied to the cleat's "
                          "place on the drum, gone with the drum's radius deviation");
}

void AddArtefactFigures(const CampaignFit& r, const CampaignFit* b, const std::string& model_label, FigureList* out) {
  const auto has = [&](model::Extension e) { return r.model.Has(e); };
  if (has(model::Extension::plank_unevenness)) AddPlankFigure(r, b, out);
  if (has(model::Extension::hysteresis)) AddHysteresisFigure(r, b, model_label, out);
  if (has(model::Extension::rig_resonance)) AddRigResonanceFigure(r, b, model_label, out);
  if (has(model::Extension::drum_unevenness)) AddDrumUnevennessFigure(r, b, model_label, out);
}

// Every figure of the report with its caption: one per experiment (its
// channels side by side), the footprints together, the rig artefacts'
// evidence, and the residuals against camber and load.
FigureList ReportFigures(const CampaignFit& r, const CampaignFit* b, const std::string& model_label) {
  FigureList out;
  AddExperimentFigures(r, b, model_label, &out);
  AddArtefactFigures(r, b, model_label, &out);
  Figure footprints = FootprintFigure(r, b, model_label);
  if (!footprints.panels.empty()) {
    out.figures.push_back(std::move(footprints));
    out.captions.push_back("footprints: the contact-patch laws against every print (all cambers)");
  }
  out.figures.push_back(ResidualFigure(r, b, model_label));
  out.captions.push_back("residuals: each experiment's nrmse against its camber and load");
  return out;
}

// The page's head, its title and the paragraph saying what the figures show.
std::string PageHead(const ReportInput& in, const std::string& model_label, bool with_baseline) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>mcswift report: "
    << Escape(in.info.tire_name) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222;line-height:1.4}"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}"
    << "td:first-child,th:first-child{text-align:left}figure{display:inline-block;margin:0.5em}"
    << "figcaption{font-size:90%;color:#555}img{max-width:100%}.bad{color:#b03a2e}.ok{color:#1e7b34}"
    << "li{margin:0.3em 0}\n</style></head><body>\n";
  h << "<h1>mcswift report: " << Escape(in.info.tire_name) << "</h1>\n<p>Campaign: "
    << Escape(in.info.campaign_file) << ". Model: <b>" << Escape(model_label)
    << "</b>. Figures: measurement thick black, " << Escape(model_label) << " red"
    << (with_baseline ? ", baseline (MF-Swift 6.0-like) dotted blue" : "") << ".</p>\n";
  return h.str();
}

// The diagnosis section: the findings, how the held-out nrmse was obtained,
// and the table of every candidate scored.
std::string DiagnosisSection(const diagnosis::Diagnosis& d) {
  std::ostringstream h;
  h << "<h2 id=\"diagnosis\">Diagnosis</h2>\n<ol>\n";
  for (const std::string& s : Findings(d)) h << "<li>" << Escape(s) << "</li>\n";
  h << "</ol>\n<p>" << Escape(d.validation) << ".</p>\n";
  h << "<table><tr><th>step</th><th>candidate</th><th>delta-BIC</th><th>extra parameters</th><th>fit nrmse</th>"
       "<th>held-out nrmse</th><th>held-out, revealing experiments</th><th>verdict</th></tr>\n";
  for (const diagnosis::Candidate& c : d.candidates) {
    h << "<tr><td>" << c.step << "</td><td>" << Escape(c.extension) << "</td>";
    if (c.failed) {
      h << "<td colspan=\"5\"></td><td class=\"bad\">failed: " << Escape(c.message) << "</td></tr>\n";
      continue;
    }
    h << "<td>" << Significant(c.delta_bic, 4) << "</td><td>" << c.delta_k << "</td><td>" << Significant(c.nrmse_fit)
      << "</td><td>" << Significant(c.nrmse_holdout) << "</td><td>" << Significant(c.holdout_revealing_before)
      << " &rarr; " << Significant(c.holdout_revealing_after)
      << (c.channel_best.empty() ? std::string()
                                 : "<br><small>" + Escape(c.channel_best) + " " + Significant(c.channel_best_before) +
                                       " &rarr; " + Significant(c.channel_best_after) + "</small>")
      << "</td><td class=\""
      << (c.significant ? "ok\">significant" : "\">not significant")
      << (c.message.empty() ? "" : ": " + Escape(c.message)) << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

// The parameter table: value, std, unit, property-file key and status of every parameter.
std::string ParameterTable(const CampaignFit& r) {
  std::ostringstream h;
  h << "<h2 id=\"parameters\">Parameters</h2>\n<table><tr><th>name</th><th>value</th><th>std</th><th>unit</th>"
       "<th>property-file key</th><th>status</th></tr>\n";
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    const model::ParamSpec& s = model::kParamSpecs[i];
    const Display dp = DisplayOf(static_cast<model::P>(i));
    h << "<tr><td>" << s.name << "</td><td>" << Fixed(r.value[i] * dp.factor, dp.digits) << "</td><td>"
      << (r.identified[i] ? Fixed(r.std[i] * dp.factor, dp.digits + 1) : "-") << "</td><td>" << dp.unit << "</td><td>"
      << Escape(std::string(s.key)) << "</td><td>"
      << (r.identified[i] ? "identified" : r.at_bound[i] ? "at a bound: not identified" : r.free[i] ? "free, not identifiable" : "held") << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

// The paragraph naming the six strongest parameter correlations ("" when there are none).
std::string StrongestCorrelations(const CampaignFit& r) {
  struct Corr {
    std::size_t a, c;
    double rho;
  };
  std::vector<Corr> corr;
  for (std::size_t a = 0; a < model::kNumParams; ++a)
    for (std::size_t c = a + 1; c < model::kNumParams; ++c)
      if (r.correlation.rows() == static_cast<Eigen::Index>(model::kNumParams) &&
          std::isfinite(r.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(c))))
        corr.push_back({a, c, r.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(c))});
  std::sort(corr.begin(), corr.end(), [](const Corr& x, const Corr& y) { return std::abs(x.rho) > std::abs(y.rho); });
  if (corr.empty()) return "";
  std::ostringstream h;
  h << "<p>Strongest correlations: ";
  for (std::size_t k = 0; k < corr.size() && k < 6; ++k)
    h << (k ? ", " : "") << model::kParamSpecs[corr[k].a].name << "&ndash;" << model::kParamSpecs[corr[k].c].name
      << " " << Fixed(corr[k].rho, 3);
  h << ".</p>\n";
  return h.str();
}

// The experiment table: each experiment's nrmse under the model (and the baseline's).
std::string ExperimentTable(const CampaignFit& r, const CampaignFit* b, const std::string& model_label) {
  std::ostringstream h;
  h << "<h2 id=\"experiments\">Experiments</h2>\n<table><tr><th>experiment</th><th>type</th><th>camber [deg]</th>"
       "<th>n</th><th>nrmse "
    << Escape(model_label) << "</th>" << (b ? "<th>nrmse baseline</th>" : "") << "<th>note</th></tr>\n";
  for (std::size_t i = 0; i < r.experiments.size(); ++i) {
    const fit::ExperimentScore& e = r.experiments[i];
    h << "<tr><td>" << Escape(e.id) << "</td><td>" << Escape(std::string(model::TypeName(e.type))) << "</td><td>"
      << Fixed(e.camber * kRadToDeg, 1) << "</td><td>" << e.n << "</td><td>" << Significant(e.nrmse) << "</td>";
    if (b) h << "<td>" << (i < b->experiments.size() ? Significant(b->experiments[i].nrmse) : "") << "</td>";
    h << "<td>" << Escape(e.holdout && e.note.find("held out") == std::string::npos ? "held out; " + e.note : e.note)
      << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

// The figures section: every figure drawn as SVG and inlined with its caption.
std::string FigureSection(const FigureList& figures) {
  const std::vector<std::string> svgs = RenderSvg(figures.figures);
  std::string h = "<h2 id=\"figures\">Measured and simulated</h2>\n";
  for (std::size_t k = 0; k < svgs.size(); ++k)
    h += "<figure><img alt=\"" + Escape(figures.captions[k]) + "\" src=\"data:image/svg+xml;base64," + Base64(svgs[k]) +
         "\"><figcaption>" + Escape(figures.captions[k]) + "</figcaption></figure>\n";
  return h;
}

// The footprints section: the outline images inlined as PNGs ("" when there are none).
std::string FootprintSection(const std::vector<ReportImage>& footprints) {
  if (footprints.empty()) return "";
  std::ostringstream h;
  h << "<h2 id=\"footprints\">Footprints</h2>\n";
  for (const ReportImage& im : footprints)
    h << "<figure><img alt=\"" << Escape(im.caption) << "\" src=\"data:image/png;base64," << Base64(im.png)
      << "\" width=\"360\"><figcaption>" << Escape(im.caption) << "</figcaption></figure>\n";
  return h.str();
}

// The end of the page, with a self-check the browser test reads: every image decoded with a size.
std::string SelfCheckAndEnd() {
  return "<pre id=\"selfcheck\"></pre>\n<script>\nwindow.addEventListener('load',function(){"
         "var im=document.images,bad=0,zero=0;for(var i=0;i<im.length;i++){if(!im[i].complete||im[i].naturalWidth==0)"
         "bad++;var r=im[i].getBoundingClientRect();if(r.width==0||r.height==0)zero++;}"
         "var ext=0,all=document.querySelectorAll('[src],[href]');for(var k=0;k<all.length;k++){"
         "var u=all[k].getAttribute('src')||all[k].getAttribute('href');"
         "if(u.indexOf('data:')!=0&&u.charAt(0)!='#')ext++;}"
         "document.getElementById('selfcheck').textContent='images='+im.length+' broken='+bad+' zero_size='+zero+"
         "' external='+ext;});"
         "\n</script>\n</body></html>\n";
}

}  // namespace

std::string HtmlReport(const ReportInput& in) {
  const CampaignFit& r = *in.model;
  const CampaignFit* b = in.baseline && !(in.baseline->model == r.model) ? in.baseline : nullptr;
  const std::string model_label = ModelLabel(r);
  const FigureList figures = ReportFigures(r, b, model_label);
  std::ostringstream h;
  h << PageHead(in, model_label, b != nullptr);
  if (const diagnosis::Diagnosis* d = in.diagnosis) h << DiagnosisSection(*d);
  h << ParameterTable(r) << StrongestCorrelations(r) << ExperimentTable(r, b, model_label) << FigureSection(figures)
    << FootprintSection(in.footprints) << SelfCheckAndEnd();
  return h.str();
}

}  // namespace mcswift::reports
