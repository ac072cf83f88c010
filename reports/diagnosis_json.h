// diagnosis.json (INTERFACES.md): the baseline's scores, the discrepancies,
// every candidate (failed ones included), the causes, what stays unexplained,
// what the campaign cannot reveal, the gain, and the findings in words.
#pragma once

#include <string>

#include "diagnosis/diagnosis.h"

namespace mcswift::reports {

std::string DiagnosisJson(const diagnosis::Diagnosis& d);

}  // namespace mcswift::reports
