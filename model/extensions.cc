#include "model/extensions.h"

#include <stdexcept>

namespace mcswift::model {

const std::array<ExtensionSpec, kNumExtensions>& Catalogue() {
  static const std::array<ExtensionSpec, kNumExtensions> catalogue{{
      {"elliptic_contour",
       "The tyre cross-section is an ellipse (semi-axes b_s, c_s): the contact point "
       "moves across the crown with camber, changing axle height, Mx and rolling radius.",
       {P::b_s, P::c_s},
       {"static_load", "rolling_radius"}},
      {"cambered_carcass",
       "The axial carcass spring rotates with the wheel and the contact point sticks to "
       "the road at standstill: a cambered tyre loaded vertically produces a non-lagging "
       "lateral force set by c_y, and its vertical stiffness falls with camber.",
       {},
       {"static_load", "rolling_radius"}},
      {"camber_contact_length",
       "The contact patch lengthens with camber as the crown's curvature along the "
       "cambered contour is flatter: a(Fz, g) = a(Fz, 0) (1 + q_ag1 |g| + q_ag2 g^2).",
       {P::q_ag1, P::q_ag2},
       {"footprint", "step", "cleat_fixed_axle", "drum_cleat"}},
      {"camber_relaxation",
       "The lateral relaxation length grows with camber (seed table 3.4), which the "
       "load-only MF law cannot follow: sigma_y(Fz, g) = sigma_y(Fz) (1 + p_tyg |g|).",
       {P::p_tyg},
       {"relaxation"}},
  }};
  return catalogue;
}

const ExtensionSpec& Spec(Extension e) { return Catalogue()[static_cast<std::size_t>(e)]; }

std::optional<Extension> ExtensionByName(std::string_view name) {
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (Catalogue()[i].name == name) return static_cast<Extension>(i);
  return std::nullopt;
}

std::optional<Extension> ExtensionOf(P p) {
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    for (P q : Catalogue()[i].params)
      if (q == p) return static_cast<Extension>(i);
  return std::nullopt;
}

ExtensionSet ExtensionSet::All() {
  ExtensionSet s;
  s.bits_.set();
  return s;
}

ExtensionSet ExtensionSet::With(Extension e) const {
  ExtensionSet s = *this;
  s.bits_.set(static_cast<std::size_t>(e));
  return s;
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
    if (e) s.bits_.set(static_cast<std::size_t>(*e));
    else {
      std::string known;
      for (const auto& spec : Catalogue()) known += " " + std::string(spec.name);
      throw std::invalid_argument("unknown model extension '" + std::string(item) +
                                  "' (known: baseline, mcswift," + known + ")");
    }
    start = end + 1;
  }
  return s;
}

std::vector<std::string> ExtensionSet::Names() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kNumExtensions; ++i)
    if (bits_[i]) names.emplace_back(Catalogue()[i].name);
  return names;
}

}  // namespace mcswift::model
