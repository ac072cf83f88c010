#include "data/campaign.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include "data/error.h"
#include "data/text.h"
#include "data/tydex.h"
#include "data/units.h"

namespace mcswift::data {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

enum class Kind { quantity, text, path, load_case, dpi };

struct KeySpec {
  std::string_view key;
  Kind kind;
  Dimension dim;
  bool required;
  double lo, hi;  // SI range for quantities (inclusive)
};

constexpr double kMaxCamber = kPi / 2.0;

// Keys each experiment type accepts beyond `id`, `type` and `holdout`.
// A nested map (cleat: {height, length}) is flattened as "cleat.height".
const std::vector<KeySpec>& SchemaFor(ExperimentType t) {
  using D = Dimension;
  static const std::vector<KeySpec> static_load{
      {"load_case", Kind::load_case, D::dimensionless, true, 0, 0},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"hub_rotation_height", Kind::quantity, D::length, false, -5.0, 5.0},
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  static const std::vector<KeySpec> footprint{
      {"image", Kind::path, D::dimensionless, true, 0, 0},
      {"load", Kind::quantity, D::force, true, 1e-9, 1e6},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"load_case", Kind::load_case, D::dimensionless, false, 0, 0},
      {"scale", Kind::quantity, D::image_scale, false, 1e-9, 1.0},
      {"dpi", Kind::dpi, D::dimensionless, false, 1.0, 1e5},
      {"marker.type", Kind::text, D::dimensionless, false, 0, 0},
      {"marker.size", Kind::quantity, D::length, false, 1e-6, 10.0},
      {"marker.corners", Kind::text, D::dimensionless, false, 0, 0},
      {"heading", Kind::quantity, D::angle, false, -kMaxCamber, kMaxCamber},
      {"pitch", Kind::quantity, D::length, false, 1e-6, 0.1},
      {"pressure_scale", Kind::quantity, D::pressure, false, 1e-9, 1e9},
      {"edge_fraction", Kind::quantity, D::dimensionless, false, 0.01, 1.0}};
  static const std::vector<KeySpec> step{
      {"height", Kind::quantity, D::length, true, 0.0, 1.0},
      {"load", Kind::quantity, D::force, true, 1e-9, 1e6},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"speed", Kind::quantity, D::speed, false, 0.0, 200.0},
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  static const std::vector<KeySpec> cleat{
      {"height", Kind::quantity, D::length, true, 0.0, 1.0},
      {"length", Kind::quantity, D::length, true, 0.0, 10.0},
      {"load", Kind::quantity, D::force, true, 1e-9, 1e6},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"speed", Kind::quantity, D::speed, false, 0.0, 200.0},
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  static const std::vector<KeySpec> relaxation{
      {"load", Kind::quantity, D::force, true, 1e-9, 1e6},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"speed", Kind::quantity, D::speed, false, 0.0, 200.0},
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  static const std::vector<KeySpec> rolling{
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  static const std::vector<KeySpec> drum{
      {"load", Kind::quantity, D::force, true, 1e-9, 1e6},
      {"camber", Kind::quantity, D::angle, true, -kMaxCamber, kMaxCamber},
      {"speed", Kind::quantity, D::speed, true, 0.0, 200.0},
      {"drum_radius", Kind::quantity, D::length, true, 1e-3, 100.0},
      {"cleat.height", Kind::quantity, D::length, true, 0.0, 1.0},
      {"cleat.length", Kind::quantity, D::length, true, 0.0, 10.0},
      {"data", Kind::path, D::dimensionless, true, 0, 0}};
  switch (t) {
    case ExperimentType::static_load: return static_load;
    case ExperimentType::footprint: return footprint;
    case ExperimentType::step: return step;
    case ExperimentType::cleat_fixed_axle: return cleat;
    case ExperimentType::relaxation: return relaxation;
    case ExperimentType::rolling_radius: return rolling;
    case ExperimentType::drum_cleat: return drum;
  }
  return rolling;
}

constexpr std::array<ExperimentType, 7> kTypes{
    ExperimentType::static_load,      ExperimentType::footprint,  ExperimentType::step,
    ExperimentType::cleat_fixed_axle, ExperimentType::relaxation, ExperimentType::rolling_radius,
    ExperimentType::drum_cleat};

// Channels each type requires (INTERFACES.md). "a|b" means one of them.
std::vector<std::string_view> RequiredChannels(ExperimentType t) {
  switch (t) {
    case ExperimentType::static_load: return {"fz", "fy", "axle_height|deflection"};
    case ExperimentType::step:
    case ExperimentType::cleat_fixed_axle: return {"x", "axle_height", "fz"};
    case ExperimentType::relaxation: return {"x", "fy"};
    case ExperimentType::rolling_radius: return {"fz", "camber", "re"};
    case ExperimentType::drum_cleat: return {"t", "fx", "fy", "fz"};
    case ExperimentType::footprint: return {};
  }
  return {};
}

int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// A footprint needs exactly one source of scale: `scale` or `dpi` for a scan,
// a checkerboard `marker` (type, square size, inner corners COLSxROWS) for a
// photograph, `pitch` for a pressure map (an image or a .csv grid).
void CheckFootprintScale(const std::string& file, const YAML::Node& node, Experiment& ex) {
  const bool scale = ex.q.count("scale") != 0, pitch = ex.q.count("pitch") != 0;
  const bool marker = ex.text.count("marker.type") || ex.q.count("marker.size") || ex.text.count("marker.corners");
  const int sources = int(scale) + int(pitch) + int(marker) + int(node["scale"] && node["dpi"]);
  const std::string where = " (experiment '" + ex.id + "')";
  if (sources == 0)
    Fail(file, ex.line, "scale", "", "a footprint needs scale, dpi, marker or pitch" + where);
  if (sources > 1)
    Fail(file, ex.line, "scale", "", "give one of scale/dpi, marker or pitch" + where);
  const std::string ext = ex.image_file.size() >= 4 ? ex.image_file.substr(ex.image_file.size() - 4) : "";
  if ((ext == ".csv" || ext == ".CSV") && !pitch)
    Fail(file, Line(node["image"]), "image", ex.image_file, "a pressure grid (.csv) needs the sensel pitch" + where);
  if ((ex.q.count("pressure_scale") || ex.q.count("edge_fraction")) && !pitch)
    Fail(file, ex.line, ex.q.count("pressure_scale") ? "pressure_scale" : "edge_fraction", "",
         "only pressure maps (with pitch) take it" + where);
  if (!marker) return;
  const YAML::Node m = node["marker"];
  const int line = Line(m);
  const std::string type = ex.text.count("marker.type") ? ex.text.at("marker.type") : "";
  if (type != "checkerboard")
    Fail(file, line, "marker.type", type,
         "only a checkerboard marker is supported (marker: {type: checkerboard, size: 10 mm, corners: 9x6})");
  if (!ex.q.count("marker.size")) Fail(file, line, "marker.size", "", "the square size of the checkerboard is missing");
  const std::string corners = ex.text.count("marker.corners") ? ex.text.at("marker.corners") : "";
  int cols = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(corners.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X') ||
      cols < 2 || rows < 2 || cols > 100 || rows > 100)
    Fail(file, line, "marker.corners", corners, "expected the inner corners as COLSxROWS, e.g. 9x6");
  ex.q["marker.cols"] = cols;
  ex.q["marker.rows"] = rows;
}

std::string Scalar(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) Fail(file, Line(n), key, "", "expected a single value");
  // YAML is Unicode text, but yaml-cpp passes any bytes through; a name or
  // id goes into fit.json, which must be UTF-8.
  if (!ValidUtf8(n.Scalar())) Fail(file, Line(n), key, n.Scalar(), "not valid UTF-8 text");
  return n.Scalar();
}

double Quantity(const std::string& file, const YAML::Node& n, const std::string& key,
                Dimension dim, double lo, double hi) {
  const std::string text = Scalar(file, n, key);
  double v = 0;
  try {
    v = ParseQuantity(text, dim);
  } catch (const std::invalid_argument& e) {
    Fail(file, Line(n), key, text, e.what());
  }
  if (v < lo || v > hi) Fail(file, Line(n), key, text, "value out of the physical range");
  return v;
}

// Flattens one level of nested maps into "parent.child" entries.
std::vector<std::pair<std::string, YAML::Node>> Flatten(const YAML::Node& map) {
  std::vector<std::pair<std::string, YAML::Node>> out;
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      for (const auto& sub : kv.second)
        out.emplace_back(k + "." + sub.first.as<std::string>(), sub.second);
    } else {
      out.emplace_back(k, kv.second);
    }
  }
  return out;
}

std::string Resolve(const std::string& dir, const std::string& rel) {
  fs::path p(rel);
  if (p.is_absolute()) return p.string();
  return (fs::path(dir) / p).lexically_normal().string();
}

// The campaign's path `value` (of `key`, at file:line), resolved against the
// campaign's folder `dir`: it must exist and, unless the options allow
// otherwise, lead inside `dir` once every symbolic link is followed.
std::string ResolveInside(const std::string& file, int line, const std::string& key,
                          const std::string& value, const std::string& dir,
                          const ReadOptions& options) {
  const std::string p = Resolve(dir, value);
  std::error_code ec;
  if (!fs::exists(p, ec)) Fail(file, line, key, value, "file not found");
  if (options.allow_outside_paths) return p;
  const fs::path root = fs::weakly_canonical(dir.empty() ? fs::path(".") : fs::path(dir), ec);
  const fs::path target = ec ? fs::path() : fs::weakly_canonical(p, ec);
  const fs::path rel = ec ? fs::path() : target.lexically_relative(root);
  if (ec || rel.empty() || *rel.begin() == "..")
    Fail(file, line, key, value,
         "leads outside the campaign's folder '" + (dir.empty() ? std::string(".") : dir) + "'" +
             (fs::path(p) != target ? " (to " + target.string() + ")" : std::string()) +
             "; mcswift reads only files inside it unless --allow-outside-paths is given");
  return p;
}

void ParseTire(const std::string& file, const YAML::Node& node, const std::string& dir,
               const ReadOptions& options, TireInfo& tire) {
  if (!node.IsMap()) Fail(file, Line(node), "tire", "", "expected a map");
  bool have_load = false;
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (k == "name") {
      tire.name = Scalar(file, v, "tire.name");
    } else if (k == "unloaded_radius") {
      tire.unloaded_radius = Quantity(file, v, "tire.unloaded_radius", Dimension::length, 0.05, 2.0);
    } else if (k == "width") {
      tire.width = Quantity(file, v, "tire.width", Dimension::length, 0.01, 2.0);
    } else if (k == "pressure") {
      tire.pressure = Quantity(file, v, "tire.pressure", Dimension::pressure, 0.0, 1e7);
    } else if (k == "nominal_load") {
      tire.nominal_load = Quantity(file, v, "tire.nominal_load", Dimension::force, 1.0, 1e6);
      have_load = true;
    } else if (k == "base_property_file") {
      tire.base_property_file = ResolveInside(file, Line(v), "tire.base_property_file",
                                              Scalar(file, v, "tire.base_property_file"), dir, options);
    } else {
      Fail(file, Line(kv.first), "tire." + k, "", "unknown key");
    }
  }
  if (tire.name.empty()) Fail(file, Line(node), "tire.name", "", "required key missing");
  if (!have_load) Fail(file, Line(node), "tire.nominal_load", "", "required key missing");
}

Experiment ParseExperiment(const std::string& file, const YAML::Node& node,
                           const std::string& dir, const ReadOptions& options) {
  Experiment ex;
  ex.line = Line(node);
  if (!node.IsMap()) Fail(file, ex.line, "experiments", "", "each experiment must be a map");
  if (!node["id"]) Fail(file, ex.line, "id", "", "required key missing");
  ex.id = Scalar(file, node["id"], "id");
  if (!node["type"]) Fail(file, ex.line, "type", "", "required key missing in experiment '" + ex.id + "'");
  const std::string type = Scalar(file, node["type"], "type");
  bool known = false;
  for (ExperimentType t : kTypes)
    if (TypeName(t) == type) ex.type = t, known = true;
  if (!known)
    Fail(file, Line(node["type"]), "type", type,
         "unknown experiment type (static_load, footprint, step, cleat_fixed_axle, "
         "relaxation, rolling_radius, drum_cleat)");

  const std::vector<KeySpec>& schema = SchemaFor(ex.type);
  std::set<std::string> seen;
  for (const auto& [key, value] : Flatten(node)) {
    if (key == "id" || key == "type") continue;
    if (key == "holdout") {
      const std::string t = Scalar(file, value, key);
      if (t != "true" && t != "false") Fail(file, Line(value), key, t, "expected true or false");
      ex.holdout = t == "true";
      continue;
    }
    const KeySpec* spec = nullptr;
    for (const KeySpec& s : schema)
      if (s.key == key) spec = &s;
    if (!spec)
      Fail(file, Line(value), key, "", "unknown key for a " + type + " experiment ('" + ex.id + "')");
    seen.insert(key);
    switch (spec->kind) {
      case Kind::quantity:
        ex.q[key] = Quantity(file, value, key, spec->dim, spec->lo, spec->hi);
        break;
      case Kind::dpi: {
        const std::string t = Scalar(file, value, key);
        const std::optional<double> v = ParseNumber(t);
        if (!v || *v < spec->lo || *v > spec->hi) Fail(file, Line(value), key, t, "expected a dpi number");
        ex.q["scale"] = 0.0254 / *v;
        break;
      }
      case Kind::load_case: {
        const std::string t = Scalar(file, value, key);
        if (t == "Z") ex.load_case = LoadCaseTag::Z;
        else if (t == "R") ex.load_case = LoadCaseTag::R;
        else if (t == "C") ex.load_case = LoadCaseTag::C;
        else Fail(file, Line(value), key, t, "load case must be Z, R or C");
        break;
      }
      case Kind::path: {
        const std::string t = Scalar(file, value, key);
        (key == "image" ? ex.image_file : ex.data_file) = ResolveInside(file, Line(value), key, t, dir, options);
        break;
      }
      case Kind::text:
        ex.text[key] = Scalar(file, value, key);
        break;
    }
  }
  for (const KeySpec& s : schema)
    if (s.required && !seen.count(std::string(s.key)))
      Fail(file, ex.line, std::string(s.key), "",
           "required key missing in experiment '" + ex.id + "'");
  if (ex.type == ExperimentType::static_load && ex.load_case == LoadCaseTag::C &&
      !ex.q.count("hub_rotation_height"))
    Fail(file, ex.line, "hub_rotation_height", "",
         "load case C needs the rig's hub rotation height (experiment '" + ex.id + "')");

  if (ex.type == ExperimentType::footprint) CheckFootprintScale(file, node, ex);

  if (!ex.data_file.empty()) {
    ex.channels = ReadChannelFile(ex.data_file, options);
    const auto camber = ex.q.find("camber");
    ToRoadAxes(ex.channels, camber == ex.q.end() ? std::nullopt : std::optional<double>(camber->second));
    for (std::string_view need : RequiredChannels(ex.type)) {
      const std::string n(need);
      const auto bar = n.find('|');
      const bool ok = bar == std::string::npos
                          ? ex.channels.Has(n)
                          : ex.channels.Has(n.substr(0, bar)) || ex.channels.Has(n.substr(bar + 1));
      if (!ok)
        Fail(ex.data_file, 1, n, "", "required channel missing for a " + type + " experiment");
    }
  }
  return ex;
}

}  // namespace


double Experiment::Get(const std::string& key) const { return q.at(key); }
double Experiment::GetOr(const std::string& key, double fallback) const {
  auto it = q.find(key);
  return it == q.end() ? fallback : it->second;
}

namespace {

Campaign FromYaml(const YAML::Node& root, const std::string& path, const ReadOptions& options) {
  Campaign c;
  c.file = path;
  c.dir = fs::path(path).parent_path().string();
  if (c.dir.empty()) c.dir = ".";
  if (!root.IsMap()) Fail(path, 1, "", "", "a campaign is a map with 'tire' and 'experiments'");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "tire" && k != "experiments") Fail(path, Line(kv.first), k, "", "unknown key");
  }
  if (!root["tire"]) Fail(path, 1, "tire", "", "required key missing");
  if (!root["experiments"]) Fail(path, 1, "experiments", "", "required key missing");
  ParseTire(path, root["tire"], c.dir, options, c.tire);
  const YAML::Node exps = root["experiments"];
  if (!exps.IsSequence() || exps.size() == 0)
    Fail(path, Line(exps), "experiments", "", "expected a non-empty list");
  std::set<std::string> ids;
  for (const auto& e : exps) {
    Experiment ex = ParseExperiment(path, e, c.dir, options);
    if (!ids.insert(ex.id).second) Fail(path, ex.line, "id", ex.id, "duplicated experiment id");
    c.experiments.push_back(std::move(ex));
  }
  return c;
}

// A campaign nests a few levels deep; flow collections ([...], {...})
// nested deeper than kMaxFlowDepth are refused before the YAML parser
// recurses into them (200 000 levels had ended in "bad file"). Quoted
// scalars and comments are skipped.
constexpr int kMaxFlowDepth = 64;

void CheckFlowDepth(const std::string& text, const std::string& path) {
  int depth = 0, line = 1;
  char quote = 0, last = '\n';  // last: the line's last non-blank character outside quotes
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      last = '\n';
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == ' ' || c == '\t') continue;
    const bool starts_scalar = std::string_view("\n:-[{,?").find(last) != std::string_view::npos;
    last = c;
    if ((c == '"' || c == '\'') && starts_scalar) quote = c;
    else if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t')) comment = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth)
        Fail(path, line, "", "", "nested deeper than " + std::to_string(kMaxFlowDepth) + " levels: not a campaign");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

Campaign LoadCampaign(const std::string& path, const ReadOptions& options) {
  if (!fs::exists(path)) Fail(path, 0, "", "", "campaign file not found");
  return ParseCampaign(ReadFileText(path, "campaign file"), path, options);
}

Campaign ParseCampaign(const std::string& text, const std::string& path,
                       const ReadOptions& options) {
  CheckFlowDepth(text, path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(path, e.mark.line + 1, "", "", "YAML syntax error: " + e.msg);
  }
  try {
    return FromYaml(root, path, options);
  } catch (const YAML::Exception& e) {
    // A structure the checks above did not foresee (a map where a name
    // belongs, ...): still the user's file, still file and line.
    Fail(path, e.mark.is_null() ? 0 : e.mark.line + 1, "", "", "unexpected YAML structure: " + e.msg);
  }
}


}  // namespace mcswift::data
