// The parameters and mechanisms of the forward model, generated from the one
// registry (model/params.def, model/mechanisms.def; STYLE.md item 2). The
// enums, the spec tables, the unpacked parameter struct and the switches all
// come from those two lists, so adding a parameter or a mechanism is one line
// there: no hand-written mirror, no ordering assumption.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "model/experiment_type.h"

namespace mcswift::model {

// Every switchable mechanism (mechanisms.def), in declaration order.
enum class Extension : std::size_t {
#define MCSWIFT_MECHANISM(name, ...) name,
#include "model/mechanisms.def"
#undef MCSWIFT_MECHANISM
  kCount
};
inline constexpr std::size_t kNumExtensions = static_cast<std::size_t>(Extension::kCount);

// Index of each parameter in the model's parameter vector (params.def).
enum class P : std::size_t {
#define MCSWIFT_PARAM(name, ...) name,
#include "model/params.def"
#undef MCSWIFT_PARAM
  kCount
};
inline constexpr std::size_t kNumParams = static_cast<std::size_t>(P::kCount);

constexpr std::size_t Idx(P p) { return static_cast<std::size_t>(p); }

// The fit that identifies a parameter; the static fit's parameter block is
// the static_contact group (gathered, in declaration order).
enum class ParamGroup { static_contact, contact_patch, tandem, relaxation, ring };

// How a report shows a parameter: value * factor, unit, digits.
struct Display {
  double factor;
  const char* unit;
  int digits;
};

struct ParamSpec {
  std::string_view name;         // name in code and fit.json (INTERFACES.md)
  std::string_view key;          // property-file key, empty when it has none
  std::string_view section;      // property-file section, e.g. "VERTICAL"
  std::string_view unit;         // SI unit of the value
  double default_value;          // seed values (seed-figures.yaml) or MF-typical
  double lower;                  // bounds used by every fit
  double upper;
  ParamGroup group;              // the fit that identifies it
  std::optional<Extension> owner;  // the mechanism it exists with; none: the baseline's
  ExperimentSet informed_by;     // experiment types whose fits can identify it
  Display display;
  std::string_view description;  // one line, for reports and .tir comments
};

namespace registry_detail {
inline constexpr std::optional<Extension> owner_baseline{};
#define MCSWIFT_MECHANISM(name, ...) inline constexpr std::optional<Extension> owner_##name{Extension::name};
#include "model/mechanisms.def"
#undef MCSWIFT_MECHANISM
}  // namespace registry_detail

inline constexpr std::array<ParamSpec, kNumParams> kParamSpecs{{
#define MCSWIFT_PARAM(name, key, section, unit, def, lo, hi, group, owner, informed_by, factor, dunit, digits, \
                      description)                                                                          \
  {#name, key, section, unit, def, lo, hi, ParamGroup::group, registry_detail::owner_##owner, informed_by,  \
   {factor, dunit, digits}, description},
#include "model/params.def"
#undef MCSWIFT_PARAM
}};

constexpr const ParamSpec& Spec(P p) { return kParamSpecs[Idx(p)]; }

// The parameters of one group, in declaration order.
template <ParamGroup G>
constexpr std::size_t GroupSize() {
  std::size_t n = 0;
  for (const ParamSpec& s : kParamSpecs) n += s.group == G;
  return n;
}
template <ParamGroup G>
constexpr std::array<P, GroupSize<G>()> GroupParams() {
  std::array<P, GroupSize<G>()> out{};
  std::size_t k = 0;
  for (std::size_t i = 0; i < kNumParams; ++i)
    if (kParamSpecs[i].group == G) out[k++] = static_cast<P>(i);
  return out;
}

// The static fit's block (MODEL.md sections 1-4).
inline constexpr auto kStaticParams = GroupParams<ParamGroup::static_contact>();
inline constexpr std::size_t kNumStaticParams = kStaticParams.size();

// Lookup by fit.json name; nullopt when unknown.
std::optional<P> ParamByName(std::string_view name);

using ParamVector = std::array<double, kNumParams>;

// The defaults of every parameter, in vector order.
ParamVector DefaultParams();

}  // namespace mcswift::model
