// The pipeline's first stage: a loaded campaign (data/) to the typed
// measurements the fits take (fit/measurements.h). The only place that reads
// a campaign's channel tables, analyses its footprint images (footprints/,
// OpenCV) and reads its base property file; fit/ sees none of them.
#pragma once

#include <string>
#include <vector>

#include "data/campaign.h"
#include "data/tir.h"
#include "fit/measurements.h"

namespace mcswift::pipeline {

// A footprint's outline as the report shows it: the analysis's outline image,
// 360 px wide, as PNG bytes, with its caption.
struct FootprintOutline {
  std::string caption;
  std::string png;
};

// Throws data::InputError naming the file, line and key of bad input (a
// footprint image that cannot be analysed, travel that does not increase,
// ...). With `outlines`, every footprint's outline is drawn in its one
// analysis and returned there.
fit::Measurements FromCampaign(const data::Campaign& campaign, std::vector<FootprintOutline>* outlines = nullptr);

// Marks each sample of one static run (in recorded order) with its loop
// branch and its position along it (fit::StaticSample::branch,
// branch_position). Reversals are the turning points of the abscissa, found with a
// dead band of max(5 times its noise, 2 % of its range) so that noise does
// not reverse; the loading direction is the one along which Fz grows.
// Samples before the first reversal is certain stay branch 0 (no
// hysteresis term).
void MarkBranches(std::vector<fit::StaticSample>& samples);

// The slip forces of a property file's Magic Formula into m (FromCampaign
// reads the base property file's; `simulate` the simulated file's).
void UseMagicFormulaOf(const data::TirFile& tir, const std::string& file, fit::Measurements& m);

// Drum cleat runs need slip forces: with a base property file that lacks a
// Magic Formula key the slip model needs, a data::InputError naming the file
// and the keys, unless linear slip stiffnesses were asked for.
void RequireSlipModel(const fit::Measurements& m, bool linear_slip);

}  // namespace mcswift::pipeline
