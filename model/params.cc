#include "model/params.h"

namespace mcswift::model {

std::optional<P> ParamByName(std::string_view name) {
  for (std::size_t i = 0; i < kNumParams; ++i) {
    if (kParamSpecs[i].name == name) return static_cast<P>(i);
  }
  return std::nullopt;
}

ParamVector DefaultParams() {
  ParamVector v{};
  for (std::size_t i = 0; i < kNumParams; ++i) v[i] = kParamSpecs[i].default_value;
  return v;
}

}  // namespace mcswift::model
