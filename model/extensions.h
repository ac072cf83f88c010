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
  // Throws std::invalid_argument naming the unknown entry.
  static ExtensionSet Parse(std::string_view text);

  bool Has(Extension e) const { return bits_[static_cast<std::size_t>(e)]; }
  ExtensionSet With(Extension e) const;
  ExtensionSet Without(Extension e) const;
  bool Empty() const { return bits_.none(); }
  std::vector<std::string> Names() const;
  std::vector<std::string> Names(MechanismKind kind) const;  // the members of one kind
  bool operator==(const ExtensionSet& o) const { return bits_ == o.bits_; }

 private:
  std::bitset<kNumExtensions> bits_;
};

}  // namespace mcswift::model
