// The kinds of rig experiment (INTERFACES.md), as the registry names them:
// which experiments can inform a parameter or reveal a mechanism. Past the
// campaign reader (data/) an experiment's type is this enum, never a string.
#pragma once

#include <cstdint>
#include <string_view>

namespace mcswift::model {

enum class ExperimentType : std::uint8_t {
  static_load, footprint, step, cleat_fixed_axle, relaxation, rolling_radius, drum_cleat
};
inline constexpr int kNumExperimentTypes = 7;

// The name campaign files and result files spell it with (INTERFACES.md).
constexpr std::string_view TypeName(ExperimentType t) {
  switch (t) {
    case ExperimentType::static_load: return "static_load";
    case ExperimentType::footprint: return "footprint";
    case ExperimentType::step: return "step";
    case ExperimentType::cleat_fixed_axle: return "cleat_fixed_axle";
    case ExperimentType::relaxation: return "relaxation";
    case ExperimentType::rolling_radius: return "rolling_radius";
    case ExperimentType::drum_cleat: return "drum_cleat";
  }
  return "?";
}

// A set of experiment types (a bit mask), written in the registry as
// `ex::static_load | ex::rolling_radius`.
class ExperimentSet {
 public:
  constexpr ExperimentSet() = default;
  constexpr explicit ExperimentSet(ExperimentType t) : bits_(static_cast<std::uint32_t>(1u << static_cast<unsigned>(t))) {}
  constexpr bool Has(ExperimentType t) const { return (bits_ & ExperimentSet(t).bits_) != 0; }
  constexpr bool Empty() const { return bits_ == 0; }
  constexpr bool Intersects(ExperimentSet o) const { return (bits_ & o.bits_) != 0; }
  friend constexpr ExperimentSet operator|(ExperimentSet a, ExperimentSet b) {
    ExperimentSet s;
    s.bits_ = a.bits_ | b.bits_;
    return s;
  }

 private:
  std::uint32_t bits_ = 0;
};

namespace ex {
inline constexpr ExperimentSet static_load{ExperimentType::static_load};
inline constexpr ExperimentSet footprint{ExperimentType::footprint};
inline constexpr ExperimentSet step{ExperimentType::step};
inline constexpr ExperimentSet cleat_fixed_axle{ExperimentType::cleat_fixed_axle};
inline constexpr ExperimentSet relaxation{ExperimentType::relaxation};
inline constexpr ExperimentSet rolling_radius{ExperimentType::rolling_radius};
inline constexpr ExperimentSet drum_cleat{ExperimentType::drum_cleat};
}  // namespace ex

}  // namespace mcswift::model
