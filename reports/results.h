// Result files of a fit (INTERFACES.md): fit.json, a first MF-Swift 6.2 style
// tire.tir ([DIMENSION], [VERTICAL], [STRUCTURAL] keys), and the readable
// summary printed on stdout. Reads results only.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/tir.h"
#include "data/units.h"
#include "footprints/measures.h"
#include "pipeline/fit_campaign.h"
#include "reports/conversions.h"

namespace mcswift::reports {

struct RunInfo {
  std::string campaign_file;
  std::string tire_name;
  double nominal_load = 0;  // N
  double width = 0;         // m, 0 if unknown
};

std::string FitJson(const pipeline::CampaignFit& r, const RunInfo& info);
// A fresh property file, or, with base_path, the base file with the
// identified values replaced in place and everything else byte for byte.
std::string TirFile(const pipeline::CampaignFit& r, const RunInfo& info,
                    const std::string& base_path = "");
std::string Summary(const pipeline::CampaignFit& r, const RunInfo& info);

// The misfit in one sentence (empty when no channel has a known noise); a
// far one points to `mcswift diagnose`.
std::string MisfitWords(const pipeline::Misfit& f);
// `mcswift simulate`: one channel of an experiment as CSV (abscissa,
// measured, model; SI).
std::string SimulatedChannelCsv(const fit::ExperimentScore& e, const fit::ChannelScore& c);

// `mcswift footprint`: one analysed image, or the reason it gave none.
struct FootprintReport {
  std::string image;
  std::optional<footprints::PrintMeasures> print;
  std::string error;
};
// The JSON of INTERFACES.md (one object per image, lengths in mm, "error"
// instead of the numbers for an image that failed).
std::string FootprintJson(const std::vector<FootprintReport>& reports);
// One line per image for stdout.
std::string FootprintLine(const FootprintReport& report);

using data::ShortestNumber;

// "n/a" for a value that is not finite, else printf %.*f.
std::string Fixed(double v, int digits);
// How a parameter is shown to an engineer: scale from SI, unit, digits
// (the registry's, model/params.def).
using model::Display;
inline Display DisplayOf(model::P p) { return model::Spec(p).display; }

// What a property-file value needs besides its own parameter: the file's
// normalisations as a reader of the file sees them, and the fit's own.
struct TirContext {
  double r0 = 0, fz0 = 0, width = 0;  // the file's UNLOADED_RADIUS, FNOMIN, WIDTH (m, N, m)
  double c_z1 = 0;                    // N/m^2, the radial law's quadratic term the file holds
  double cz = 0;                      // N/m, the file's VERTICAL_STIFFNESS (Q_RA/Q_RB laws, Q_FZ1)
  // The nominal load the fit normalised BREFF/DREFF/FREFF/PTY2 by (the
  // campaign's), and the fit's Cz there; 0 when they are the file's own.
  double model_fz0 = 0, model_cz = 0;
};
// Where a parameter lives in a property file: its standard key, or, for a
// parameter without one (or whose conversion the context does not allow),
// MC_<NAME> in [MC_EXTENSIONS] with the value in SI.
struct TirKey {
  std::string section, key;
};
TirKey StandardKey(model::P p);  // empty key when it has none
TirKey ExtensionKey(model::P p);
// The one binding between a parameter and its key (section and key from
// model::kParamSpecs): the value written under the key, and back. KeyUsable
// says whether the context allows the conversion (Q_FZ2 needs FNOMIN > 0,
// MC_CONTOUR_A/B need WIDTH > 0).
bool KeyUsable(model::P p, const TirContext& c);
double KeyValue(model::P p, double param_value, const TirContext& c);
double ParamValue(model::P p, double key_value, const TirContext& c);

// Reads the keys of a property file back into parameters: present[i] says
// which parameters the file carries. R0 and the radial law come first (the
// other keys convert with them); a file with VERTICAL_STIFFNESS but no Q_FZ2
// holds a linear law (c_z1 = 0), as its readers take it. model_fz0 is the
// nominal load the parameters are to be normalised by (0: the file's FNOMIN).
struct TirParams {
  model::ParamVector value = model::DefaultParams();
  std::array<bool, model::kNumParams> present{};
};
TirParams ParamsFromTir(const data::TirFile& tir, double model_fz0 = 0);

}  // namespace mcswift::reports
