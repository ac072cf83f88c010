#include "model/extensions.h"

#include <stdexcept>

namespace mcswift::model {

// ExtensionSet::Names writes the variation's name in its place.
static_assert(static_cast<std::size_t>(Extension::parameter_variation) + 1 == kNumExtensions,
              "parameter_variation must stay the last entry of mechanisms.def");

namespace {

std::vector<P> OwnedBy(Extension e) {
  std::vector<P> out;
  for (std::size_t i = 0; i < kNumParams; ++i)
    if (kParamSpecs[i].owner == e) out.push_back(static_cast<P>(i));
  return out;
}

}  // namespace

const std::array<ExtensionSpec, kNumExtensions>& Catalogue() {
  static const std::array<ExtensionSpec, kNumExtensions> catalogue{{
#define MCSWIFT_MECHANISM(name, kind, revealed_by, condition, sentence, ...)                     \
  {#name, MechanismKind::kind, sentence, OwnedBy(Extension::name), revealed_by, Condition::condition, \
   {__VA_ARGS__}},
#include "model/mechanisms.def"
#undef MCSWIFT_MECHANISM
  }};
  return catalogue;
}

const ExtensionSpec& Spec(Extension e) { return Catalogue()[static_cast<std::size_t>(e)]; }

std::optional<Extension> ExtensionByName(std::string_view name) {
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (Catalogue()[i].name == name) return static_cast<Extension>(i);
  return std::nullopt;
}

std::optional<Extension> ExtensionOf(P p) { return Spec(p).owner; }

bool OfTheTyre(P p) {
  const std::optional<Extension> e = ExtensionOf(p);
  return !e || Spec(*e).kind == MechanismKind::tyre_mechanism;
}

ParamVector WithNominalPlants(const ExtensionSet& s, ParamVector x) {
  for (std::size_t k = 0; k < kNumExtensions; ++k) {
    if (!s.Has(static_cast<Extension>(k))) continue;
    for (const Plant& plant : Catalogue()[k].plants)
      if (x[Idx(plant.param)] == 0) x[Idx(plant.param)] = plant.nominal;
  }
  return x;
}

ExtensionSet ExtensionSet::All() {
  ExtensionSet s;
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (Catalogue()[i].kind == MechanismKind::tyre_mechanism) s.bits_.set(i);
  return s;
}

ExtensionSet ExtensionSet::With(Extension e) const {
  ExtensionSet s = *this;
  s.bits_.set(static_cast<std::size_t>(e));
  return s;
}

ExtensionSet ExtensionSet::Without(Extension e) const {
  ExtensionSet s = *this;
  s.bits_.reset(static_cast<std::size_t>(e));
  if (e == Extension::parameter_variation) s.variation_.reset();
  return s;
}

ExtensionSet ExtensionSet::With(const Variation& v) const {
  ExtensionSet s = *this;
  s.bits_.set(static_cast<std::size_t>(Extension::parameter_variation));
  s.variation_ = v;
  return s;
}

std::string_view ConditionKey(Condition c) {
  switch (c) {
    case Condition::load: return "fz";
    case Condition::camber: return "camber";
    case Condition::speed: return "speed";
  }
  return "";
}

VariationCoefficient CoefficientOf(const Variation& v, const ParamVector& x) {
  const bool square = v.order > 1;
  const double k = x[Idx(square ? P::var_k2 : P::var_k1)];
  if (v.with == Condition::load) {
    const double per = square ? 1.0 / (v.x0 * v.x0) : 1.0 / v.x0;
    return {k * per, square ? "1/N^2" : "1/N", per};
  }
  return {k, square ? "1/rad^2" : "1/rad", 1.0};
}

std::string VariationName(const Variation& v) {
  return std::string(Spec(v.target).name) + "~" + std::string(ConditionKey(v.with)) + (v.order > 1 ? "^2" : "");
}

ExtensionSet ExtensionSet::Parse(std::string_view text) {
  if (text == "baseline") return Baseline();
  if (text == "mcswift") return All();
  ExtensionSet s;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view item = text.substr(start, end - start);
    const std::optional<Extension> e = ExtensionByName(item);
    if (e == Extension::parameter_variation)
      throw std::invalid_argument("'parameter_variation' needs its parameter and condition: the diagnosis proposes "
                                  "one (diagnosis.json variations), synth plants one with --vary PARAM~CONDITION=K");
    if (e) s.bits_.set(static_cast<std::size_t>(*e));
    else if (item == "mcswift") s.bits_ |= All().bits_;  // e.g. "mcswift,camber_offset"
    else if (item != "baseline") {
      std::string known;
      for (const auto& spec : Catalogue()) known += " " + std::string(spec.name);
      throw std::invalid_argument("unknown model extension '" + std::string(item) +
                                  "' (known: baseline, mcswift," + known + ")");
    }
    start = end + 1;
  }
  return s;
}

std::vector<std::string> ExtensionSet::Names(MechanismKind kind) const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (bits_[i] && Catalogue()[i].kind == kind)
      names.emplace_back(kind == MechanismKind::parameter_variation && variation_ ? VariationName(*variation_)
                                                                                    : std::string(Catalogue()[i].name));
  return names;
}

std::vector<std::string> ExtensionSet::Names() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (bits_[i]) names.emplace_back(Catalogue()[i].name);
  if (variation_) names.back() = VariationName(*variation_);  // parameter_variation is the last entry
  return names;
}

}  // namespace mcswift::model
