// The tandem parameters p_ae, p_be, c_e, p_ls from step and fixed-axle cleat
// runs (MODEL.md section 6), jointly over all runs: a derivative-free global
// search (NLopt) over the search domain with the exact max of the cam model,
// then a local least-squares polish (Ceres) with the smooth max, whose
// covariance gives the standard deviations. The contact length in ls = p_ls
// 2a comes from the contact-patch law at each run's load and camber (from
// footprints when the campaign has them, else the defaults), the radial law
// from the static fit. Since only ls = p_ls 2a enters, the standard
// deviation of p_ls includes the contact length's (from the footprint laws'
// covariance, when identified). docs/enveloping.md says why each choice.
#pragma once

#include "fit/static_fit.h"

namespace mcswift::fit {

// Fits into r (value, std, identified of the four tandem parameters),
// reports the search in r.enveloping and scores every experiment again.
// Campaigns without steps or cleats leave r unchanged.
void FitEnveloping(const Measurements& m, const FitOptions& o, FitResult& r);

}  // namespace mcswift::fit
