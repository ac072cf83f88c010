// The order of the fitting stages over one campaign's typed measurements:
// the static fit, the contact-patch laws, the tandem, the relaxation laws and
// the rigid ring on the drum, each on what the stages before it found.
#pragma once

#include "fit/contact_fit.h"
#include "fit/static_fit.h"

namespace mcswift::fit {

// The whole campaign: FitStatic, FitContactLaws, FitEnveloping (on the
// radial law and the contact length the first two found), FitRelaxation,
// FitDrumRuns.
FitResult FitCampaign(const Measurements& m, const FitOptions& o);

// The campaign simulated with the parameters x (`mcswift simulate`): every
// experiment scored against the model, nothing of the tyre fitted (only the
// runs' own nuisances, see FitOptions::hold_tyre). identified is false
// throughout: these values were given, not found.
FitResult SimulateCampaign(const Measurements& m, const model::ParamVector& x, FitOptions o);

}  // namespace mcswift::fit
