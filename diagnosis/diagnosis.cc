#include "diagnosis/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "data/campaign.h"
#include "data/error.h"
#include "data/text.h"
#include "fit/modal.h"
#include "fit/ring_fit.h"
#include "pipeline/parallel.h"

namespace mcswift::diagnosis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kCamberShown = 0.5 * kDeg;  // an experiment "at camber"

using data::Significant;

double Mean(const std::vector<double>& v) {
  double acc = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) acc += x, ++n;
  return n ? acc / n : kNaN;
}

// An experiment's held-out score: the nrmse of its channels that carry a
// signal (fit::SignalNrmse), its own nrmse when none does.
double HeldOutScore(const fit::ExperimentScore& e) {
  const double s = fit::SignalNrmse(e.channels);
  return std::isfinite(s) ? s : e.nrmse;
}

// An experiment's held-out nrmse per channel that carries a signal.
std::map<std::string, double> HeldOutChannels(const fit::ExperimentScore& e) {
  std::map<std::string, double> out;
  for (const fit::ChannelScore& c : e.channels)
    if (std::isfinite(c.nrmse) && fit::CarriesSignal(c)) out[c.channel] = c.nrmse;
  return out;
}

// The operating variables of an experiment (NaN where it has none).
struct Operating {
  double camber = kNaN, load = kNaN, load_case = kNaN, height = kNaN;
};

Operating OperatingOf(const fit::ExperimentData& e) {
  Operating o;
  o.camber = std::abs(e.camber);
  if (!e.static_samples.empty()) {
    double top = 0;
    for (const auto& s : e.static_samples) top = std::max(top, s.fz);
    o.load = top;
    o.load_case = static_cast<double>(static_cast<int>(e.static_samples[0].load_case));
  }
  if (!e.rolling_samples.empty()) {
    double acc = 0;
    for (const auto& s : e.rolling_samples) acc += s.fz;
    o.load = acc / static_cast<double>(e.rolling_samples.size());
  }
  if (!e.footprint_samples.empty()) {
    double acc = 0;
    for (const auto& s : e.footprint_samples) acc += s.fz;
    o.load = acc / static_cast<double>(e.footprint_samples.size());
  }
  for (const auto& run : e.envelope_runs) {
    o.load = run.fz0;
    o.height = 0;
    for (double h : run.road.height) o.height = std::max(o.height, std::abs(h));
  }
  for (const auto& run : e.relaxation_runs) o.load = run.fz;
  return o;
}

using pipeline::GroupOf;
using pipeline::NoiseLevels;

bool AtCamber(const fit::ExperimentData& e) {
  if (std::abs(e.camber) >= kCamberShown) return true;
  for (const auto& f : e.footprint_samples)
    if (std::abs(f.camber) >= kCamberShown) return true;
  return false;
}

// An experiment reveals a mechanism when its type is one the registry names
// and it has the condition the mechanism shows under (a camber effect at
// camber; a load or speed effect in any experiment that has a load or a
// speed, which every one of those types has).
bool Reveals(const model::ExtensionSpec& spec, const fit::ExperimentData& e) {
  if (!spec.revealed_by.Has(e.type)) return false;
  switch (spec.condition) {
    case model::Condition::camber: return AtCamber(e);
    case model::Condition::load:
    case model::Condition::speed: return true;
  }
  return false;
}

const char* ConditionWords(model::Condition c) {
  switch (c) {
    case model::Condition::camber: return " experiments at camber";
    case model::Condition::load: return " experiments";
    case model::Condition::speed: return " experiments at several speeds";
  }
  return "";
}

// Two mechanisms can only mask each other where they show in the same
// experiment types.
bool ShareExperiments(const model::ExtensionSpec& a, const model::ExtensionSpec& b) {
  return a.revealed_by.Intersects(b.revealed_by);
}

int FreeIdentified(const pipeline::CampaignFit& r) {
  int k = 0;
  for (std::size_t i = 0; i < model::kNumParams; ++i) k += r.free[i] && r.identified[i];
  // The plank's knot values beyond their rms (plank_unevenness).
  if (r.identified[model::Idx(model::P::plank_unevenness)]) k += r.relaxation.plank.dof - 1;
  return k;
}

}  // namespace

double ChannelDeviance(double rss, int n, double sigma) {
  if (n <= 0 || !(sigma > 0)) return 0;
  const double s2 = std::max(rss / n, sigma * sigma);
  return n * std::log(s2 / (sigma * sigma)) + rss / s2;
}

namespace {

// The deviance (ChannelDeviance) of the fitted experiments, summed over
// each experiment's channels with the measured noise levels; channels whose
// noise is unknown stay out. It is the chi^2 where every residual is at its
// noise.
void Chi2(const pipeline::CampaignFit& r, const std::vector<std::vector<double>>& noise, double* chi2, int* n) {
  *chi2 = 0;
  *n = 0;
  for (std::size_t i = 0; i < r.experiments.size(); ++i) {
    const fit::ExperimentScore& e = r.experiments[i];
    if (!e.fitted) continue;
    for (std::size_t c = 0; c < e.channels.size() && c < noise[i].size(); ++c) {
      const double s = noise[i][c];
      if (!(s > 0)) continue;
      double rss = 0;
      for (double v : e.channels[c].residual) rss += v * v;
      const int k = static_cast<int>(e.channels[c].residual.size());
      *chi2 += ChannelDeviance(rss, k, s);
      *n += k;
    }
  }
}

// Mean over experiment types of the mean nrmse of the experiments selected.
double TypeMean(const fit::Measurements& m, const std::vector<double>& per_experiment,
                const std::function<bool(std::size_t)>& use) {
  std::map<std::string, std::vector<double>> by_type;
  for (std::size_t i = 0; i < per_experiment.size(); ++i)
    if (use(i) && std::isfinite(per_experiment[i]))
      by_type[std::string(model::TypeName(m.experiments[i].type))].push_back(per_experiment[i]);
  std::vector<double> means;
  for (const auto& [t, v] : by_type) means.push_back(Mean(v));
  return Mean(means);
}

class Scorer {
 public:
  Scorer(const fit::Measurements& m, const Options& o) : m_(m), o_(o) {
    for (const auto& e : m.experiments) has_holdout_ = has_holdout_ || e.holdout;
    // k-fold: within each type, the experiments in campaign order go to
    // folds 0, 1, ..., k-1 in turn, so every fold holds some of each type.
    std::map<int, int> rank;
    fold_.assign(m.experiments.size(), -1);
    for (std::size_t i = 0; i < m.experiments.size(); ++i) {
      const auto& e = m.experiments[i];
      if (e.holdout || !e.supported) continue;
      fold_[i] = rank[static_cast<int>(e.type)]++ % o.folds;
    }
  }

  bool has_holdout() const { return has_holdout_; }

  // Fits the models; each gets the full fit and its held-out scores.
  std::vector<ModelScore> Score(const std::vector<model::ExtensionSet>& models) const {
    const int per_model = has_holdout_ ? 1 : 1 + o_.folds;
    std::vector<pipeline::CampaignFit> fits(models.size() * static_cast<std::size_t>(per_model));
    std::vector<std::string> errors(fits.size());
    pipeline::Parallel(fits.size(), o_.threads, [&](std::size_t j) {
      const std::size_t mi = j / static_cast<std::size_t>(per_model);
      const int fold = static_cast<int>(j % static_cast<std::size_t>(per_model)) - 1;
      pipeline::CampaignOptions fo = o_.fit;
      fo.static_fit.model = models[mi];
      fo.static_fit.progress = nullptr;
      fo.static_fit.threads = 1;
      try {
        if (fold < 0) {
          fits[j] = pipeline::FitCampaign(m_, fo);
        } else {
          fit::Measurements mf = m_;
          for (std::size_t i = 0; i < mf.experiments.size(); ++i)
            if (fold_[i] == fold) mf.experiments[i].holdout = true;
          fits[j] = pipeline::FitCampaign(mf, fo);
        }
      } catch (const std::exception& ex) {
        errors[j] = ex.what();
      }
    });
    std::vector<ModelScore> out;
    for (std::size_t mi = 0; mi < models.size(); ++mi) {
      ModelScore s;
      s.model = models[mi];
      const std::size_t base = mi * static_cast<std::size_t>(per_model);
      for (int f = 0; f < per_model; ++f)
        if (!errors[base + static_cast<std::size_t>(f)].empty()) {
          s.failed = true;
          s.message = errors[base + static_cast<std::size_t>(f)];
        }
      if (s.failed) {
        out.push_back(std::move(s));
        continue;
      }
      s.fit = std::move(fits[base]);
      if (!s.fit.static_fit.usable) {
        s.failed = true;
        s.message = "the fit did not give a usable solution: " + s.fit.static_fit.message;
      }
      s.holdout_by_experiment.assign(m_.experiments.size(), kNaN);
      s.holdout_channels.assign(m_.experiments.size(), {});
      const auto held_out = [&s](std::size_t i, const fit::ExperimentScore& e) {
        s.holdout_by_experiment[i] = HeldOutScore(e);
        s.holdout_channels[i] = HeldOutChannels(e);
      };
      if (has_holdout_) {
        for (std::size_t i = 0; i < m_.experiments.size(); ++i)
          if (m_.experiments[i].holdout) held_out(i, s.fit.experiments[i]);
      } else {
        for (int f = 0; f < o_.folds; ++f) {
          const pipeline::CampaignFit& rf = fits[base + 1 + static_cast<std::size_t>(f)];
          for (std::size_t i = 0; i < m_.experiments.size(); ++i)
            if (fold_[i] == f && i < rf.experiments.size()) held_out(i, rf.experiments[i]);
        }
      }
      s.nrmse_fit = s.fit.nrmse;
      s.nrmse_holdout = TypeMean(m_, s.holdout_by_experiment, [](std::size_t) { return true; });
      s.k = FreeIdentified(s.fit);
      out.push_back(std::move(s));
    }
    return out;
  }

 private:
  const fit::Measurements& m_;
  const Options& o_;
  bool has_holdout_ = false;
  std::vector<int> fold_;
};

// Residual structure worth a sentence: a residual above noise_factor times
// the noise, or a trend with the operating variables in a residual that is
// itself clearly above the noise (a trend of rms/noise in a residual at the
// noise level follows the noise estimate, not the model).
bool Structured(const Discrepancy& x, const Options& o) {
  if (!(std::isfinite(x.noise_nrmse) && x.noise_nrmse > 0)) return x.trend.p < o.trend_p;
  return x.nrmse > o.noise_factor * x.noise_nrmse || (x.trend.p < o.trend_p && x.nrmse > 1.5 * x.noise_nrmse);
}

// The residuals of one group of experiments (one type, one channel) under a fit.
struct GroupResidual {
  std::vector<double> nrmse, noise_nrmse, excess, camber, load, load_case, height;
  double bias_num = 0, meas_sq = 0;
  int samples = 0;
  std::string lone_id;
};

// The fitted channels' residuals by (experiment group, channel).
std::map<std::pair<std::string, std::string>, GroupResidual> GroupResiduals(
    const fit::Measurements& m, const pipeline::CampaignFit& r, const std::vector<std::vector<double>>& noise) {
  std::map<std::pair<std::string, std::string>, GroupResidual> groups;
  for (std::size_t i = 0; i < m.experiments.size() && i < r.experiments.size(); ++i) {
    const fit::ExperimentScore& s = r.experiments[i];
    if (!s.fitted) continue;
    const Operating op = OperatingOf(m.experiments[i]);
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      const fit::ChannelScore& ch = s.channels[c];
      if (!std::isfinite(ch.nrmse)) continue;
      GroupResidual& a = groups[{GroupOf(m.experiments[i]), ch.channel}];
      a.lone_id = s.id;
      a.nrmse.push_back(ch.nrmse);
      const double sigma = c < noise[i].size() ? noise[i][c] : kNaN;
      a.noise_nrmse.push_back(ch.rms > 0 ? sigma * ch.nrmse / ch.rms : kNaN);
      // What the trends are tested on: the residual in units of the noise
      // (nrmse itself falls with the channel's range even for pure noise).
      a.excess.push_back(sigma > 0 ? ch.rms / sigma : ch.nrmse);
      a.camber.push_back(op.camber);
      a.load.push_back(op.load);
      a.load_case.push_back(op.load_case);
      a.height.push_back(op.height);
      for (std::size_t k = 0; k < ch.residual.size() && k < ch.measured.size(); ++k) {
        a.bias_num += ch.residual[k] * (ch.measured[k] > 0 ? 1.0 : ch.measured[k] < 0 ? -1.0 : 0.0);
        a.meas_sq += ch.measured[k] * ch.measured[k];
        ++a.samples;
      }
    }
  }
  return groups;
}

// The strongest trend of the group's rms/noise against an operating variable
// (none: p = 1); each permutation test takes the next seed from *seed.
Trend StrongestTrend(const GroupResidual& a, unsigned* seed) {
  Trend trend;
  for (const auto& [name, v] : {std::pair<const char*, const std::vector<double>*>{"camber", &a.camber},
                                {"load", &a.load},
                                {"load_case", &a.load_case},
                                {"height", &a.height}}) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < v->size(); ++k)
      if (std::isfinite((*v)[k])) x.push_back((*v)[k]), y.push_back(a.excess[k]);
    if (x.size() < 4 || *std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()) <= 0)
      continue;
    const double p = PermutationP(x, y, (*seed)++);
    if (p < trend.p) {
      const double mx = Mean(x), my = Mean(y);
      double sxy = 0, sxx = 0;
      for (std::size_t k = 0; k < x.size(); ++k) sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
      trend = {name, sxy / sxx, p};
    }
  }
  return trend;
}

}  // namespace

double PermutationP(const std::vector<double>& x, const std::vector<double>& y, unsigned seed, int permutations) {
  const std::size_t n = x.size();
  if (n < 4 || y.size() != n) return 1.0;
  const auto corr = [n](const std::vector<double>& a, const std::vector<double>& b) {
    const double ma = std::accumulate(a.begin(), a.end(), 0.0) / static_cast<double>(n);
    const double mb = std::accumulate(b.begin(), b.end(), 0.0) / static_cast<double>(n);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
  };
  const double r0 = std::abs(corr(x, y));
  if (r0 == 0) return 1.0;
  std::mt19937 rng(seed);
  std::vector<double> yp = y;
  int hits = 0;
  for (int k = 0; k < permutations; ++k) {
    std::shuffle(yp.begin(), yp.end(), rng);
    if (std::abs(corr(x, yp)) >= r0 - 1e-12) ++hits;
  }
  return (hits + 1.0) / (permutations + 1.0);
}

std::vector<Discrepancy> Discrepancies(const fit::Measurements& m, const pipeline::CampaignFit& r,
                                       const std::vector<std::vector<double>>& noise, const Options& o) {
  std::vector<Discrepancy> out;
  unsigned seed = o.seed;
  for (auto& [key, a] : GroupResiduals(m, r, noise)) {
    Discrepancy d;
    d.experiment = a.nrmse.size() == 1 ? a.lone_id : key.first;
    d.channel = key.second;
    d.experiments = static_cast<int>(a.nrmse.size());
    double sq = 0, nsq = 0;
    int nn = 0;
    for (std::size_t k = 0; k < a.nrmse.size(); ++k) {
      sq += a.nrmse[k] * a.nrmse[k];
      if (std::isfinite(a.noise_nrmse[k])) nsq += a.noise_nrmse[k] * a.noise_nrmse[k], ++nn;
    }
    d.nrmse = std::sqrt(sq / static_cast<double>(a.nrmse.size()));
    d.noise_nrmse = nn ? std::sqrt(nsq / nn) : kNaN;
    d.bias = a.samples && a.meas_sq > 0 ? (a.bias_num / a.samples) / std::sqrt(a.meas_sq / a.samples) : 0.0;
    d.trend = StrongestTrend(a, &seed);
    d.structured = Structured(d, o);
    d.trend_significant = d.trend.p < o.trend_p;
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const Discrepancy& a, const Discrepancy& b) {
    const double ra = std::isfinite(a.noise_nrmse) && a.noise_nrmse > 0 ? a.nrmse / a.noise_nrmse : a.nrmse;
    const double rb = std::isfinite(b.noise_nrmse) && b.noise_nrmse > 0 ? b.nrmse / b.noise_nrmse : b.nrmse;
    return ra > rb;
  });
  return out;
}

namespace {

// Reports a line of progress when the caller asked for it.
void Say(const Options& o, const std::string& s) {
  if (o.progress) o.progress(s);
}

// The campaign the selection fits: the drum cleat runs switched off and
// cleared (no ring fit per refit); *drum gets how many there were.
fit::Measurements WithoutDrumRuns(const fit::Measurements& campaign, int* drum) {
  fit::Measurements m = campaign;
  *drum = 0;
  for (auto& e : m.experiments)
    if (!e.drum_runs.empty()) e.supported = false, e.drum_runs.clear(), ++*drum;
  return m;
}

// The number of experiments the diagnosis fits before the drum stage.
// Input checks: throws data::InputError when that leaves too little to
// diagnose (a campaign of drum runs alone goes to the drum stage).
int FittedExperiments(const fit::Measurements& m, int drum_runs, const Options& o) {
  int fitted = 0, held = 0;
  for (const auto& e : m.experiments) {
    if (!e.supported) continue;
    (e.holdout ? held : fitted)++;
  }
  if (fitted == 0 && held > 0)
    data::Fail(o.source, 0, "holdout", "true", "every experiment is held out: nothing is left to fit");
  if (fitted == 0 && held == 0 && drum_runs >= 2 && o.drum) return 0;
  if (fitted < 2)
    data::Fail(o.source, 0, "experiments", std::to_string(fitted),
               "too few experiments for a diagnosis: it needs at least two that are fitted");
  return fitted;
}

// How the held-out nrmse is obtained, in words.
std::string ValidationWords(const Scorer& scorer, int folds) {
  return scorer.has_holdout()
             ? "held-out nrmse on the campaign's holdout experiments"
             : "held-out nrmse by " + std::to_string(folds) +
                   "-fold cross-validation over the experiments (each experiment scored by a fit that did not see it)";
}

// Sets the chi^2 and the BIC of a scored model from the measured noise levels.
void Finish(const std::vector<std::vector<double>>& noise, ModelScore* s) {
  Chi2(s->fit, noise, &s->chi2, &s->n);
  s->bic = s->chi2 + s->k * std::log(std::max(1, s->n));
}

// The baseline's score, chi^2 and BIC included; *noise gets the campaign's
// noise levels, measured against the baseline's channels.
ModelScore ScoreBaseline(const fit::Measurements& m, const Options& o, const Scorer& scorer,
                         std::vector<std::vector<double>>* noise) {
  Say(o, "diagnose: fitting the baseline (MF-Swift 6.0-like)");
  std::vector<ModelScore> first = scorer.Score({model::ExtensionSet::Baseline()});
  ModelScore baseline = std::move(first[0]);
  if (baseline.failed)
    data::Fail(o.source, 0, "model", "baseline", "the baseline fit failed: " + baseline.message);
  *noise = NoiseLevels(m, baseline.fit);
  Finish(*noise, &baseline);
  return baseline;
}

// The extensions this campaign can reveal at all; each of the others goes to
// *not_identifiable with the experiments it would need.
std::vector<model::Extension> CandidatePool(const fit::Measurements& m,
                                            std::vector<NotIdentifiable>* not_identifiable) {
  std::vector<model::Extension> pool;
  for (std::size_t k = 0; k < model::kNumExtensions; ++k) {
    const auto ext = static_cast<model::Extension>(k);
    const model::ExtensionSpec& spec = model::Spec(ext);
    if (spec.kind == model::MechanismKind::parameter_variation) continue;  // SelectVariations generates them
    bool seen = false;
    for (const auto& e : m.experiments) seen = seen || (!e.holdout && e.supported && Reveals(spec, e));
    if (seen) {
      pool.push_back(ext);
      continue;
    }
    std::string types;
    for (int t = 0; t < model::kNumExperimentTypes; ++t)
      if (spec.revealed_by.Has(static_cast<model::ExperimentType>(t)))
        types += (types.empty() ? "" : ", ") + std::string(model::TypeName(static_cast<model::ExperimentType>(t)));
    not_identifiable->push_back({std::string(spec.name), "not identifiable from these experiments: it shows in " +
                                                             types + ConditionWords(spec.condition) +
                                                             ", and the campaign fits none"});
  }
  return pool;
}

// What the rounds of the forward selection share.
struct SelectionContext {
  const fit::Measurements& m;  // the campaign without its drum runs
  const Options& o;            // the caller's options (progress)
  const Options& opt;          // with the number of folds the campaign allows
  const Scorer& scorer;
  const std::vector<std::vector<double>>& noise;  // per experiment and channel
};

// Whether candidate c cuts the held-out nrmse by min_holdout_gain: of the
// experiments that reveal it, pooled, or of one of their channels (per
// experiment type) while it raises none by as much.
bool CutsHeldOut(const Options& o, const Candidate& c) {
  const double keep = 1 - o.min_holdout_gain;
  if (c.holdout_revealing_after < keep * c.holdout_revealing_before) return true;
  return !c.channel_best.empty() && c.channel_best_after < keep * c.channel_best_before &&
         c.channel_worst_after <= (1 + o.min_holdout_gain) * c.channel_worst_before;
}

// The selection's rule: a candidate whose parameters are identified, whose
// delta-BIC is below -bic_threshold, and that cuts the held-out nrmse where
// it shows (CutsHeldOut).
bool PassesSelection(const Options& o, bool identified, const Candidate& c) {
  return identified && c.delta_bic < -o.bic_threshold && CutsHeldOut(o, c);
}

// Sets c's evidence per experiment type and channel: the held-out nrmse of
// each channel that carries a signal, averaged over the type's experiments
// that `use` accepts, before (model `before`) and after (`after`); the
// channel cut most and the one raised most.
void ChannelEvidence(const fit::Measurements& m, const ModelScore& before, const ModelScore& after,
                     const std::function<bool(std::size_t)>& use, Candidate* c) {
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> by;  // "type channel"
  for (std::size_t i = 0; i < m.experiments.size(); ++i) {
    if (!use(i) || i >= before.holdout_channels.size() || i >= after.holdout_channels.size()) continue;
    for (const auto& [channel, b] : before.holdout_channels[i]) {
      const auto a = after.holdout_channels[i].find(channel);
      if (a == after.holdout_channels[i].end()) continue;
      auto& v = by[std::string(model::TypeName(m.experiments[i].type)) + " " + channel];
      v.first.push_back(b);
      v.second.push_back(a->second);
    }
  }
  double best = 0, worst = 0;
  for (const auto& [key, v] : by) {
    const double b = Mean(v.first), a = Mean(v.second);
    if (!(b > 0) || !std::isfinite(a)) continue;
    const double ratio = a / b;
    if (c->channel_best.empty() || ratio < best)
      best = ratio, c->channel_best = key, c->channel_best_before = b, c->channel_best_after = a;
    if (c->channel_worst.empty() || ratio > worst)
      worst = ratio, c->channel_worst = key, c->channel_worst_before = b, c->channel_worst_after = a;
  }
}

// The parameters of extension e that model `set` uses: its own, and of a
// law beyond the catalogue the coefficients of its order.
std::vector<model::P> OwnParams(model::Extension e, const model::ExtensionSet& set) {
  if (e != model::Extension::parameter_variation) return model::Spec(e).params;
  if (set.variation() && set.variation()->order > 1) return {model::P::var_k1, model::P::var_k2};
  return {model::P::var_k1};
}

// Extension e's name in model `set` (a law beyond the catalogue: "c_y~fz").
std::string NameIn(model::Extension e, const model::ExtensionSet& set) {
  if (e == model::Extension::parameter_variation && set.variation()) return model::VariationName(*set.variation());
  return std::string(model::Spec(e).name);
}

// The candidate row of extension group `g` scored as *s on top of `current`
// (completes *s's chi^2 and BIC unless its fit failed).
Candidate JudgeCandidate(const SelectionContext& c, const std::vector<model::Extension>& g, int step,
                         const ModelScore& current, ModelScore* s) {
  Candidate cand;
  for (model::Extension e : g) {
    cand.extension += (cand.extension.empty() ? "" : "+") + NameIn(e, s->model);
    for (model::P p : OwnParams(e, s->model)) cand.params.push_back(std::string(model::Spec(p).name));
  }
  cand.step = step;
  cand.failed = s->failed;
  cand.message = s->message;
  if (s->failed) return cand;
  Finish(c.noise, s);
  cand.nrmse_fit = s->nrmse_fit;
  cand.nrmse_holdout = s->nrmse_holdout;
  cand.delta_chi2 = s->chi2 - current.chi2;
  cand.delta_k = s->k - current.k;
  cand.delta_bic = s->bic - current.bic;
  const auto revealing = [&](std::size_t i) {
    for (model::Extension e : g)
      if (Reveals(model::Spec(e), c.m.experiments[i])) return true;
    return false;
  };
  cand.holdout_revealing_before = TypeMean(c.m, current.holdout_by_experiment, revealing);
  cand.holdout_revealing_after = TypeMean(c.m, s->holdout_by_experiment, revealing);
  ChannelEvidence(c.m, current, *s, revealing, &cand);
  // Its own parameters must be identified: a mechanism the fit cannot
  // pin down is not a cause.
  bool identified = true;
  for (model::Extension e : g)
    for (model::P p : OwnParams(e, s->model)) identified = identified && s->fit.identified[model::Idx(p)];
  cand.significant = PassesSelection(c.opt, identified, cand);
  if (!identified) cand.message = "its parameters are not identified by this campaign";
  return cand;
}

// The progress line of a scored candidate.
std::string CandidateLine(const Candidate& cand) {
  if (cand.failed) return "  " + cand.extension + ": FAILED: " + cand.message;
  return "  " + cand.extension + ": delta-BIC " + Significant(cand.delta_bic, 4) +
         ", held-out nrmse of the revealing experiments " + Significant(cand.holdout_revealing_before) + " -> " +
         Significant(cand.holdout_revealing_after) +
         (cand.channel_best.empty() ? ""
                                    : "; its " + cand.channel_best + " " + Significant(cand.channel_best_before) +
                                          " -> " + Significant(cand.channel_best_after) + ", " +
                                          cand.channel_worst + " " + Significant(cand.channel_worst_before) +
                                          " -> " + Significant(cand.channel_worst_after)) +
         (cand.significant ? " (significant)" : "");
}

// The index of the best significant group (-1: none), after scoring each
// group of extensions on top of `current`: the scores go to *scores, the
// candidates are appended to *candidates.
int EvaluateGroups(const SelectionContext& c, const std::vector<std::vector<model::Extension>>& groups, int step,
                   const ModelScore& current, std::vector<ModelScore>* scores, std::vector<Candidate>* candidates) {
  std::vector<model::ExtensionSet> models;
  for (const auto& g : groups) {
    model::ExtensionSet set = current.model;
    for (model::Extension e : g) set = set.With(e);
    models.push_back(set);
  }
  Say(c.o, "step " + std::to_string(step) + ": refitting " + std::to_string(models.size()) + " candidate(s)" +
               (groups[0].size() > 1 ? " (pairs: no single extension was significant)" : "") + " on " +
               std::to_string(c.opt.threads) + " thread(s)");
  *scores = c.scorer.Score(models);
  int best = -1;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    ModelScore& s = (*scores)[k];
    Candidate cand = JudgeCandidate(c, groups[k], step, current, &s);
    if (cand.significant && (best < 0 || s.bic < (*scores)[static_cast<std::size_t>(best)].bic))
      best = static_cast<int>(k);
    Say(c.o, CandidateLine(cand));
    candidates->push_back(std::move(cand));
  }
  return best;
}

// The pairs of extensions in the pool that show in the same experiment types.
std::vector<std::vector<model::Extension>> PairsSharingExperiments(const std::vector<model::Extension>& pool) {
  std::vector<std::vector<model::Extension>> groups;
  for (std::size_t a = 0; a < pool.size(); ++a)
    for (std::size_t c = a + 1; c < pool.size(); ++c)
      if (ShareExperiments(model::Spec(pool[a]), model::Spec(pool[c]))) groups.push_back({pool[a], pool[c]});
  return groups;
}

// The rig artefact e, kept by candidate `candidate`: the experiments that
// reveal it and what it explains, the channels whose residual it cuts most
// from fit `before` to fit `after`.
Artefact ArtefactOf(const SelectionContext& c, model::Extension e, int candidate, const ModelScore& before,
                    const ModelScore& after) {
  Artefact a;
  a.name = std::string(model::Spec(e).name);
  a.candidate = candidate;
  for (const fit::ExperimentData& x : c.m.experiments)
    if (!x.holdout && x.supported && Reveals(model::Spec(e), x)) a.experiments.push_back(x.id);
  struct Cut {
    std::string what;
    double before, after;
  };
  std::vector<Cut> cuts;
  const auto groups_before = GroupResiduals(c.m, before.fit, c.noise);
  for (const auto& [key, g] : GroupResiduals(c.m, after.fit, c.noise)) {
    const auto it = groups_before.find(key);
    if (it == groups_before.end()) continue;
    const auto rms_over_noise = [](const GroupResidual& r) {
      double sq = 0;
      for (double x : r.excess) sq += x * x;
      return r.excess.empty() ? kNaN : std::sqrt(sq / static_cast<double>(r.excess.size()));
    };
    cuts.push_back({key.first + ", " + key.second, rms_over_noise(it->second), rms_over_noise(g)});
  }
  std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.before - x.after > y.before - y.after; });
  for (std::size_t k = 0; k < cuts.size() && k < 2; ++k) {
    if (!(cuts[k].before > cuts[k].after)) break;
    a.evidence += std::string(k ? "; " : "") + cuts[k].what + ": residual " + Significant(cuts[k].before) +
                  " -> " + Significant(cuts[k].after) + " times the noise";
  }
  return a;
}

// The score of the model the forward selection ends with, starting from
// `current`; the candidates and the causes are appended to *d.
ModelScore SelectForward(const SelectionContext& c, std::vector<model::Extension> pool, ModelScore current,
                         Diagnosis* d) {
  // A round refits every remaining extension on top of the current model;
  // when none is significant alone, the pairs that show in the same
  // experiment types are tried: mechanisms that act on the same channels
  // together (the contour and the cambered carcass both set Fy and the axle
  // height at camber) may each make the fit worse without the other.
  for (int step = 1; !pool.empty(); ++step) {
    std::vector<std::vector<model::Extension>> groups;
    for (model::Extension e : pool) groups.push_back({e});
    std::vector<ModelScore> scores;
    int best = EvaluateGroups(c, groups, step, current, &scores, &d->candidates);
    if (best < 0 && pool.size() >= 2) {
      groups = PairsSharingExperiments(pool);
      if (!groups.empty()) best = EvaluateGroups(c, groups, ++step, current, &scores, &d->candidates);
    }
    if (best < 0) break;
    // The groups' candidates are the last ones appended.
    const int best_candidate = static_cast<int>(d->candidates.size() - groups.size()) + best;
    ModelScore& chosen = scores[static_cast<std::size_t>(best)];
    for (model::Extension e : groups[static_cast<std::size_t>(best)]) {
      if (model::Spec(e).kind == model::MechanismKind::tyre_mechanism) {
        d->causes.push_back(std::string(model::Spec(e).name));
        d->cause_candidate.push_back(best_candidate);
      } else {
        d->artefacts.push_back(ArtefactOf(c, e, best_candidate, current, chosen));
      }
      pool.erase(std::find(pool.begin(), pool.end(), e));
    }
    current = std::move(chosen);
  }
  return current;
}

// Removes the selected entry of e from *d's causes or artefacts (a law
// beyond the catalogue is read off the final model, FillVariations).
void Unselect(model::Extension e, Diagnosis* d) {
  const std::string name(model::Spec(e).name);
  for (std::size_t i = 0; i < d->causes.size(); ++i)
    if (d->causes[i] == name) {
      d->causes.erase(d->causes.begin() + static_cast<std::ptrdiff_t>(i));
      d->cause_candidate.erase(d->cause_candidate.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  d->artefacts.erase(std::remove_if(d->artefacts.begin(), d->artefacts.end(),
                                    [&](const Artefact& a) { return a.name == name; }),
                     d->artefacts.end());
}

// Backward elimination from the forward selection's model `current`: each
// kept entry is judged as a candidate on top of the model without it; the
// least significant of those that are not significant is dropped (to
// *d's dropped) and the rest judged again, until every one left is.
ModelScore EliminateBackward(const SelectionContext& c, ModelScore current, int step, Diagnosis* d) {
  while (true) {
    std::vector<model::Extension> kept;
    for (std::size_t k = 0; k < model::kNumExtensions; ++k)
      if (current.model.Has(static_cast<model::Extension>(k))) kept.push_back(static_cast<model::Extension>(k));
    if (kept.size() < 2) return current;  // a lone one was judged against the baseline itself
    std::vector<model::ExtensionSet> reduced;
    for (model::Extension e : kept) reduced.push_back(current.model.Without(e));
    Say(c.o, "step " + std::to_string(step) + ": is each of the " + std::to_string(kept.size()) +
                 " kept still significant on top of the others?");
    std::vector<ModelScore> scores = c.scorer.Score(reduced);
    int worst = -1;
    Candidate worst_cand;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (scores[k].failed) continue;
      Finish(c.noise, &scores[k]);
      ModelScore with = current;
      Candidate cand = JudgeCandidate(c, {kept[k]}, step, scores[k], &with);
      Say(c.o, CandidateLine(cand));
      if (!cand.significant && (worst < 0 || cand.delta_bic > worst_cand.delta_bic))
        worst = static_cast<int>(k), worst_cand = cand;
    }
    if (worst < 0) return current;
    worst_cand.message = "kept in the forward selection, not significant on top of the others: dropped";
    d->dropped.push_back(worst_cand);
    Unselect(kept[static_cast<std::size_t>(worst)], d);
    current = std::move(scores[static_cast<std::size_t>(worst)]);
    ++step;
  }
}

// The laws beyond the catalogue this campaign can test on top of fit r:
// each static parameter of model::kVariationTargets that r fits and
// identifies, with each condition the fitted static experiments vary (the
// load always, within every loop; the camber where they hold two or more).
std::vector<model::Variation> VariationCandidates(const fit::Measurements& m, const pipeline::CampaignFit& r) {
  bool static_data = false;
  std::vector<double> cambers;
  for (const fit::ExperimentData& e : m.experiments) {
    if (e.holdout || !e.supported || e.static_samples.empty()) continue;
    static_data = true;
    const double g = std::abs(e.camber);
    if (std::none_of(cambers.begin(), cambers.end(), [&](double x) { return std::abs(x - g) < kCamberShown; }))
      cambers.push_back(g);
  }
  std::vector<model::Variation> out;
  if (!static_data) return out;
  for (model::P p : model::kVariationTargets) {
    if (!r.free[model::Idx(p)] || !r.identified[model::Idx(p)]) continue;
    out.push_back({p, model::Condition::load, 1, m.nominal_load});
    if (cambers.size() >= 2) out.push_back({p, model::Condition::camber, 1, 0.0});
  }
  return out;
}

// Scores the laws on top of `current` as candidates of round `step`, each
// judged with opt's threshold; the index of the best significant one (-1:
// none), the scores in *scores.
int EvaluateVariations(const SelectionContext& c, const std::vector<model::Variation>& laws, int step,
                       const ModelScore& current, std::vector<ModelScore>* scores, Diagnosis* d) {
  std::vector<model::ExtensionSet> models;
  for (const model::Variation& v : laws) models.push_back(current.model.With(v));
  Say(c.o, "step " + std::to_string(step) + ": refitting " + std::to_string(models.size()) +
               " law(s) beyond the catalogue (a parameter varying with a condition)");
  *scores = c.scorer.Score(models);
  int best = -1;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    ModelScore& sc = (*scores)[k];
    Candidate cand = JudgeCandidate(c, {model::Extension::parameter_variation}, step, current, &sc);
    if (cand.significant && (best < 0 || sc.bic < (*scores)[static_cast<std::size_t>(best)].bic))
      best = static_cast<int>(k);
    Say(c.o, CandidateLine(cand));
    d->candidates.push_back(std::move(cand));
  }
  return best;
}

// Beyond the catalogue (MODEL.md, last section): every law
// VariationCandidates proposes on top of the catalogue's selection,
// judged as a candidate with the threshold raised by 2 ln(number tested)
// (Bonferroni in BIC's units: each law tested is one more chance of a
// false one). The best significant one is kept, its quadratic form tried on
// top of it; with a law kept, the catalogue's entries it may have masked
// (their gain drowned in its misfit) are judged again, forward then
// backward.
ModelScore SelectVariations(const SelectionContext& c, ModelScore current, Diagnosis* d) {
  const std::vector<model::Variation> laws = VariationCandidates(c.m, current.fit);
  d->variation_candidates = static_cast<int>(laws.size());
  if (laws.empty()) return current;
  Options strict = c.opt;
  strict.bic_threshold += 2 * std::log(static_cast<double>(laws.size()));
  const SelectionContext cs{c.m, c.o, strict, c.scorer, c.noise};
  int step = 1;
  for (const Candidate& k : d->candidates) step = std::max(step, k.step + 1);
  std::vector<ModelScore> scores;
  const int best = EvaluateVariations(cs, laws, step, current, &scores, d);
  if (best < 0) return current;
  current = std::move(scores[static_cast<std::size_t>(best)]);
  // "Linear first, quadratic where warranted": its square term on top.
  model::Variation square = laws[static_cast<std::size_t>(best)];
  square.order = 2;
  if (EvaluateVariations(c, {square}, ++step, current, &scores, d) == 0) current = std::move(scores[0]);
  // The catalogue again on top of the law (FillVariations reports the law
  // the final model keeps).
  std::vector<NotIdentifiable> unused;
  std::vector<model::Extension> pool;
  for (model::Extension e : CandidatePool(c.m, &unused))
    if (!current.model.Has(e)) pool.push_back(e);
  current = SelectForward(c, std::move(pool), std::move(current), d);
  for (const Candidate& k : d->candidates) step = std::max(step, k.step + 1);
  return EliminateBackward(c, std::move(current), step, d);
}

// The law the final fit keeps, its coefficient in the condition's units,
// and the candidate that selected it.
void FillVariations(const pipeline::CampaignFit& r, Diagnosis* d) {
  const std::optional<model::Variation>& v = r.model.variation();
  if (!v || !r.model.Has(model::Extension::parameter_variation)) return;
  VariationFound f;
  f.law = *v;
  f.parameter = std::string(model::Spec(v->target).name);
  f.with = std::string(model::ConditionKey(v->with));
  f.form = v->order > 1 ? "quadratic" : "linear";
  const model::VariationCoefficient k = model::CoefficientOf(*v, r.value);
  f.coefficient = k.value;
  f.coefficient_std = k.per_model_unit * r.std[model::Idx(v->order > 1 ? model::P::var_k2 : model::P::var_k1)];
  f.unit = k.unit;
  // The candidate that selected it: the last one of that name.
  const std::string name = model::VariationName(*v);
  for (std::size_t i = 0; i < d->candidates.size(); ++i)
    if (d->candidates[i].extension == name && d->candidates[i].significant) f.candidate = static_cast<int>(i);
  d->variations.push_back(f);
}

// The residual structure fit `r` still shows above the noise.
std::vector<Discrepancy> Unexplained(const SelectionContext& c, const pipeline::CampaignFit& r) {
  std::vector<Discrepancy> out;
  for (const Discrepancy& x : Discrepancies(c.m, r, c.noise, c.opt))
    if (x.structured) out.push_back(x);
  return out;
}

// The drum runs' share of a fit: chi^2 of the fitted runs (fx, fz and, at
// camber, fy, each over its measured noise, fit::RobustNoise, as the ring
// fit weighs them), their mean nrmse, and the held-out runs' mean score
// (HeldOutScore: the Fy of a run at camber 0 is noise, and left out).
struct DrumScore {
  double chi2 = 0;
  int n = 0;
  double nrmse_fit = kNaN, nrmse_holdout = kNaN;
};

bool IsDrum(const fit::ExperimentData& e) { return e.type == model::ExperimentType::drum_cleat && !e.drum_runs.empty(); }

// Adds channel c of drum run e, as the ring fit weighs it (over its
// measured noise; fy not fitted at camber 0), to *sq and *n.
void AddDrumSquares(const fit::ExperimentScore& e, const fit::ChannelScore& c, double* sq, int* n) {
  if (c.channel == "fy" && std::abs(e.camber) <= 1e-3) return;
  const double noise = fit::RobustNoise(c.measured);
  if (!(noise > 0)) return;
  for (double v : c.residual) *sq += (v / noise) * (v / noise), ++*n;
}

DrumScore ScoreDrums(const fit::Measurements& campaign, const pipeline::CampaignFit& r) {
  DrumScore s;
  std::vector<double> fitted, held;
  for (std::size_t i = 0; i < campaign.experiments.size() && i < r.experiments.size(); ++i) {
    const fit::ExperimentScore& e = r.experiments[i];
    if (!IsDrum(campaign.experiments[i]) || e.channels.empty()) continue;
    if (!e.fitted) {
      held.push_back(HeldOutScore(e));
      continue;
    }
    fitted.push_back(e.nrmse);
    for (const fit::ChannelScore& c : e.channels) AddDrumSquares(e, c, &s.chi2, &s.n);
  }
  s.nrmse_fit = Mean(fitted);
  s.nrmse_holdout = Mean(held);
  return s;
}

// Per force channel, the fitted drum runs' rms residual over their noise
// in fit `before` and fit `after`: what a drum artefact explains, in words.
std::string DrumEvidence(const fit::Measurements& campaign, const pipeline::CampaignFit& before,
                         const pipeline::CampaignFit& after) {
  std::string out;
  for (const char* channel : {"fx", "fy", "fz"}) {
    double sq[2] = {0, 0};
    int n[2] = {0, 0};
    for (std::size_t i = 0; i < campaign.experiments.size(); ++i) {
      if (!IsDrum(campaign.experiments[i])) continue;
      const pipeline::CampaignFit* fits[2] = {&before, &after};
      for (int k = 0; k < 2; ++k) {
        const fit::ExperimentScore& e = fits[k]->experiments[i];
        if (!e.fitted) continue;
        for (const fit::ChannelScore& c : e.channels)
          if (c.channel == channel) AddDrumSquares(e, c, &sq[k], &n[k]);
      }
    }
    if (n[0] == 0) continue;
    out += (out.empty() ? "drum runs, " : "; ") + std::string(channel) + ": residual " +
           Significant(std::sqrt(sq[0] / n[0])) + " -> " + Significant(std::sqrt(sq[1] / n[0])) + " times the noise";
  }
  return out;
}

// The campaign the drum stage of the diagnosis fits: its held-out drum
// runs, or, when it marks none, a third of them held out (the held-out
// gain of a drum artefact needs runs the ring fit did not see): the k-th
// drum run where (k + k / 3) % 3 == 2, so that in a campaign ordered by
// camber and then by three speeds each camber gives one run and the
// speeds take turns (every third run alone held out only the 70 km/h
// runs of synth's 18); *words says which.
fit::Measurements WithDrumHoldouts(const fit::Measurements& campaign, std::string* words) {
  fit::Measurements m = campaign;
  std::vector<fit::ExperimentData*> drums;
  bool marked = false;
  for (fit::ExperimentData& e : m.experiments)
    if (IsDrum(e)) drums.push_back(&e), marked = marked || e.holdout;
  if (marked || drums.size() < 3) {
    *words = marked ? "the drum runs' held-out nrmse on the campaign's holdout drum runs" : "";
    return m;
  }
  std::string ids;
  for (std::size_t k = 0; k < drums.size(); ++k) {
    if ((k + k / 3) % 3 != 2) continue;
    drums[k]->holdout = true;
    ids += (ids.empty() ? "" : ", ") + drums[k]->id;
  }
  *words = "the drum runs' held-out nrmse on a third of the drum runs, held out of the ring fit (" + ids + ")";
  return m;
}

// The drum stage on fit r, a fit without drum runs; its model is r's.
void FitDrumStage(const fit::Measurements& campaign, const Options& o, pipeline::CampaignFit& r) {
  pipeline::CampaignOptions fo = o.fit;
  fo.static_fit.threads = o.threads;
  fo.static_fit.progress = o.progress;
  pipeline::Apply(campaign, fit::FitDrumRuns(campaign, pipeline::DrumOptionsOf(fo), r), r);
}

// The rig artefacts only drum runs reveal (rig_resonance, ...).
bool DrumArtefact(const model::ExtensionSpec& spec) {
  if (spec.kind != model::MechanismKind::rig_artefact) return false;
  for (int t = 0; t < model::kNumExperimentTypes; ++t)
    if (spec.revealed_by.Has(static_cast<model::ExperimentType>(t)) !=
        (static_cast<model::ExperimentType>(t) == model::ExperimentType::drum_cleat))
      return false;
  return true;
}

// Whether tyre mechanism e shows in the campaign's fitted drum runs (its
// registry entry names drum_cleat and a run has its condition): the drum
// stage judges it when the selection without drum runs did not keep it.
bool DrumRevealsMechanism(const fit::Measurements& campaign, model::Extension e) {
  const model::ExtensionSpec& spec = model::Spec(e);
  if (spec.kind != model::MechanismKind::tyre_mechanism || !spec.revealed_by.Has(model::ExperimentType::drum_cleat))
    return false;
  for (const fit::ExperimentData& x : campaign.experiments)
    if (IsDrum(x) && !x.holdout && Reveals(spec, x)) return true;
  return false;
}

// The drum runs in the selection: each drum artefact, and each tyre
// mechanism the drum runs reveal that the selection did not keep
// (DrumRevealsMechanism: camber_contact_length on runs at camber, its law
// from the obstacle notch and the ring fit), as a candidate on top of the
// final model's drum fit, judged like the selection's (delta-BIC of the drum runs' chi^2, the cut
// of their held-out nrmse, its parameters identified); a significant one
// is kept (the best first, then the rest judged again on top of it). Each
// refit starts where the selected model's drum fit did (`before`, the
// final fit without its drum runs), not from its ring: a ring fitted
// without a rig's mode can be far from the tyre's (f_xz 6 Hz against 185
// seen), and its timing and contact with it.
void SelectOnDrums(const fit::Measurements& campaign, const Options& o, const pipeline::CampaignFit& before,
                   Diagnosis* d) {
  int step = 1;
  for (const Candidate& k : d->candidates) step = std::max(step, k.step + 1);
  std::vector<model::Extension> pool;
  for (std::size_t k = 0; k < model::kNumExtensions; ++k) {
    const auto e = static_cast<model::Extension>(k);
    if (!d->final.fit.model.Has(e) && (DrumArtefact(model::Spec(e)) || DrumRevealsMechanism(campaign, e)))
      pool.push_back(e);
  }
  for (; !pool.empty(); ++step) {
    const DrumScore current = ScoreDrums(campaign, d->final.fit);
    int best = -1;
    double best_bic = 0;
    std::vector<pipeline::CampaignFit> fits;
    for (model::Extension e : pool) {
      const model::ExtensionSpec& spec = model::Spec(e);
      Say(o, "step " + std::to_string(step) + ": the drum runs refitted with " + std::string(spec.name));
      pipeline::CampaignFit r = before;
      r.model = d->final.fit.model.With(e);  // the selected model and the drum artefacts kept so far
      FitDrumStage(campaign, o, r);
      const DrumScore after = ScoreDrums(campaign, r);
      Candidate cand;
      cand.extension = std::string(spec.name);
      for (model::P p : spec.params) cand.params.push_back(std::string(model::Spec(p).name));
      cand.step = step;
      bool identified = true;
      for (model::P p : spec.params) {
        identified = identified && r.identified[model::Idx(p)];
        cand.delta_k += r.identified[model::Idx(p)] ? 1 : 0;
      }
      cand.nrmse_fit = after.nrmse_fit;
      cand.nrmse_holdout = after.nrmse_holdout;
      cand.holdout_revealing_before = current.nrmse_holdout;
      cand.holdout_revealing_after = after.nrmse_holdout;
      cand.delta_chi2 = after.chi2 - current.chi2;
      cand.delta_bic = cand.delta_chi2 + cand.delta_k * std::log(std::max(1, after.n));
      cand.significant = PassesSelection(o, identified, cand);
      if (!identified) cand.message = "its parameters are not identified by these drum runs";
      if (!std::isfinite(current.nrmse_holdout)) cand.message = "no held-out drum run: the gain cannot be measured";
      Say(o, CandidateLine(cand));
      if (cand.significant && (best < 0 || cand.delta_bic < best_bic))
        best = static_cast<int>(fits.size()), best_bic = cand.delta_bic;
      d->candidates.push_back(std::move(cand));
      fits.push_back(std::move(r));
    }
    if (best < 0) return;
    const model::Extension e = pool[static_cast<std::size_t>(best)];
    const int candidate = static_cast<int>(d->candidates.size() - pool.size()) + best;
    if (model::Spec(e).kind == model::MechanismKind::tyre_mechanism) {
      // A cause the drum runs alone reveal: no longer "not identifiable".
      d->causes.emplace_back(model::Spec(e).name);
      d->cause_candidate.push_back(candidate);
      std::vector<NotIdentifiable>& ni = d->not_identifiable;
      ni.erase(std::remove_if(ni.begin(), ni.end(),
                              [&](const NotIdentifiable& n) { return n.extension == d->causes.back(); }),
               ni.end());
    } else {
      Artefact a;
      a.name = std::string(model::Spec(e).name);
      a.candidate = candidate;
      for (const fit::ExperimentData& x : campaign.experiments)
        if (IsDrum(x) && !x.holdout) a.experiments.push_back(x.id);
      a.evidence = DrumEvidence(campaign, d->final.fit, fits[static_cast<std::size_t>(best)]);
      d->artefacts.push_back(std::move(a));
    }
    d->final.fit = std::move(fits[static_cast<std::size_t>(best)]);
    d->final.model = d->final.fit.model;
    pool.erase(pool.begin() + best);
  }
}

// Fits the rigid ring to the campaign's drum runs under the baseline's
// contact and under the selected model's (the report shows both beside the
// measurement, and the obstacle notch as evidence), then judges the drum
// artefacts and the drum-revealed mechanisms on top of the selected model.
void FitDrums(const fit::Measurements& campaign, const Options& o, Diagnosis* d) {
  const pipeline::CampaignFit before = d->final.fit;
  FitDrumStage(campaign, o, d->baseline.fit);
  if (d->final.fit.model == d->baseline.fit.model)
    d->final.fit = d->baseline.fit;
  else
    FitDrumStage(campaign, o, d->final.fit);
  SelectOnDrums(campaign, o, before, d);
}

// The baseline's parameter groups that fit r identifies nothing of, in
// words ("static contact (R0, c_z0, c_z1, c_y)").
std::vector<std::string> HeldGroups(const pipeline::CampaignFit& r) {
  struct Group {
    model::ParamGroup group;
    const char* words;
  };
  std::vector<std::string> out;
  for (const Group g : {Group{model::ParamGroup::static_contact, "static contact"},
                        Group{model::ParamGroup::contact_patch, "contact patch"},
                        Group{model::ParamGroup::tandem, "tandem"}, Group{model::ParamGroup::relaxation, "relaxation"},
                        Group{model::ParamGroup::ring, "rigid ring"}}) {
    std::string names;
    bool any_identified = false;
    for (std::size_t i = 0; i < model::kNumParams; ++i) {
      const model::ParamSpec& spec = model::kParamSpecs[i];
      if (spec.group != g.group || spec.owner || !model::OfTheTyre(static_cast<model::P>(i))) continue;
      any_identified = any_identified || r.identified[i];
      names += (names.empty() ? "" : ", ") + std::string(spec.name);
    }
    if (!any_identified && !names.empty()) out.push_back(std::string(g.words) + " (" + names + ")");
  }
  return out;
}

}  // namespace

Diagnosis Diagnose(const fit::Measurements& campaign, const Options& o) {
  // Drum cleat runs stay out of the selection: no catalogued extension is
  // fitted from them in this version, and a rigid-ring fit in every
  // candidate refit would cost minutes each. They are fitted after it.
  int drum = 0;
  const fit::Measurements m = WithoutDrumRuns(campaign, &drum);
  const int fitted = FittedExperiments(m, drum, o);
  Options opt = o;
  opt.folds = std::max(2, std::min(o.folds, fitted));

  Diagnosis d;
  const Scorer scorer(m, opt);
  d.validation = ValidationWords(scorer, opt.folds);
  std::vector<std::vector<double>> noise;
  d.baseline = ScoreBaseline(m, o, scorer, &noise);
  d.discrepancies = Discrepancies(m, d.baseline.fit, noise, opt);
  Say(o, "baseline: nrmse " + Significant(d.baseline.nrmse_fit) + ", held-out " +
             Significant(d.baseline.nrmse_holdout));

  const SelectionContext c{m, o, opt, scorer, noise};
  std::vector<model::Extension> pool = CandidatePool(m, &d.not_identifiable);
  // The drum artefacts, and the tyre mechanisms the drum runs reveal, are
  // judged after the selection, on the drum runs (SelectOnDrums): not
  // "not identifiable" (issue 17: camber_contact_length was so called while
  // the same runs' notch measured its growth).
  if (drum && o.drum)
    d.not_identifiable.erase(std::remove_if(d.not_identifiable.begin(), d.not_identifiable.end(),
                                            [&](const NotIdentifiable& n) {
                                              const model::Extension e = *model::ExtensionByName(n.extension);
                                              return DrumArtefact(model::Spec(e)) || DrumRevealsMechanism(campaign, e);
                                            }),
                             d.not_identifiable.end());
  d.final = SelectForward(c, std::move(pool), d.baseline, &d);
  int steps = 0;
  for (const Candidate& k : d.candidates) steps = std::max(steps, k.step);
  d.final = EliminateBackward(c, std::move(d.final), steps + 1, &d);
  if (o.variations) d.final = SelectVariations(c, std::move(d.final), &d);
  FillVariations(d.final.fit, &d);
  d.unexplained = Unexplained(c, d.final.fit);
  d.gain = {d.baseline.nrmse_fit, d.final.nrmse_fit, d.baseline.nrmse_holdout, d.final.nrmse_holdout};

  // The drum runs after the selection: the rigid ring fitted under the
  // baseline's contact and under the selected model's, then the drum
  // artefacts judged on top of it.
  if (drum && o.drum) {
    std::string words;
    const fit::Measurements with_holdouts = WithDrumHoldouts(campaign, &words);
    if (!words.empty()) d.validation += "; " + words;
    FitDrums(with_holdouts, o, &d);
  }
  d.held = HeldGroups(d.final.fit);
  d.held_at = o.fit.static_fit.start && !campaign.base_property_file.empty()
                  ? "the base property file's values (" + campaign.base_property_file + ")"
                  : "the defaults";
  d.fitted_experiments = fitted;
  d.drum_runs = drum;
  d.drum_fitted = drum && o.drum;
  return d;
}

}  // namespace mcswift::diagnosis
