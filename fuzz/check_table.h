// The property both channel-file fuzz targets check: every channel has one
// finite value per kept row.
#pragma once

#include <cmath>
#include <cstdlib>

#include "data/channels.h"

inline void CheckTable(const mcswift::data::ChannelTable& t) {
  for (const auto& [name, v] : t.values) {
    if (v.size() != t.rows()) std::abort();
    for (double x : v)
      if (!std::isfinite(x)) std::abort();
  }
}
