#include "reports/diagnosis_json.h"

#include "reports/findings.h"
#include "reports/json.h"

namespace mcswift::reports {

namespace {

nlohmann::ordered_json DiscrepanciesJson(const std::vector<diagnosis::Discrepancy>& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const diagnosis::Discrepancy& d : v) {
    nlohmann::ordered_json trend = nullptr;
    if (!d.trend.variable.empty())
      trend = {{"variable", d.trend.variable}, {"slope", NumOrNull(d.trend.slope)}, {"p", NumOrNull(d.trend.p)}};
    a.push_back({{"experiment", d.experiment},
                 {"channel", d.channel},
                 {"nrmse", NumOrNull(d.nrmse)},
                 {"noise_nrmse", NumOrNull(d.noise_nrmse)},
                 {"bias", NumOrNull(d.bias)},
                 {"experiments", d.experiments},
                 {"trend", trend},
                 {"sentence", DiscrepancySentence(d)}});
  }
  return a;
}

nlohmann::ordered_json ModelJson(const diagnosis::ModelScore& s) {
  return {{"model", s.model.Names()},
          {"experiments", ExperimentsJson(s.fit.experiments)},
          {"nrmse", NumOrNull(s.nrmse_fit)},
          {"nrmse_holdout", NumOrNull(s.nrmse_holdout)},
          {"chi2", NumOrNull(s.chi2)},
          {"n", s.n},
          {"k", s.k},
          {"bic", NumOrNull(s.bic)}};
}

nlohmann::ordered_json CandidatesJson(const std::vector<diagnosis::Candidate>& list) {
  nlohmann::ordered_json cands = nlohmann::ordered_json::array();
  for (const diagnosis::Candidate& c : list) {
    nlohmann::ordered_json o{{"extension", c.extension},
                             {"params", c.params},
                             {"step", c.step},
                             {"nrmse_fit", NumOrNull(c.nrmse_fit)},
                             {"nrmse_holdout", NumOrNull(c.nrmse_holdout)},
                             {"holdout_revealing_before", NumOrNull(c.holdout_revealing_before)},
                             {"holdout_revealing_after", NumOrNull(c.holdout_revealing_after)},
                             {"delta_chi2", NumOrNull(c.delta_chi2)},
                             {"delta_k", c.delta_k},
                             {"delta_bic", NumOrNull(c.delta_bic)},
                             {"significant", c.significant},
                             {"failed", c.failed}};
    if (!c.channel_best.empty())
      o["channels"] = {{"best", {{"channel", c.channel_best},
                                 {"before", NumOrNull(c.channel_best_before)},
                                 {"after", NumOrNull(c.channel_best_after)}}},
                       {"worst", {{"channel", c.channel_worst},
                                  {"before", NumOrNull(c.channel_worst_before)},
                                  {"after", NumOrNull(c.channel_worst_after)}}}};
    if (!c.message.empty()) o["message"] = c.message;
    cands.push_back(o);
  }
  return cands;
}

}  // namespace

std::string DiagnosisJson(const diagnosis::Diagnosis& d) {
  nlohmann::ordered_json j;
  j["baseline"] = ModelJson(d.baseline);
  j["discrepancies"] = DiscrepanciesJson(d.discrepancies);
  j["candidates"] = CandidatesJson(d.candidates);
  j["causes"] = d.causes;
  nlohmann::ordered_json art = nlohmann::ordered_json::array();
  for (const diagnosis::Artefact& a : d.artefacts) {
    const diagnosis::Candidate& c = d.candidates[static_cast<std::size_t>(a.candidate)];
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (model::P p : model::Spec(*model::ExtensionByName(a.name)).params) {
      const std::size_t k = model::Idx(p);
      params[std::string(model::Spec(p).name)] = {{"value", NumOrNull(d.final.fit.value[k])},
                                                  {"std", NumOrNull(d.final.fit.std[k])},
                                                  {"unit", std::string(model::Spec(p).unit)}};
    }
    art.push_back({{"name", a.name},
                   {"experiments", a.experiments},
                   {"parameters", params},
                   {"evidence", a.evidence},
                   {"gain",
                    {{"holdout_revealing_before", NumOrNull(c.holdout_revealing_before)},
                     {"holdout_revealing_after", NumOrNull(c.holdout_revealing_after)},
                     {"delta_bic", NumOrNull(c.delta_bic)}}}});
  }
  j["artefacts"] = art;
  nlohmann::ordered_json var = nlohmann::ordered_json::array();
  for (const diagnosis::VariationFound& v : d.variations) {
    nlohmann::ordered_json gain = nlohmann::ordered_json::object();
    if (v.candidate >= 0) {
      const diagnosis::Candidate& c = d.candidates[static_cast<std::size_t>(v.candidate)];
      gain = {{"holdout_before", NumOrNull(c.holdout_revealing_before)},
              {"holdout_after", NumOrNull(c.holdout_revealing_after)},
              {"delta_bic", NumOrNull(c.delta_bic)}};
    }
    var.push_back({{"parameter", v.parameter},
                   {"with", v.with},
                   {"form", v.form},
                   {"coefficient", {{"value", NumOrNull(v.coefficient)}, {"std", NumOrNull(v.coefficient_std)},
                                    {"unit", v.unit}}},
                   {"gain", gain},
                   {"sentence", VariationSentence(d, v)}});
  }
  j["variations"] = var;
  j["variations_tested"] = d.variation_candidates;
  j["dropped"] = CandidatesJson(d.dropped);
  j["unexplained"] = DiscrepanciesJson(d.unexplained);
  nlohmann::ordered_json ni = nlohmann::ordered_json::array();
  for (const diagnosis::NotIdentifiable& n : d.not_identifiable) ni.push_back({{"extension", n.extension}, {"reason", n.reason}});
  j["not_identifiable"] = ni;
  j["gain"] = {{"nrmse_before", NumOrNull(d.gain.nrmse_before)},
               {"nrmse_after", NumOrNull(d.gain.nrmse_after)},
               {"holdout_before", NumOrNull(d.gain.holdout_before)},
               {"holdout_after", NumOrNull(d.gain.holdout_after)}};
  j["validation"] = d.validation;
  j["held"] = {{"at", d.held_at}, {"groups", d.held}};
  j["final"] = ModelJson(d.final);
  j["findings"] = Findings(d);
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace mcswift::reports
