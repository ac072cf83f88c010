// The diagnosis in sentences (diagnosis.json's "findings", the report's
// diagnosis section, `mcswift diagnose`'s output): the words are the
// report's; diagnosis/ only decides.
#pragma once

#include <string>
#include <vector>

#include "diagnosis/diagnosis.h"
#include "model/extensions.h"

namespace mcswift::reports {

// "baseline" or "baseline + a + b".
std::string ModelName(const model::ExtensionSet& s);

// The sentence a tyre engineer reads about a discrepancy.
std::string DiscrepancySentence(const diagnosis::Discrepancy& d);

// The finding on a law beyond the catalogue the diagnosis kept.
std::string VariationSentence(const diagnosis::Diagnosis& d, const diagnosis::VariationFound& v);

// The diagnosis in sentences, in the order the report shows them.
std::vector<std::string> Findings(const diagnosis::Diagnosis& d);

}  // namespace mcswift::reports
