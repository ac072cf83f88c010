// What `mcswift tir merge` writes into a base property file, read back from
// a result: a fit.json, synth's truth.json (every parameter is the truth,
// so every one is written) or a property file (its values for the keys
// mcswift fits). Reads results only.
#pragma once

#include <string>

#include "pipeline/fit_campaign.h"
#include "reports/results.h"

namespace mcswift::reports {

struct FitSource {
  pipeline::CampaignFit result;  // model, values, which were identified, converged
  RunInfo info;           // campaign, tyre and the nominal load the keys are normalised by
};

// Throws std::invalid_argument naming the file: not readable, not a fit.json
// (with the JSON error), or a property-file error (data::InputError).
FitSource ReadFitSource(const std::string& path);

}  // namespace mcswift::reports
