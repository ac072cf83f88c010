// JSON pieces shared by the result writers (fit.json, diagnosis.json):
// numbers that are not finite become null, and the per-experiment scores.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>

#include "fit/static_fit.h"

namespace mcswift::reports {

inline nlohmann::ordered_json NumOrNull(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::ordered_json ExperimentsJson(const std::vector<fit::ExperimentScore>& experiments);

}  // namespace mcswift::reports
