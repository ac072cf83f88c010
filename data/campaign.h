// The campaign file (INTERFACES.md): one tyre and the experiments run on it.
// Strict: unknown keys, missing required keys, unknown units, wrong dimensions
// and impossible values are InputErrors naming the file, line, key and value.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/channels.h"
#include "model/experiment_type.h"

namespace mcswift::data {

// The enum is the registry's (model/experiment_type.h, header only); this
// reader spells it as the campaign files do.
using model::ExperimentType;
using model::TypeName;

enum class LoadCaseTag { Z, R, C };

struct TireInfo {
  std::string name;
  std::optional<double> unloaded_radius;  // m
  std::optional<double> width;            // m
  std::optional<double> pressure;         // Pa
  double nominal_load = 0.0;              // N
  std::string base_property_file;         // absolute or relative to cwd; empty if none
};

struct Experiment {
  std::string id;
  ExperimentType type{};
  int line = 0;  // line of the entry in the campaign file
  bool holdout = false;
  std::optional<LoadCaseTag> load_case;
  std::map<std::string, double> q;  // quantities in SI: camber, load, height, ...
  std::map<std::string, std::string> text;  // text values: marker.type, marker.corners
  std::string data_file;            // resolved path, empty if the type has none
  std::string image_file;
  ChannelTable channels;            // loaded for types with a data file

  double Get(const std::string& key) const;  // throws std::out_of_range
  double GetOr(const std::string& key, double fallback) const;
};

struct Campaign {
  std::string file;
  std::string dir;
  TireInfo tire;
  std::vector<Experiment> experiments;
};

// Parses the YAML, validates it and reads every channel file.
Campaign LoadCampaign(const std::string& path, const ReadOptions& options);
// The same from text in memory; `path` names it in messages and anchors the
// relative paths of its data files.
Campaign ParseCampaign(const std::string& text, const std::string& path,
                       const ReadOptions& options);

}  // namespace mcswift::data
