// `mcswift tir eval`: what an MF 6.1/6.2 reader computes from a property
// file (data/mf_reader.h), as text: the vertical law with Q_FZ1 derived,
// deflection, loaded and effective radius and contact size at given loads,
// and the rigid ring's stiffnesses from FREQ_*. For files mcswift did not
// write as much as for its own.
#pragma once

#include <string>
#include <vector>

#include "data/tir.h"

namespace mcswift::reports {

// loads: N; empty gives 0.25, 0.5, 1, 1.5 and 2 times FNOMIN. Throws
// std::invalid_argument (naming the file and the key) when the file cannot
// be evaluated at all (no UNLOADED_RADIUS, FNOMIN or VERTICAL_STIFFNESS, or a
// vertical law with no real Q_FZ1). A quantity whose keys are missing is
// shown as n/a with the key named.
std::string TirEvalText(const data::TirFile& tir, std::vector<double> loads);

}  // namespace mcswift::reports
