// index.html: the report a person reads. Self-contained and offline: every
// figure is an SVG drawn by gnuplot and inlined as a data URI, the footprint
// outlines are inlined PNGs, there are no external references. Reads results
// only.
#pragma once

#include <string>
#include <vector>

#include "diagnosis/diagnosis.h"
#include "pipeline/fit_campaign.h"
#include "reports/results.h"

namespace mcswift::reports {

struct ReportImage {
  std::string caption;
  std::string png;  // the PNG file's bytes
};

struct ReportInput {
  RunInfo info;
  const pipeline::CampaignFit* baseline = nullptr;  // dotted line (may be null)
  const pipeline::CampaignFit* model = nullptr;     // the selected/extended model, required
  const diagnosis::Diagnosis* diagnosis = nullptr;  // may be null
  std::vector<ReportImage> footprints;
};

// Throws std::runtime_error when the figures cannot be drawn (no gnuplot).
std::string HtmlReport(const ReportInput& in);

std::string Base64(const std::string& bytes);

}  // namespace mcswift::reports
