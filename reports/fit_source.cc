#include "reports/fit_source.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>

#include "data/tir.h"

namespace mcswift::reports {

namespace {

FitSource FromJson(const nlohmann::json& j) {
  FitSource src;
  pipeline::CampaignFit& r = src.result;
  const bool truth = !j.contains("model") && j.contains("extensions");
  std::string names;
  for (const auto& n : j.at(truth ? "extensions" : "model")) names += (names.empty() ? "" : ",") + n.get<std::string>();
  if (truth && j.contains("artefacts"))
    for (const auto& n : j["artefacts"]) names += (names.empty() ? "" : ",") + n.get<std::string>();
  r.model = names.empty() ? model::ExtensionSet::Baseline() : model::ExtensionSet::Parse(names);
  r.static_fit.converged = j.value("converged", false);
  src.info.campaign_file = j.value("campaign", std::string());
  src.info.tire_name = j.value("tire", std::string());
  src.info.nominal_load = j.value("nominal_load_N", 0.0);
  r.value = model::DefaultParams();
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    const std::string name(model::kParamSpecs[i].name);
    if (!j.at("parameters").contains(name)) continue;
    const auto& p = j["parameters"][name];
    r.value[i] = p.at("value").get<double>();
    r.identified[i] = truth || p.value("identified", false);
  }
  return src;
}

}  // namespace

FitSource ReadFitSource(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot != std::string::npos && path.substr(dot) == ".json") {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot open fit result");
    try {
      return FromJson(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(path + ": not a fit.json: " + e.what());
    }
  }
  const data::TirFile tir = data::TirFile::Read(path);
  const TirParams params = ParamsFromTir(tir);
  FitSource src;
  src.info.nominal_load = tir.Si("VERTICAL", "FNOMIN").value_or(0.0);  // its keys' normalisation
  src.info.campaign_file = path;
  src.result.model = model::ExtensionSet::All();
  src.result.value = params.value;
  src.result.identified = params.present;
  src.result.static_fit.converged = true;
  return src;
}

}  // namespace mcswift::reports
