#include "reports/results.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "data/text.h"
#include "reports/json.h"
#include "model/contact_patch.h"

namespace mcswift::reports {

namespace {

using model::Idx;
using model::kNumParams;
using model::P;

using data::Upper;

}  // namespace

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

TirKey StandardKey(P p) {
  const model::ParamSpec& s = model::Spec(p);
  return {std::string(s.section), std::string(s.key)};
}
TirKey ExtensionKey(P p) { return {"MC_EXTENSIONS", "MC_" + Upper(std::string(model::Spec(p).name))}; }

namespace {

// The effective rolling radius and relaxation keys are renormalised when
// the file's FNOMIN (or Cz) is not the one the fit used.
bool Renormalised(const TirContext& c) {
  return c.model_fz0 > 0 && c.model_cz > 0 && c.fz0 > 0 && c.cz > 0 &&
         (c.model_fz0 != c.fz0 || c.model_cz != c.cz);
}
Normalisation OfModel(const TirContext& c) { return {c.model_fz0, c.model_cz}; }
Normalisation OfFile(const TirContext& c) { return {c.fz0, c.cz}; }

// BREFF, DREFF, FREFF or PTY2 carried from one normalisation to the other
// (either way: the fit's to the file's when writing, back when reading).
double Renormalise(P p, double v, Normalisation from, Normalisation to) {
  switch (p) {
    case P::BREFF: return RenormaliseReff({v, 0, 0}, from, to).breff;
    case P::DREFF: return RenormaliseReff({0, v, 0}, from, to).dreff;
    case P::FREFF: return RenormaliseReff({0, 0, v}, from, to).freff;
    case P::PTY2: return RenormalisePty2(v, from.fz0, to.fz0);
    default: return v;
  }
}

}  // namespace

bool KeyUsable(P p, const TirContext& c) {
  if (model::Spec(p).key.empty()) return false;
  switch (p) {
    case P::c_z0: return c.fz0 > 0 || c.c_z1 == 0;
    case P::c_z1: return c.fz0 > 0 && c.r0 > 0;
    case P::b_s:
    case P::c_s: return c.width > 0;
    case P::q_a1:
    case P::q_a2: return c.cz > 0 && c.r0 > 0;
    case P::q_b1:
    case P::q_b2: return c.cz > 0 && c.r0 > 0 && c.width > 0;
    default: return true;
  }
}

// The laws convert as pairs; each key depends on one parameter only, so the
// partner enters as zero. VERTICAL_STIFFNESS carries c_z0 together with the
// context's c_z1 (the tangent at FNOMIN).
double KeyValue(P p, double v, const TirContext& c) {
  switch (p) {
    case P::c_z0: return VerticalStiffnessFromLaw(v, c.c_z1, c.fz0);
    case P::c_z1: return QFz2FromCz1(v, c.r0, c.fz0);
    case P::b_s:
    case P::c_s: return ContourFraction(v, c.width);
    case P::BREFF:
    case P::DREFF:
    case P::FREFF:
    case P::PTY2: return Renormalised(c) ? Renormalise(p, v, OfModel(c), OfFile(c)) : v;
    case P::q_a1: return QRaKeys({v, 0}, c.r0, c.cz).k2;
    case P::q_a2: return QRaKeys({0, v}, c.r0, c.cz).k1;
    case P::q_b1: return QRbKeys({v, 0}, c.width, c.r0, c.cz).k2;
    case P::q_b2: return QRbKeys({0, v}, c.width, c.r0, c.cz).k1;
    default: return v;
  }
}

double ParamValue(P p, double k, const TirContext& c) {
  switch (p) {
    case P::c_z0: return Cz0FromVerticalStiffness(k, c.c_z1, c.fz0);
    case P::c_z1: return Cz1FromQFz2(k, c.r0, c.fz0);
    case P::b_s:
    case P::c_s: return SemiAxisFromFraction(k, c.width);
    case P::BREFF:
    case P::DREFF:
    case P::FREFF:
    case P::PTY2: return Renormalised(c) ? Renormalise(p, k, OfFile(c), OfModel(c)) : k;
    case P::q_a1: return HalfLengthLaw({0, k}, c.r0, c.cz).q1;
    case P::q_a2: return HalfLengthLaw({k, 0}, c.r0, c.cz).q2;
    case P::q_b1: return HalfWidthLaw({0, k}, c.width, c.r0, c.cz).q1;
    case P::q_b2: return HalfWidthLaw({k, 0}, c.width, c.r0, c.cz).q2;
    default: return k;
  }
}

TirParams ParamsFromTir(const data::TirFile& tir, double model_fz0) {
  TirParams out;
  TirContext c{model::Spec(P::R0).default_value, tir.Si("VERTICAL", "FNOMIN").value_or(0.0),
               tir.Si("DIMENSION", "WIDTH").value_or(0.0)};
  c.cz = tir.Si("VERTICAL", "VERTICAL_STIFFNESS").value_or(0.0);
  const auto read = [&](P p) {
    const std::size_t i = Idx(p);
    const TirKey std_key = StandardKey(p), ext_key = ExtensionKey(p);
    const std::optional<double> k = std_key.key.empty() ? std::nullopt : tir.Si(std_key.section, std_key.key);
    if (k && KeyUsable(p, c)) {
      out.value[i] = ParamValue(p, *k, c);
      out.present[i] = std::isfinite(out.value[i]);
      if (!out.present[i]) out.value[i] = model::Spec(p).default_value;
    } else if (const std::optional<double> raw = tir.Si(ext_key.section, ext_key.key)) {
      out.value[i] = *raw;
      out.present[i] = true;
    }
  };
  // R0 and the radial law first: the other keys are normalised by them.
  read(P::R0);
  if (out.present[Idx(P::R0)]) c.r0 = out.value[Idx(P::R0)];
  read(P::c_z1);
  if (!out.present[Idx(P::c_z1)] && c.cz > 0) out.value[Idx(P::c_z1)] = 0;  // readers take Q_FZ2 = 0
  c.c_z1 = out.value[Idx(P::c_z1)];
  read(P::c_z0);
  const double c_z0 = out.value[Idx(P::c_z0)];
  if (c.cz <= 0 && out.present[Idx(P::c_z0)]) c.cz = VerticalStiffnessFromLaw(c_z0, c.c_z1, c.fz0);
  if (model_fz0 > 0) {
    c.model_fz0 = model_fz0;
    c.model_cz = VerticalStiffnessFromLaw(c_z0, c.c_z1, model_fz0);
  }
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const P p = static_cast<P>(i);
    if (p != P::R0 && p != P::c_z0 && p != P::c_z1) read(p);
  }
  return out;
}

nlohmann::ordered_json ExperimentsJson(const std::vector<fit::ExperimentScore>& experiments) {
  nlohmann::ordered_json ex = nlohmann::ordered_json::array();
  for (const fit::ExperimentScore& e : experiments) {
    nlohmann::ordered_json o{{"id", e.id},         {"type", model::TypeName(e.type)},
                             {"rms", NumOrNull(e.rms)}, {"rms_unit", e.rms_unit},
                             {"nrmse", NumOrNull(e.nrmse)}, {"n", e.n},
                             {"holdout", e.holdout}, {"fitted", e.fitted}};
    if (!e.note.empty()) o["note"] = e.note;
    nlohmann::ordered_json ch = nlohmann::ordered_json::array();
    for (const fit::ChannelScore& c : e.channels)
      ch.push_back({{"channel", c.channel}, {"rms", c.rms}, {"nrmse", NumOrNull(c.nrmse)}, {"n", c.n}});
    o["channels"] = ch;
    if (!e.estimates.empty()) {
      nlohmann::ordered_json es;
      for (const fit::Estimate& s : e.estimates)
        es[s.name] = {{"value", NumOrNull(s.value)}, {"std", NumOrNull(s.std)}, {"unit", s.unit}};
      o["estimates"] = es;
    }
    ex.push_back(o);
  }
  return ex;
}

std::string MisfitWords(const pipeline::Misfit& f) {
  if (f.group.empty()) return "";
  const std::string worst = "the worst residual (" + f.group + ") is " + Fixed(f.ratio, 2) +
                            " times the noise of the measurements";
  if (!f.far) return "fit against noise: " + worst + ".";
  return "MISFIT: " + worst + ": the model misses something in these data, and the stds assume it does not; " +
         "`mcswift diagnose` says what (a tyre mechanism, a rig artefact or a law beyond the catalogue).";
}

std::string FitJson(const pipeline::CampaignFit& r, const RunInfo& info) {
  nlohmann::ordered_json j;
  j["campaign"] = info.campaign_file;
  j["tire"] = info.tire_name;
  j["model"] = r.model.Names();
  j["nominal_load_N"] = info.nominal_load;  // the Fz0 that BREFF/DREFF/FREFF/PTY2 are normalised by
  j["converged"] = r.static_fit.converged;
  j["usable"] = r.static_fit.usable;
  j["message"] = r.static_fit.message;
  j["cost"] = {{"initial", r.static_fit.initial_cost}, {"final", r.static_fit.final_cost}};
  j["iterations"] = r.static_fit.iterations;
  j["residuals"] = r.static_fit.num_residuals;
  j["sigma_scale"] = NumOrNull(r.static_fit.sigma_scale);
  j["residual_autocorrelation"] = NumOrNull(r.static_fit.residual_autocorrelation);
  j["std_inflation"] = NumOrNull(r.static_fit.std_inflation);
  const fit::ChannelScales& w = r.static_fit.scales;
  j["channel_sigma"] = {{"fz_N", w.fz}, {"fy_N", w.fy}, {"mx_Nm", w.mx}, {"re_m", w.re}};
  nlohmann::ordered_json params;
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const model::ParamSpec& s = model::kParamSpecs[i];
    params[std::string(s.name)] = {{"value", r.value[i]},
                                   {"std", NumOrNull(r.std[i])},
                                   {"unit", std::string(s.unit)},
                                   {"key", std::string(s.key)},
                                   {"identified", r.identified[i]},
                                   {"at_bound", r.at_bound[i]},
                                   {"free", r.free[i]}};
  }
  j["parameters"] = params;
  nlohmann::ordered_json pos = nlohmann::ordered_json::array();
  const std::vector<double>& factors = r.static_fit.position_factors;
  const std::vector<double>& positions = r.static_fit.position_values;
  for (std::size_t q = 0; q < factors.size(); ++q)
    pos.push_back({{"position", q < positions.size() ? positions[q] : 0.0}, {"stiffness_factor", factors[q]}});
  j["circumferential_positions"] = pos;
  struct Corr {
    std::string a, b;
    double rho;
  };
  std::vector<Corr> corr;
  for (std::size_t a = 0; a < kNumParams; ++a)
    for (std::size_t b = a + 1; b < kNumParams; ++b)
      if (std::isfinite(r.correlation(a, b)))
        corr.push_back({std::string(model::kParamSpecs[a].name),
                        std::string(model::kParamSpecs[b].name), r.correlation(a, b)});
  std::sort(corr.begin(), corr.end(),
            [](const Corr& x, const Corr& y) { return std::abs(x.rho) > std::abs(y.rho); });
  nlohmann::ordered_json cj = nlohmann::ordered_json::array();
  for (const Corr& c : corr) cj.push_back({{"a", c.a}, {"b", c.b}, {"r", c.rho}});
  j["correlations"] = cj;
  j["experiments"] = ExperimentsJson(r.experiments);
  j["nrmse"] = NumOrNull(r.nrmse);
  j["misfit"] = {{"group", r.misfit.group},
                 {"residual_over_noise", NumOrNull(r.misfit.ratio)},
                 {"far", r.misfit.far},
                 {"message", MisfitWords(r.misfit)}};
  const fit::Repeatability& rep = r.footprint_repeatability;
  if (rep.conditions > 0)
    j["footprint_repeatability"] = {{"conditions", rep.conditions}, {"prints", rep.prints},
                                    {"a_std_m", NumOrNull(rep.a)}, {"b_std_m", NumOrNull(rep.b)}};
  if (r.enveloping.fitted)
    j["enveloping"] = {{"algorithm", r.enveloping.algorithm},   {"evaluations", r.enveloping.evaluations},
                       {"global_seconds", r.enveloping.seconds}, {"at_bound", r.enveloping.at_bound},
                       {"message", r.enveloping.message}};
  if (r.relaxation.runs > 0)
    j["relaxation"] = {{"runs", r.relaxation.runs},
                       {"usable", r.relaxation.usable},
                       {"bic_baseline_law", NumOrNull(r.relaxation.bic_baseline)},
                       {"bic_camber_relaxation_law", NumOrNull(r.relaxation.bic_camber)},
                       {"bic_physical_law", NumOrNull(r.relaxation.bic_physical)},
                       {"physical_law", {{"source", r.relaxation.physical_source},
                                         {"PKY1", NumOrNull(r.relaxation.physical_pky1)},
                                         {"PKY2", NumOrNull(r.relaxation.physical_pky2)}}},
                       {"preferred", r.relaxation.preferred}};
  if (r.relaxation.plank.grid.size > 0) {
    const fit::PlankProfile& pl = r.relaxation.plank;
    nlohmann::ordered_json v = nlohmann::ordered_json::array(), sd = v;
    for (std::size_t q = 0; q < pl.x.size(); ++q) v.push_back(NumOrNull(pl.fy[q])), sd.push_back(NumOrNull(pl.fy_std[q]));
    j["relaxation"]["plank_profile"] = {{"x", pl.x}, {"fy", v}, {"std", sd}, {"unit", {{"x", "m"}, {"fy", "N"}}},
                                        {"coefficients", pl.grid.size}, {"rms", NumOrNull(pl.rms)}, {"rms_std", NumOrNull(pl.rms_std)},
                                        {"stretch", {pl.lo, pl.hi}}, {"runs", pl.runs}};
  }
  if (r.drum_notch.runs > 0)
    j["drum_notch"] = {{"runs", r.drum_notch.runs},
                       {"tandem_length_camber0_m", NumOrNull(r.drum_notch.ls0)},
                       {"fitted", r.drum_notch.fitted},
                       {"q_ag1", NumOrNull(r.drum_notch.q_ag1)},
                       {"q_ag1_std", NumOrNull(r.drum_notch.q_ag1_std)},
                       {"q_ag2", NumOrNull(r.drum_notch.q_ag2)},
                       {"q_ag2_std", NumOrNull(r.drum_notch.q_ag2_std)},
                       {"sets_contact_length", r.drum_notch.sets_contact_length},
                       {"law_fitted_with_ring", r.drum_notch.law_fitted_with_ring}};
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

namespace {

// The normalisations a reader of the written file will see: this fit's R0
// and radial law where it writes them, the base file's where a merge keeps
// them (a base without Q_FZ2 holds a linear law), and the file's FNOMIN and
// WIDTH; beside them the fit's own nominal load and Cz there.
TirContext WrittenContext(const pipeline::CampaignFit& r, const data::TirFile* base, double fz0, double width,
                          double model_fz0) {
  const auto v = [&](P p) { return r.value[Idx(p)]; };
  const TirParams kept = base ? ParamsFromTir(*base) : TirParams{};
  const auto final_value = [&](P p) {
    return !base || r.identified[Idx(p)] || !kept.present[Idx(p)] ? v(p) : kept.value[Idx(p)];
  };
  TirContext c{final_value(P::R0), fz0, width};
  c.c_z1 = base && !r.identified[Idx(P::c_z1)] && !kept.present[Idx(P::c_z1)] &&
                   base->Has("VERTICAL", "VERTICAL_STIFFNESS")
               ? 0.0
               : final_value(P::c_z1);
  c.cz = base && !r.identified[Idx(P::c_z0)] && base->Has("VERTICAL", "VERTICAL_STIFFNESS")
             ? base->Si("VERTICAL", "VERTICAL_STIFFNESS").value_or(0.0)
             : VerticalStiffnessFromLaw(v(P::c_z0), c.c_z1, fz0 > 0 ? fz0 : model_fz0);
  if (model_fz0 > 0) {
    c.model_fz0 = model_fz0;
    c.model_cz = VerticalStiffnessFromLaw(v(P::c_z0), v(P::c_z1), model_fz0);
  }
  return c;
}

// The law of the lateral stiffness with the load: MF 6.x's own
// (LATERAL_STIFFNESS (1 + PCFY1 dfz + PCFY2 dfz^2), dfz = (Fz - FNOMIN) /
// FNOMIN, [P] (A3.10)), so a kept c_y ~ fz law (the diagnosis's, a
// parameter_variation about the campaign's nominal load x0) is written in
// the file's normalisation fz0: with u = (Fz - x0) / x0 = d + e dfz,
// c0 (1 + k1 u + k2 u^2) = c0 C0 (1 + PCFY1 dfz + PCFY2 dfz^2). A fit that
// identified c_y without the law means a constant one: a merged base's
// PCFY1, PCFY2 are set to 0 so a reader computes the fitted tyre.
void WriteLateralStiffnessLaw(const pipeline::CampaignFit& r, bool merge, double fz0, data::TirFile& tir) {
  const std::optional<model::Variation>& law = r.model.variation();
  const bool has_law = law && r.model.Has(model::Extension::parameter_variation) && law->target == P::c_y &&
                       law->with == model::Condition::load && law->x0 > 0 && fz0 > 0;
  if (!has_law) {
    if (merge && r.identified[Idx(P::c_y)])
      for (const char* key : {"PCFY1", "PCFY2"})
        if (tir.Si("STRUCTURAL", key).value_or(0.0) != 0.0)
          tir.SetSi("STRUCTURAL", key, 0.0, "No load dependence of the fitted lateral stiffness");
    return;
  }
  if (merge && !r.identified[Idx(P::var_k1)]) return;
  const double c0 = r.value[Idx(P::c_y)], k1 = r.value[Idx(P::var_k1)];
  const double k2 = law->order > 1 ? r.value[Idx(P::var_k2)] : 0.0;
  const double d = (fz0 - law->x0) / law->x0, e = fz0 / law->x0;
  const double at_fz0 = 1 + k1 * d + k2 * d * d;
  tir.SetSi("STRUCTURAL", "LATERAL_STIFFNESS", c0 * at_fz0, "Lateral stiffness at FNOMIN (mcswift: c_y ~ fz)");
  tir.SetSi("STRUCTURAL", "PCFY1", (k1 * e + 2 * k2 * d * e) / at_fz0,
            "Lateral stiffness: linear dependence on dfz (mcswift diagnose: c_y ~ fz)");
  tir.SetSi("STRUCTURAL", "PCFY2", k2 * e * e / at_fz0, "Lateral stiffness: quadratic dependence on dfz");
}

}  // namespace

std::string TirFile(const pipeline::CampaignFit& r, const RunInfo& info, const std::string& base_path) {
  const auto v = [&](P p) { return r.value[Idx(p)]; };
  const bool contour = r.model.Has(model::Extension::elliptic_contour);
  std::string names;
  for (const std::string& n : r.model.Names()) names += (names.empty() ? "" : ",") + n;
  std::ostringstream prov;
  prov << "! mcswift " MCSWIFT_VERSION ": campaign '" << info.campaign_file << "', tire '"
       << info.tire_name << "', model " << (names.empty() ? "baseline (MF-Swift 6.0-like)" : names)
       << (r.static_fit.converged ? "" : " [FIT DID NOT CONVERGE]") << "; identified:";
  for (std::size_t i = 0; i < kNumParams; ++i)
    if (r.identified[i]) prov << " " << model::kParamSpecs[i].name;

  const bool merge = !base_path.empty();
  data::TirFile tir = merge ? data::TirFile::Read(base_path)
                            : data::TirFile::Parse(
                                  "!:FILE_TYPE:          TIR_FILE\n" + prov.str() +
                                      "\n$---------------------------------------------------------header\n"
                                      "[MDI_HEADER]\nFILE_TYPE                = 'tir'\n"
                                      "FILE_VERSION             = 3.0\nFILE_FORMAT              = 'ASCII'\n"
                                      "$----------------------------------------------------------units\n"
                                      "[UNITS]\nLENGTH                   = 'meter'\n"
                                      "FORCE                    = 'newton'\nANGLE                    = 'radians'\n"
                                      "MASS                     = 'kg'\nTIME                     = 'second'\n"
                                      "$----------------------------------------------------------model\n"
                                      "[MODEL]\nFITTYP                   = 62"
                                      "                       $Magic Formula 6.2 / MF-Swift 6.2\n"
                                      "$-----------------------------------------------------dimensions\n[DIMENSION]\n"
                                      "$-------------------------------------------------------vertical\n[VERTICAL]\n"
                                      "$-----------------------------------------------------structural\n[STRUCTURAL]\n",
                                  "tire.tir");
  // In a merge only what this fit identified replaces the base values;
  // a fresh file carries every value the model uses.
  const auto wanted = [&](P p) { return !merge || r.identified[Idx(p)]; };
  double fz0 = info.nominal_load, width = info.width;
  if (merge) {
    fz0 = tir.Si("VERTICAL", "FNOMIN").value_or(fz0);
    width = tir.Si("DIMENSION", "WIDTH").value_or(width);
  } else {
    tir.SetSi("VERTICAL", "FNOMIN", fz0, "Nominal wheel load");
  }
  const TirContext ctx = WrittenContext(r, merge ? &tir : nullptr, fz0, width, info.nominal_load);
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const P p = static_cast<P>(i);
    const model::ParamSpec& s = model::Spec(p);
    // The rig's properties (artefacts) are not the tyre's: never written.
    if (!wanted(p) || !model::OfTheTyre(p)) continue;
    const std::string section(s.section), key(s.key), what(s.description);
    // A parameter of an extension the model lacks, with no standard key to
    // hold a neutral value, is left out.
    const std::optional<model::Extension> ext = model::ExtensionOf(p);
    if (s.key.empty() && ext && !r.model.Has(*ext)) continue;
    if ((p == P::b_s || p == P::c_s) && !contour) {
      if (!merge) tir.SetSi(section, key, 0.0, "No contour (flat cross-section)");
      continue;
    }
    if (!KeyUsable(p, ctx)) {
      // No standard key, or none that can carry it here (a contour without WIDTH).
      const TirKey k = ExtensionKey(p);
      tir.SetSi(k.section, k.key, v(p), what + " [" + std::string(s.unit) + "]");
      continue;
    }
    tir.SetSi(section, key, KeyValue(p, v(p), ctx), what);
  }
  if (!merge && width > 0) tir.SetSi("DIMENSION", "WIDTH", width, "Nominal section width of the tyre");
  WriteLateralStiffnessLaw(r, merge, fz0, tir);
  // Q_FZ1 is derived from VERTICAL_STIFFNESS by MF 6.1/6.2 readers and never
  // written by mcswift; a base file that carries it (for readers that take
  // it as given) gets the value of the same law.
  if (merge && tir.Has("VERTICAL", "Q_FZ1") && ctx.fz0 > 0 &&
      (r.identified[Idx(P::c_z0)] || r.identified[Idx(P::c_z1)] || r.identified[Idx(P::R0)]))
    tir.SetSi("VERTICAL", "Q_FZ1", QFz1FromCz0(Cz0FromVerticalStiffness(ctx.cz, ctx.c_z1, ctx.fz0), ctx.r0, ctx.fz0));
  if (merge) tir.AppendComment(prov.str());
  return tir.Serialize();
}

std::string Summary(const pipeline::CampaignFit& r, const RunInfo& info) {
  std::ostringstream o;
  std::string names;
  for (const std::string& n : r.model.Names()) names += (names.empty() ? "" : ", ") + n;
  o << "mcswift fit: " << info.tire_name << "\n";
  o << "model: " << (names.empty() ? "baseline (MF-Swift 6.0-like)" : names) << "\n";
  o << "solver: " << (r.static_fit.converged ? "converged" : "NOT converged") << " after "
    << r.static_fit.iterations << " iterations (" << r.static_fit.message << ")\n\n";
  o << "parameter        value          std   unit     status\n";
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const model::ParamSpec& s = model::kParamSpecs[i];
    const Display d = DisplayOf(static_cast<P>(i));
    char line[160];
    std::snprintf(line, sizeof line, "%-10s %11s %12s   %-8s %s\n", std::string(s.name).c_str(),
                  Fixed(r.value[i] * d.factor, d.digits).c_str(),
                  r.identified[i] ? Fixed(r.std[i] * d.factor, d.digits + 1).c_str() : "-",
                  d.unit,
                  r.identified[i] ? "identified"
                  : r.at_bound[i] ? "AT A BOUND of its range: not identified"
                                  : (r.free[i] ? "free, not identifiable" : "held (not identifiable here)"));
    o << line;
  }
  o << "\nexperiment            type            n      rms        nrmse\n";
  for (const fit::ExperimentScore& e : r.experiments) {
    char line[120];
    std::snprintf(line, sizeof line, "%-20s %-15s %4d %10s %-2s %8s ", e.id.c_str(), std::string(model::TypeName(e.type)).c_str(), e.n,
                  e.rms_unit == "m" ? Fixed(e.rms * 1e3, 3).c_str() : Fixed(e.rms, 2).c_str(),
                  e.rms_unit == "m" ? "mm" : e.rms_unit.c_str(), Fixed(e.nrmse, 4).c_str());
    o << line << e.note << "\n";  // the note whole, however long
  }
  o << "\nmean nrmse over fitted experiments: " << Fixed(r.nrmse, 4) << "\n";
  if (!r.misfit.group.empty()) o << MisfitWords(r.misfit) << "\n";
  if (r.identified[Idx(P::q_a2)] && info.nominal_load > 0) {
    const model::TireParams<double> p = model::Unpack(r.value.data());
    const model::Switches sw = model::Switches::From(r.model);
    o << "contact patch at the nominal load (" << Fixed(info.nominal_load, 0) << " N): 2a = "
      << Fixed(2e3 * model::ContactHalfLength(p, sw, info.nominal_load, 0.0), 1) << " mm, 2b = "
      << Fixed(2e3 * model::ContactHalfWidth(p, info.nominal_load), 1) << " mm";
    if (sw.camber_contact_length && r.identified[Idx(P::q_ag1)])
      o << "; 2a at 30 deg camber = "
        << Fixed(2e3 * model::ContactHalfLength(p, sw, info.nominal_load, 30 * 3.14159265358979323846 / 180), 1)
        << " mm";
    o << "\n";
  }
  if (r.enveloping.fitted)
    o << "enveloping: " << r.enveloping.algorithm << " search, " << r.enveloping.evaluations
      << " evaluations, then Ceres" << (r.enveloping.at_bound ? "; A TANDEM PARAMETER IS AT THE EDGE OF THE SEARCH DOMAIN" : "")
      << "\n";
  if (r.relaxation.runs > 0)
    o << "relaxation: " << r.relaxation.usable << " of " << r.relaxation.runs << " runs with an identifiable sigma_y; BIC "
      << Fixed(r.relaxation.bic_baseline, 1) << " (PTY1/PTY2 law) vs " << Fixed(r.relaxation.bic_camber, 1)
      << " (camber_relaxation) vs " << Fixed(r.relaxation.bic_physical, 1) << " (C_Falpha/c_ch, "
      << r.relaxation.physical_source << "): " << (r.relaxation.preferred.empty() ? "no comparison" : r.relaxation.preferred + " preferred")
      << "\n";
  if (r.drum_notch.fitted)
    o << "drum notch: tandem length " << Fixed(1e3 * r.drum_notch.ls0, 1) << " mm at camber 0, growing as 1 + "
      << Fixed(r.drum_notch.q_ag1, 3) << " |g| + " << Fixed(r.drum_notch.q_ag2, 3) << " g^2 (+- "
      << Fixed(r.drum_notch.q_ag1_std, 3) << ", " << Fixed(r.drum_notch.q_ag2_std, 3) << ") from " << r.drum_notch.runs
      << " runs"
      << (!r.drum_notch.sets_contact_length ? ""
          : r.drum_notch.law_fitted_with_ring
              ? " (the start of q_ag1, q_ag2, fitted with the ring: no footprints identify them)"
              : " (q_ag1, q_ag2, held in the ring's fit: no footprints identify them)")
      << "\n";
  const fit::Repeatability& rep = r.footprint_repeatability;
  if (rep.conditions > 0)
    o << "footprint repeatability (" << rep.prints << " prints in " << rep.conditions
      << " repeated conditions): a " << Fixed(rep.a * 1e3, 2) << " mm, b " << Fixed(rep.b * 1e3, 2) << " mm (1 sigma)\n";
  return o.str();
}

std::string SimulatedChannelCsv(const fit::ExperimentScore& e, const fit::ChannelScore& c) {
  std::ostringstream f;
  f.precision(9);
  f << "# mcswift simulate: experiment " << e.id << " (" << model::TypeName(e.type) << "), channel " << c.channel
    << "; SI units\n";
  f << c.abscissa_name << "," << c.channel << "_measured," << c.channel << "_model\n";
  for (std::size_t i = 0; i < c.measured.size(); ++i)
    f << (i < c.abscissa.size() ? c.abscissa[i] : static_cast<double>(i)) << "," << c.measured[i] << ","
      << c.measured[i] + c.residual[i] << "\n";
  return f.str();
}

std::string FootprintJson(const std::vector<FootprintReport>& reports) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const FootprintReport& r : reports) {
    nlohmann::ordered_json o{{"image", r.image}};
    if (!r.print) {
      o["error"] = r.error;
    } else {
      const footprints::PrintMeasures& f = *r.print;
      o["length_mm"] = f.length_m * 1e3;
      o["width_mm"] = f.width_m * 1e3;
      o["a_m"] = f.a_m;
      o["b_m"] = f.b_m;
      o["gross_area_mm2"] = f.gross_area_m2 * 1e6;
      o["net_area_mm2"] = f.net_area_m2 * 1e6;
      o["void_ratio"] = f.void_ratio;
      o["centroid_offset_mm"] = f.centroid_offset_m * 1e3;
      o["heading_deg"] = f.heading_deg;
      o["scale_mm_per_px"] = f.scale_m_per_px * 1e3;
      if (f.reprojection_error_m >= 0) o["reprojection_error_mm"] = f.reprojection_error_m * 1e3;
      if (f.load_n >= 0) o["load_N"] = f.load_n;
    }
    j.push_back(o);
  }
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string FootprintLine(const FootprintReport& r) {
  if (!r.print) return r.image + ": error: " + r.error;
  const footprints::PrintMeasures& f = *r.print;
  char line[400];
  std::snprintf(line, sizeof line,
                "%s: L %.1f mm  W %.1f mm  2a %.1f mm  2b %.1f mm  gross %.0f mm^2  net %.0f mm^2  "
                "void %.2f  offset %.1f mm  heading %.1f deg",
                r.image.c_str(), f.length_m * 1e3, f.width_m * 1e3, 2e3 * f.a_m, 2e3 * f.b_m,
                f.gross_area_m2 * 1e6, f.net_area_m2 * 1e6, f.void_ratio, f.centroid_offset_m * 1e3,
                f.heading_deg);
  std::string s = line;
  if (f.reprojection_error_m >= 0) s += "  reprojection " + Fixed(f.reprojection_error_m * 1e3, 3) + " mm";
  if (f.load_n >= 0) s += "  sum(pA) " + Fixed(f.load_n, 0) + " N";
  return s;
}

}  // namespace mcswift::reports
