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

enum class Extension : std::size_t {
  elliptic_contour,  // elliptical cross-section (b_s, c_s)
  cambered_carcass,  // axial carcass spring rotates with the wheel
  camber_contact_length,  // contact (tandem) length grows with camber (q_ag1, q_ag2)
  camber_relaxation,      // relaxation length grows with camber (p_tyg)
  kCount
};

inline constexpr std::size_t kNumExtensions = static_cast<std::size_t>(Extension::kCount);

struct ExtensionSpec {
  std::string_view name;
  std::string_view mechanism;                 // one sentence for reports
  std::vector<P> params;                      // parameters that only exist with it on
  std::vector<std::string_view> revealed_by;  // experiment types that can show it
};

const std::array<ExtensionSpec, kNumExtensions>& Catalogue();
const ExtensionSpec& Spec(Extension e);

std::optional<Extension> ExtensionByName(std::string_view name);

// The extension a parameter belongs to; nullopt for parameters of the baseline.
std::optional<Extension> ExtensionOf(P p);

class ExtensionSet {
 public:
  ExtensionSet() = default;
  static ExtensionSet Baseline() { return {}; }
  static ExtensionSet All();
  // "baseline", "mcswift" or a comma-separated list of catalogue names.
  // Throws std::invalid_argument naming the unknown entry.
  static ExtensionSet Parse(std::string_view text);

  bool Has(Extension e) const { return bits_[static_cast<std::size_t>(e)]; }
  ExtensionSet With(Extension e) const;
  bool Empty() const { return bits_.none(); }
  std::vector<std::string> Names() const;
  bool operator==(const ExtensionSet& o) const { return bits_ == o.bits_; }

 private:
  std::bitset<kNumExtensions> bits_;
};

}  // namespace mcswift::model
