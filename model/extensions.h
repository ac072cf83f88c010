// The extension catalogue of MODEL.md: named, physically motivated switches in
// the forward model. The baseline (MF-Swift 6.0-like) has all switches off;
// the full MC-Swift model has all on. Which extensions are active is data
// (an ExtensionSet), so callers never change when an extension is added.
#pragma once

#include <array>
#include <bitset>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/params.h"

namespace mcswift::model {

// Extension and kNumExtensions are generated from model/mechanisms.def in
// model/params.h.

// What a mechanism is: a property of the tyre, of the rig or measurement,
// or a law found beyond the catalogue (a parameter varying with a condition).
enum class MechanismKind { tyre_mechanism, rig_artefact, parameter_variation };

// What an experiment must vary for a mechanism to show in it.
enum class Condition { camber, load, speed };

// How synth plants a mechanism's size (mechanisms.def).
struct Plant {
  P param;
  double lower, upper;  // the range a random size is drawn from
  double nominal;       // the size when planted by name with its parameters at zero
};

struct ExtensionSpec {
  std::string_view name;
  MechanismKind kind;
  std::string_view mechanism;  // one sentence for reports
  std::vector<P> params;       // parameters that only exist with it on (owner in params.def)
  ExperimentSet revealed_by;   // experiment types that can show it
  Condition condition;         // what those experiments must vary for it to show
  std::vector<Plant> plants;   // how synth plants it
};

const std::array<ExtensionSpec, kNumExtensions>& Catalogue();
const ExtensionSpec& Spec(Extension e);

std::optional<Extension> ExtensionByName(std::string_view name);

// The extension a parameter belongs to; nullopt for parameters of the baseline.
std::optional<Extension> ExtensionOf(P p);

// A property of the tyre (the baseline's or a tyre mechanism's), as opposed
// to one of the rig or the measurement: only these go to a property file.
bool OfTheTyre(P p);

// A law beyond the catalogue (mechanism parameter_variation): parameter
// `target` of the static model times 1 + var_k1 u + var_k2 u^2 (var_k2
// with order 2 only), u the condition's argument at the sample:
// (Fz - x0) / x0 for the load (x0 the campaign's nominal load), |camber| in
// rad for the camber. The diagnosis generates them (one per identified
// parameter and condition the campaign varies); synth plants them.
struct Variation {
  P target = P::c_y;
  Condition with = Condition::load;
  int order = 1;    // 1: linear, 2: with the quadratic term
  double x0 = 0;    // the load's reference (N); unused for the camber
  bool operator==(const Variation& o) const {
    return target == o.target && with == o.with && order == o.order && x0 == o.x0;
  }
};

// The static parameters a variation may act on: the carcass's stiffnesses
// and the contour's semi-axes.
inline constexpr std::array<P, 4> kVariationTargets{P::c_z0, P::c_y, P::b_s, P::c_s};

// "c_y~fz", "b_s~camber^2": the variation's name in diagnosis.json and
// progress lines; the condition as INTERFACES.md spells it (`with`).
std::string VariationName(const Variation& v);
std::string_view ConditionKey(Condition c);  // "fz", "camber", "speed"

// The condition's argument u at a sample of load fz (N) and camber (rad).
template <class T>
T VariationArgument(const Variation& v, const T& fz, double camber) {
  switch (v.with) {
    case Condition::load: return (fz - v.x0) / v.x0;
    case Condition::camber: return T(camber < 0 ? -camber : camber);
    case Condition::speed: break;
  }
  return T(0);
}

// The law's coefficient as INTERFACES.md reports it: the relative change
// of the parameter per unit of the condition (1/N, 1/N^2 for the load; 1/rad,
// 1/rad^2 for the camber), from the model's var_k1 (var_k2 for order 2) in x.
struct VariationCoefficient {
  double value;
  std::string unit;
  double per_model_unit;  // value = per_model_unit * the model's coefficient (for its std)
};
VariationCoefficient CoefficientOf(const Variation& v, const ParamVector& x);

class ExtensionSet;

// x with every planted parameter (mechanisms.def's Plant) of the mechanisms
// in s that is zero set to its nominal size: where a mechanism's other
// parameters can be seen at all (a hysteresis travel has no effect while the
// hysteresis is zero). The fit's probe for which parameters the data
// inform, and synth's nominal planting.
ParamVector WithNominalPlants(const ExtensionSet& s, ParamVector x);

class ExtensionSet {
 public:
  ExtensionSet() = default;
  static ExtensionSet Baseline() { return {}; }
  // Every tyre mechanism: the full MC-Swift model ("mcswift"); rig
  // artefacts are switched on by name.
  static ExtensionSet All();
  // "baseline", "mcswift" or a comma-separated list of catalogue names, in
  // which "mcswift" stands for every tyre mechanism ("mcswift,camber_offset").
  // Throws std::invalid_argument naming the unknown entry, and for
  // parameter_variation (a law needs its parameter and condition: With).
  static ExtensionSet Parse(std::string_view text);

  bool Has(Extension e) const { return bits_[static_cast<std::size_t>(e)]; }
  ExtensionSet With(Extension e) const;
  ExtensionSet Without(Extension e) const;
  // With the law v on (parameter_variation and its descriptor); Without
  // (Extension::parameter_variation) takes it off.
  ExtensionSet With(const Variation& v) const;
  const std::optional<Variation>& variation() const { return variation_; }
  bool Empty() const { return bits_.none(); }
  std::vector<std::string> Names() const;
  std::vector<std::string> Names(MechanismKind kind) const;  // the members of one kind
  bool operator==(const ExtensionSet& o) const { return bits_ == o.bits_ && variation_ == o.variation_; }

 private:
  std::bitset<kNumExtensions> bits_;
  std::optional<Variation> variation_;  // set exactly when parameter_variation is on
};

}  // namespace mcswift::model
