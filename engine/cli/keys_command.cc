// `ladder keys [--json]`: the engine's own config keys, as EngineKeys() declares them and the
// config reader checks them, for people, editors and tools (docs/user-guide.md, "ladder keys").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "config.h"
#include "scene_templates.h"
#include "text.h"

namespace ladder {
namespace {

using Json = nlohmann::ordered_json;

bool IsNumber(const EngineKey& key) {
  const int32_t type = key.param.spec.type;
  return key.shape == EngineKeyShape::kValue &&
         (type == LADDER_PARAM_DOUBLE || type == LADDER_PARAM_INT);
}

// A default or bound as `ladder plugins --json` writes one: an int as an integer (int64's maximum
// for a bound beyond it), an infinite bound as null.
Json NumberJson(const EngineKey& key, double value) {
  if (!std::isfinite(value)) return nullptr;
  if (key.param.spec.type != LADDER_PARAM_INT) return value;
  constexpr double kTwoTo63 = 9223372036854775808.0;
  if (value >= kTwoTo63) return std::numeric_limits<int64_t>::max();
  if (value <= -kTwoTo63) return std::numeric_limits<int64_t>::min();
  return static_cast<int64_t>(value);
}

Json DefaultJson(const EngineKey& key) {
  if (!key.has_default()) return nullptr;
  const ladder_param_spec& spec = key.param.spec;
  if (spec.type == LADDER_PARAM_STRING) {
    return key.param.default_text != nullptr ? key.param.default_text : "";
  }
  if (spec.type == LADDER_PARAM_BOOL) return spec.default_value != 0.0;
  return NumberJson(key, spec.default_value);
}

Json KeyJson(const EngineKey& key) {
  Json out{{"key", key.DottedName()},
           {"table", key.table},
           {"name", key.param.spec.name},
           {"type", key.TypeName()},
           {"default", DefaultJson(key)}};
  if (IsNumber(key)) {
    out["min"] = NumberJson(key, key.param.spec.min_value);
    out["max"] = NumberJson(key, key.param.spec.max_value);
    out["range"] = RangeText(key.param.spec);
  }
  out["doc"] = key.param.spec.doc;
  out["in_params"] = key.in_params == InParams::kAlways          ? "always"
                     : key.in_params == InParams::kUnlessDefault ? "unless default"
                                                                 : "never";
  out["absent"] = key.has_default() ? Json(nullptr) : Json(key.absent);
  return out;
}

std::string DefaultText(const EngineKey& key) {
  if (!key.has_default()) return "none";
  const ladder_param_spec& spec = key.param.spec;
  if (spec.type == LADDER_PARAM_STRING) {
    return "\"" + std::string(key.param.default_text != nullptr ? key.param.default_text : "") +
           "\"";
  }
  if (spec.type == LADDER_PARAM_BOOL) return spec.default_value != 0.0 ? "true" : "false";
  // An int as an integer (100000, not 1e+05), as the config reader's messages write it.
  if (spec.type == LADDER_PARAM_INT) return NumberJson(key, spec.default_value).dump();
  return FormatNumber(spec.default_value);
}

std::string AllowedText(const EngineKey& key) {
  switch (key.shape) {
    case EngineKeyShape::kPoint:
      return "[x, y], finite";
    case EngineKeyShape::kPoints:
      return "[[x, y], ...], finite";
    case EngineKeyShape::kPolygons:
      return "[[[x, y], ...], ...], simple polygons";
    case EngineKeyShape::kNumbers:
      return "[v, ...], each in " + RangeText(key.param.spec);
    case EngineKeyShape::kPose:
      return "[x, y, theta_deg], finite";
    case EngineKeyShape::kValue:
      break;
  }
  if (IsNumber(key)) return RangeText(key.param.spec);
  if (key.param.spec.type == LADDER_PARAM_BOOL) return "true, false";
  return "text";
}

// A scene template's key (scene_templates.h) as a key of [scene], with the template that declares
// it (null for the engine's own keys).
struct ListedKey {
  EngineKey key;
  const char* template_name = nullptr;
};

std::vector<ListedKey> ListedKeys() {
  std::vector<ListedKey> out;
  for (const EngineKey& key : EngineKeys()) out.push_back({key});
  for (const SceneTemplate& t : SceneTemplates()) {
    for (const ParamSpec& p : t.keys) out.push_back({EngineKey{"scene", p}, t.name});
  }
  return out;
}

}  // namespace

int RunKeysCommand(const KeysOptions& options) {
  const std::vector<ListedKey> listed = ListedKeys();
  if (options.json) {
    Json out = Json::array();
    for (const ListedKey& k : listed) {
      Json one = KeyJson(k.key);
      one["template"] = k.template_name != nullptr ? Json(k.template_name) : Json(nullptr);
      out.push_back(std::move(one));
    }
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::vector<std::vector<std::string>> rows = {{"KEY", "TYPE", "DEFAULT", "RANGE", "DESCRIPTION"}};
  for (const ListedKey& k : listed) {
    const EngineKey& key = k.key;
    std::string doc = key.param.spec.doc;
    if (!key.has_default()) doc += " (absent: " + std::string(key.absent) + ")";
    rows.push_back({key.DottedName(), key.TypeName(), DefaultText(key), AllowedText(key), doc});
  }
  std::vector<size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(widths[i] - row[i].size() + 2, ' ');
    }
    std::cout << line << "\n";
  }
  return 0;
}

}  // namespace ladder
