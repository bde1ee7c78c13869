#include "config.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <stdexcept>
#include <unordered_map>

#include "error.h"
#include "scene_geometry.h"
#include "scene_templates.h"
#include "sha256.h"
#include "text.h"
#include "toml_document.h"

namespace ladder {
namespace {

// The top level's tables; its other keys are the engine keys of table "".
const std::vector<std::string> kTopLevelTables = {
    "world", "controller", "controller_b", "solver", "instance", "scene", "run", "sweep"};

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// 2^63, the first double beyond int64: an int parameter given as a float this large has no int64.
constexpr double kTwoTo63 = 9223372036854775808.0;

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  for (const std::string& s : list) {
    if (s == item) return true;
  }
  return false;
}

// A value as a user would recognise it in a message: `string "abc"`, `integer 3`, `a table`.
std::string Describe(const toml::node& node) {
  if (auto s = node.as_string()) return "string \"" + s->get() + "\"";
  if (auto i = node.as_integer()) return "integer " + std::to_string(i->get());
  if (auto f = node.as_floating_point()) return "number " + FormatNumber(f->get());
  if (auto b = node.as_boolean()) return std::string("boolean ") + (b->get() ? "true" : "false");
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  return "a date or time";
}

// A default or bound of an int parameter as an integer (100000, not 1e+05); int64's own beyond
// int64 (a double cannot hold int64's maximum, and 2^63 is no integer a config can give).
std::string IntText(double value) {
  if (value >= kTwoTo63) return std::to_string(std::numeric_limits<int64_t>::max());
  if (value <= -kTwoTo63) return std::to_string(std::numeric_limits<int64_t>::min());
  return std::to_string(static_cast<int64_t>(value));
}

// One declared parameter as the resolver reads it: a plugin's (from its table, always with a
// default) or an engine key's (EngineKeys()).
struct Declared {
  ladder_param_spec spec;
  const char* default_text = nullptr;  ///< string parameters
  bool has_default = true;
  EngineKeyShape shape = EngineKeyShape::kValue;
  InParams in_params = InParams::kAlways;
};

// "s (double, default 3, range [0, 100])": a declaration as messages quote it.
std::string DescribeDeclared(const Declared& d) {
  const ladder_param_spec& p = d.spec;
  switch (d.shape) {
    case EngineKeyShape::kPoint:
      return std::string(p.name) + " (point [x, y] of two finite numbers, no default)";
    case EngineKeyShape::kPoints:
      return std::string(p.name) + " (list of points [[x, y], ...], no default)";
    case EngineKeyShape::kPolygons:
      return std::string(p.name) + " (list of polygons [[[x, y], ...], ...], no default)";
    case EngineKeyShape::kNumbers:
      return std::string(p.name) + " (list of numbers in " + RangeText(p) + ", no default)";
    case EngineKeyShape::kPose:
      return std::string(p.name) + " (pose [x, y, theta_deg] of three finite numbers, no default)";
    case EngineKeyShape::kValue:
      break;
  }
  std::string out = std::string(p.name) + " (" + ParamTypeName(p.type);
  if (!d.has_default) {
    out += ", no default";
  } else if (p.type == LADDER_PARAM_STRING) {
    out += std::string(", default \"") + (d.default_text != nullptr ? d.default_text : "") + "\"";
  } else if (p.type == LADDER_PARAM_BOOL) {
    out += std::string(", default ") + (p.default_value != 0.0 ? "true" : "false");
  } else if (p.type == LADDER_PARAM_INT) {
    out += ", default " + IntText(p.default_value);
  } else {
    out += ", default " + FormatNumber(p.default_value);
  }
  if (p.type == LADDER_PARAM_DOUBLE || p.type == LADDER_PARAM_INT) out += ", range " + RangeText(p);
  return out + ")";
}

// The declarations of one table, with their names and descriptions for messages.
struct Declarations {
  std::vector<Declared> declared;
  std::vector<std::string> names;
  std::vector<std::string> described;

  explicit Declarations(std::vector<Declared> in) : declared(std::move(in)) {
    for (const Declared& d : declared) {
      names.emplace_back(d.spec.name);
      described.push_back(DescribeDeclared(d));
    }
  }
};

// The declarations of one engine table, in EngineKeys() order; made once, as every point of a
// sweep reads them.
const Declarations& EngineTable(const std::string& table) {
  static const std::map<std::string, Declarations> tables = [] {
    std::map<std::string, std::vector<Declared>> declared;
    for (const EngineKey& key : EngineKeys()) {
      declared[key.table].push_back(Declared{key.param.spec, key.param.default_text,
                                             key.has_default(), key.shape, key.in_params});
    }
    std::map<std::string, Declarations> out;
    for (auto& [name, list] : declared) out.emplace(name, Declarations(std::move(list)));
    return out;
  }();
  return tables.at(table);
}

// The declarations of a scene template's keys (scene_templates.h); made once for each template.
const Declarations& TemplateTable(const SceneTemplate& t) {
  static const std::map<std::string, Declarations> tables = [] {
    std::map<std::string, Declarations> out;
    for (const SceneTemplate& each : SceneTemplates()) {
      std::vector<Declared> list;
      for (const ParamSpec& key : each.keys) list.push_back(Declared{key.spec});
      out.emplace(each.name, Declarations(std::move(list)));
    }
    return out;
  }();
  return tables.at(t.name);
}

// Edits (insertions, deletions, substitutions, swaps of two neighbours: gian, gain) that turn `a`
// into `b`.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string Lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// "; did you mean 'max_speed'?" for the allowed name nearest an unknown `key`, or "" when none is
// near: within a third of the longer name in edits (case aside), or one name inside the other
// (speed, max_speed). A one-letter key is near only a name that differs in case (l, L).
std::string DidYouMean(const std::string& key, const std::vector<std::string>& names) {
  // No declared name is this long; the distance's table would grow with the key's length.
  if (key.size() > 100) return "";
  const std::string lower = Lowercase(key);
  const std::string* best = nullptr;
  size_t best_distance = std::numeric_limits<size_t>::max();
  for (const std::string& name : names) {
    const std::string other = Lowercase(name);
    const size_t distance = EditDistance(lower, other);
    const bool inside =
        std::min(lower.size(), other.size()) >= 3 &&
        (other.find(lower) != std::string::npos || lower.find(other) != std::string::npos);
    const bool near = 3 * distance <= std::max(lower.size(), other.size()) || inside;
    if (near && distance < best_distance) {
      best = &name;
      best_distance = distance;
    }
  }
  return best == nullptr ? "" : "; did you mean '" + *best + "'?";
}

// Reads values out of the parsed document, knowing where each came from.
// Where each node of a copied document was in the file: toml++ copies nodes without their
// source positions (keys keep theirs), so a point's copy is mapped back to the parsed original.
using Origins = std::unordered_map<const toml::node*, toml::source_position>;

// Maps every node of `copy` to the node at the same path in `original` (same key, or same index
// in an array of the same length), recursively.
void MapOrigins(const toml::node& copy, const toml::node& original, Origins* origins) {
  if (original.source().begin.line > 0) (*origins)[&copy] = original.source().begin;
  if (const toml::table* t = copy.as_table()) {
    const toml::table* o = original.as_table();
    if (o == nullptr) return;
    for (auto&& [k, v] : *t) {
      if (const toml::node* from = o->get(k.str())) MapOrigins(v, *from, origins);
    }
  } else if (const toml::array* a = copy.as_array()) {
    const toml::array* o = original.as_array();
    if (o == nullptr || o->size() != a->size()) return;
    for (size_t i = 0; i < a->size(); ++i) MapOrigins(*a->get(i), *o->get(i), origins);
  }
}

class ConfigReader {
 public:
  ConfigReader(std::string source, std::set<std::string> overridden,
               std::string override_flag = "--set", std::map<std::string, std::string> swept = {},
               const Origins* origins = nullptr)
      : source_(std::move(source)),
        overridden_(std::move(overridden)),
        override_flag_(std::move(override_flag)),
        swept_(std::move(swept)),
        origins_(origins) {}

  // The node's position in the file, or null for a node that is not from the file.
  const toml::source_position* Begin(const toml::node* node) const {
    if (node == nullptr) return nullptr;
    if (node->source().begin.line > 0) return &node->source().begin;
    if (origins_ != nullptr) {
      const auto it = origins_->find(node);
      if (it != origins_->end()) return &it->second;
    }
    return nullptr;
  }

  bool Swept(const std::string& key) const {
    for (const auto& entry : swept_) {
      if (key == entry.first || key.rfind(entry.first + ".", 0) == 0 ||
          key.rfind(entry.first + "[", 0) == 0) {
        return true;
      }
    }
    return false;
  }

  std::string Where(const std::string& key, const toml::node* node) const {
    // A value set by a sweep point is where its axis is in the file; the key may lie inside a
    // swept table (controller.s of a swept controller).
    for (const auto& [axis, where] : swept_) {
      if (key == axis || key.rfind(axis + ".", 0) == 0 || key.rfind(axis + "[", 0) == 0) {
        return where;
      }
    }
    if (overridden_.count(key) > 0) return override_flag_ + " " + key;
    // An element of a list set by --set: the list's argument.
    const size_t bracket = key.find('[');
    if (bracket != std::string::npos && overridden_.count(key.substr(0, bracket)) > 0) {
      return override_flag_ + " " + key.substr(0, bracket);
    }
    if (const toml::source_position* begin = Begin(node)) return TomlLocation(source_, *begin);
    return TomlLocation(source_);
  }

  [[noreturn]] void Fail(const std::string& key, const toml::node* node,
                         const std::string& what) const {
    throw InputError(Where(key, node) + ": " + what);
  }

  double Number(const std::string& key, const toml::node& node) const {
    if (!node.is_number()) Fail(key, &node, key + " must be a number, not " + Describe(node));
    const double v = NumberValue(node);
    if (!std::isfinite(v)) {
      Fail(key, &node, key + " = " + FormatNumber(v) + " is not a finite number");
    }
    return v;
  }

  Vec2 Point(const std::string& key, const toml::node& node) const {
    const toml::array* array = node.as_array();
    if (array == nullptr) {
      Fail(key, &node, key + " must be a point [x, y] of two numbers, not " + Describe(node));
    }
    if (array->size() != 2) {
      Fail(key, &node,
           key + " must be a point [x, y] of two numbers, not an array of " +
               std::to_string(array->size()) + (array->size() == 1 ? " value" : " values"));
    }
    for (size_t i = 0; i < 2; ++i) {
      if (!array->get(i)->is_number()) {
        Fail(key, &node,
             key + " must be a point [x, y] of two numbers, but its " + (i == 0 ? "x" : "y") +
                 " is " + Describe(*array->get(i)));
      }
    }
    return Vec2(Number(key, *array->get(0)), Number(key, *array->get(1)));
  }

  const toml::array& List(const std::string& key, const toml::node& node,
                          const std::string& what) const {
    const toml::array* array = node.as_array();
    if (array == nullptr) Fail(key, &node, key + " must be " + what + ", not " + Describe(node));
    return *array;
  }

  // A list of points [[x, y], ...]; messages name the element: scene.payload[2].
  std::vector<Vec2> Points(const std::string& key, const toml::node& node) const {
    const toml::array& list = List(key, node, "a list of points [[x, y], ...]");
    std::vector<Vec2> out;
    out.reserve(list.size());
    for (size_t i = 0; i < list.size(); ++i) {
      out.push_back(Point(key + "[" + std::to_string(i) + "]", *list.get(i)));
    }
    return out;
  }

  static nlohmann::ordered_json PointsJson(const std::vector<Vec2>& points) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const Vec2& p : points) out.push_back(nlohmann::ordered_json::array({p.x(), p.y()}));
    return out;
  }

  std::string String(const std::string& key, const toml::node& node) const {
    if (!node.is_string()) Fail(key, &node, key + " must be a string, not " + Describe(node));
    return node.value<std::string>().value();
  }

  const toml::table& Table(const std::string& key, const toml::node& node) const {
    if (!node.is_table()) {
      Fail(key, &node, key + " must be a table ([" + key + "]), not " + Describe(node));
    }
    return *node.as_table();
  }

  // Where an unknown key is: the key itself in the file (the value may be a whole table), or the
  // --set argument or sweep axis that gave it.
  std::string KeyWhere(const std::string& full, const toml::key& k, const toml::node& v) const {
    return overridden_.count(full) > 0 || Swept(full) || k.source().begin.line == 0
               ? Where(full, &v)
               : TomlLocation(source_, k.source().begin);
  }

  // The top level: its engine keys and tables (every table's own keys are checked by Resolve).
  void RefuseUnknownTopLevelKeys(const toml::table& root) const {
    static const std::vector<std::string> known = [] {
      std::vector<std::string> out = EngineTable("").names;
      out.insert(out.end(), kTopLevelTables.begin(), kTopLevelTables.end());
      return out;
    }();
    for (auto&& [k, v] : root) {
      const std::string key(k.str());
      if (!Contains(known, key)) {
        throw InputError(KeyWhere(key, k, v) + ": unknown key '" + key +
                         "'; the keys allowed at the top level are: " + Join(known, ", ") +
                         DidYouMean(key, known));
      }
    }
  }

  // Who declares the parameters of a table, as its messages name it.
  struct Declarer {
    std::string section;  ///< the table: "controller", "run", ...
    std::string owner;    ///< "controller 'alg2'" or "[run]"
    bool plugin;          ///< a plugin's parameters (else the engine's keys)
  };

  // One declared parameter's resolved value.
  struct Value {
    const toml::node* node = nullptr;  ///< as the config gives it; null when absent
    bool set = false;                  ///< has a value: the one given, or the default
    double number = 0.0;               ///< double, int (rounded to a double) and bool (0 or 1)
    int64_t integer = 0;               ///< int: exactly as given (a double holds 2^53 at most)
    std::string text;                  ///< string
    Vec2 point = Vec2::Zero();         ///< point
    std::vector<Vec2> points;          ///< points; pose: [x, y] (theta_deg is number)
    std::vector<std::vector<Vec2>> polygons;  ///< polygons
    std::vector<double> numbers;              ///< numbers
    nlohmann::ordered_json json;              ///< the list shapes' value as params hold it
  };

  struct ResolvedTable {
    std::vector<Value> values;    ///< one per declaration, in order
    nlohmann::ordered_json json;  ///< name -> typed value, for every value that is set
    const Declarations* declarations = nullptr;

    const Value& At(std::string_view name) const {
      for (size_t i = 0; i < declarations->names.size(); ++i) {
        if (name == declarations->names[i]) return values[i];
      }
      throw std::logic_error("no declaration of " + std::string(name));
    }
  };

  // The value of declaration `d` given as `node` for `key`, checked against its type and range;
  // `allowed` ("controller 'alg2' declares s (double, ...)") ends every message about it.
  Value ResolveValue(const std::string& key, const toml::node& node, const Declared& d,
                     const std::string& allowed) const {
    Value value;
    value.node = &node;
    value.set = true;
    if (d.shape == EngineKeyShape::kPoint) {
      value.point = Point(key, node);
    } else if (d.shape == EngineKeyShape::kPoints) {
      value.points = Points(key, node);
      value.json = PointsJson(value.points);
    } else if (d.shape == EngineKeyShape::kPolygons) {
      const toml::array& list = List(key, node, "a list of polygons [[[x, y], ...], ...]");
      value.json = nlohmann::ordered_json::array();
      for (size_t i = 0; i < list.size(); ++i) {
        value.polygons.push_back(Points(key + "[" + std::to_string(i) + "]", *list.get(i)));
        value.json.push_back(PointsJson(value.polygons.back()));
      }
    } else if (d.shape == EngineKeyShape::kNumbers) {
      const toml::array& list = List(key, node, "a list of numbers");
      value.json = nlohmann::ordered_json::array();
      for (size_t i = 0; i < list.size(); ++i) {
        int64_t unused = 0;
        value.numbers.push_back(ParamValue(key + "[" + std::to_string(i) + "]", *list.get(i),
                                           d.spec, allowed, &unused));
        value.json.push_back(value.numbers.back());
      }
    } else if (d.shape == EngineKeyShape::kPose) {
      const toml::array& list = List(key, node, "a pose [x, y, theta_deg]");
      if (list.size() != 3) {
        Fail(key, &node,
             key + " must be a pose [x, y, theta_deg] of three numbers, not an array of " +
                 std::to_string(list.size()) + (list.size() == 1 ? " value" : " values"));
      }
      value.points = {Vec2(Number(key, *list.get(0)), Number(key, *list.get(1)))};
      value.number = Number(key, *list.get(2));
      value.json =
          nlohmann::ordered_json::array({value.points[0].x(), value.points[0].y(), value.number});
    } else if (d.spec.type == LADDER_PARAM_STRING) {
      value.text = TextValue(key, node, allowed);
    } else {
      value.number = ParamValue(key, node, d.spec, allowed, &value.integer);
    }
    return value;
  }

  // Every value of `table` that `declared` declares, checked, with the defaults of the others: the
  // one resolution of plugin parameters and engine keys. Keys it does not declare (but `extra`,
  // plugin = "...") are refused, saying which are allowed and which one was perhaps meant.
  ResolvedTable Resolve(const Declarer& declarer, const toml::table& table,
                        const Declarations& declarations,
                        const std::vector<std::string>& extra = {}) const {
    const std::vector<Declared>& declared = declarations.declared;
    const std::vector<std::string>& names = declarations.names;
    const std::vector<std::string>& described = declarations.described;
    for (auto&& [k, v] : table) {
      const std::string key(k.str());
      if (Contains(names, key) || Contains(extra, key)) continue;
      const std::string full = declarer.section + "." + key;
      const std::string what =
          declarer.plugin ? "unknown parameter '" + key + "' for " + declarer.owner + "; " +
                                (declared.empty() ? std::string("it has no parameters")
                                                  : "its parameters are: " + Join(described, "; "))
                          : "unknown key '" + full + "'; the keys allowed in [" + declarer.section +
                                "] are: " + Join(names, ", ");
      throw InputError(KeyWhere(full, k, v) + ": " + what + DidYouMean(key, names));
    }
    ResolvedTable out;
    out.declarations = &declarations;
    out.values.resize(declared.size());
    for (size_t i = 0; i < declared.size(); ++i) {
      const Declared& d = declared[i];
      const ladder_param_spec& spec = d.spec;
      Value& value = out.values[i];
      if (const toml::node* node = table.get(spec.name)) {
        value = ResolveValue(declarer.section + "." + spec.name, *node, d,
                             declarer.owner + " declares " + described[i]);
      } else if (d.has_default) {
        value.set = true;
        value.number = spec.default_value;
        if (spec.type == LADDER_PARAM_INT) value.integer = static_cast<int64_t>(spec.default_value);
        if (spec.type == LADDER_PARAM_STRING && d.default_text != nullptr) {
          value.text = d.default_text;
        }
      }
      if (!value.set || d.in_params == InParams::kNever) continue;
      if (d.in_params == InParams::kUnlessDefault &&
          (spec.type == LADDER_PARAM_STRING
               ? value.text == (d.default_text != nullptr ? d.default_text : "")
               : value.number == spec.default_value)) {
        continue;
      }
      if (d.shape == EngineKeyShape::kPoint) {
        out.json[spec.name] = nlohmann::ordered_json::array({value.point.x(), value.point.y()});
      } else if (d.shape != EngineKeyShape::kValue) {
        out.json[spec.name] = value.json;
      } else if (spec.type == LADDER_PARAM_STRING) {
        out.json[spec.name] = value.text;
      } else if (spec.type == LADDER_PARAM_BOOL) {
        out.json[spec.name] = value.number != 0.0;
      } else if (spec.type == LADDER_PARAM_INT) {
        // A plugin receives the double; the engine keeps its own ints exactly.
        out.json[spec.name] = declarer.plugin ? static_cast<int64_t>(value.number) : value.integer;
      } else {
        out.json[spec.name] = value.number;
      }
    }
    return out;
  }

  // The engine keys of [section] in `table`.
  ResolvedTable ResolveEngineTable(const std::string& section, const toml::table& table) const {
    return Resolve(Declarer{section, "[" + section + "]", false}, table, EngineTable(section));
  }

  // One engine key's value given as `node` (`table.get(name)`), checked as ResolveEngineTable
  // checks it.
  Value ResolveEngineKey(const std::string& section, const std::string& name,
                         const toml::node& node) const {
    const Declarations& table = EngineTable(section);
    for (size_t i = 0; i < table.names.size(); ++i) {
      if (name == table.names[i]) {
        return ResolveValue(section + "." + name, node, table.declared[i],
                            "[" + section + "] declares " + table.described[i]);
      }
    }
    throw std::logic_error("no engine key " + section + "." + name);
  }

  // A number parameter's value (bool: 0 or 1); an int's exact value also in `*integer`.
  double ParamValue(const std::string& key, const toml::node& node, const ladder_param_spec& spec,
                    const std::string& allowed, int64_t* integer) const {
    double v = 0.0;
    switch (spec.type) {
      case LADDER_PARAM_BOOL:
        if (!node.is_boolean()) {
          Fail(key, &node, key + " must be true or false, not " + Describe(node) + "; " + allowed);
        }
        return node.value<bool>().value() ? 1.0 : 0.0;
      case LADDER_PARAM_INT:
        if (node.is_integer()) {
          v = static_cast<double>(node.value<int64_t>().value());
        } else if (node.is_floating_point() && std::isfinite(node.value<double>().value()) &&
                   node.value<double>().value() == std::floor(node.value<double>().value())) {
          v = node.value<double>().value();
        } else {
          Fail(key, &node, key + " must be an integer, not " + Describe(node) + "; " + allowed);
        }
        break;
      default:
        if (!node.is_number()) {
          Fail(key, &node, key + " must be a number, not " + Describe(node) + "; " + allowed);
        }
        v = NumberValue(node);
        if (!std::isfinite(v)) {
          Fail(key, &node, key + " = " + FormatNumber(v) + " is not a finite number; " + allowed);
        }
    }
    // An integral float of 2^63 or more is in an unbounded int's range but has no int64.
    if (v < spec.min_value || v > spec.max_value ||
        (spec.type == LADDER_PARAM_INT && !node.is_integer() && std::abs(v) >= kTwoTo63)) {
      Fail(key, &node,
           key + " = " +
               (spec.type == LADDER_PARAM_INT && node.is_integer()
                    ? std::to_string(node.value<int64_t>().value())
                    : FormatNumber(v)) +
               " is out of range; " + allowed + " — " + spec.doc);
    }
    if (spec.type == LADDER_PARAM_INT) {
      *integer = node.is_integer() ? node.value<int64_t>().value() : static_cast<int64_t>(v);
    }
    return v;
  }

  std::string TextValue(const std::string& key, const toml::node& node,
                        const std::string& allowed) const {
    if (!node.is_string()) {
      Fail(key, &node,
           key + " must be a string, not " + Describe(node) + " (write it in quotes, e.g. " + key +
               " = \"text\"); " + allowed);
    }
    std::string text = node.value<std::string>().value();
    if (text.find('\0') != std::string::npos) {
      Fail(key, &node, key + " must not contain a NUL character; " + allowed);
    }
    return text;
  }

  PluginChoice Plugin(const toml::table& root, const std::string& section, ladder_kind kind,
                      const PluginRegistry& registry) const {
    const toml::node* node = root.get(section);
    const toml::table& table = Table(section, *node);
    const toml::node* name_node = table.get("plugin");
    if (name_node == nullptr) {
      Fail(section, node,
           "[" + section + "] has no 'plugin' key; name the " + KindName(kind) +
               " to use, e.g. plugin = \"" +
               (registry.NamesOfKind(kind).empty() ? std::string("name")
                                                   : registry.NamesOfKind(kind).front()) +
               "\"");
    }
    const std::string name = String(section + ".plugin", *name_node);
    if (name.find('\0') != std::string::npos) {
      Fail(section + ".plugin", name_node,
           section + ".plugin = \"" + Printable(name) +
               "\" contains a NUL character; give the plugin's name as 'ladder plugins' lists it");
    }
    PluginChoice choice;
    try {
      choice.plugin = &registry.Require(kind, name);
    } catch (const InputError& e) {
      Fail(section + ".plugin", name_node, e.what());
    }
    const PluginInfo& info = *choice.plugin;
    std::vector<Declared> list;
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      list.push_back(Declared{info.table->params[i], info.DefaultText(i)});
    }
    const Declarations declared(std::move(list));
    const ResolvedTable resolved =
        Resolve(Declarer{section, std::string(KindName(kind)) + " '" + name + "'", true}, table,
                declared, {"plugin"});
    choice.params["plugin"] = name;
    for (auto&& [key, value] : resolved.json.items()) choice.params[key] = value;
    choice.values.texts.resize(info.table->param_count);
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      choice.values.numbers.push_back(resolved.values[i].number);
      if (declared.declared[i].spec.type == LADDER_PARAM_STRING) {
        choice.values.texts[i] = resolved.values[i].text;
      }
    }
    return choice;
  }

  // [instance], and its values as params into `json`; `*given` false (and nothing read) when the
  // config has no [instance] (CheckInstanceOrScene says whether it needs one).
  InstanceSpec Instance(const toml::table& root, nlohmann::ordered_json* json, bool* given) const {
    const toml::node* node = root.get("instance");
    *given = node != nullptr;
    if (node == nullptr) return {};
    const toml::table& table = Table("instance", *node);
    // Types and ranges first; then what one key says about another: the paper's family or the
    // explicit points, complete, never mixed.
    const ResolvedTable resolved = ResolveEngineTable("instance", table);
    *json = resolved.json;
    InstanceSpec spec;
    spec.ladder_length = resolved.At("ladder_length").number;
    spec.robot_radius = resolved.At("robot_radius").number;
    spec.max_speed = resolved.At("max_speed").number;
    if (const Value& v = resolved.At("max_speed_a"); v.set) spec.max_speed_a = v.number;
    if (const Value& v = resolved.At("max_speed_b"); v.set) spec.max_speed_b = v.number;
    const bool family = table.contains("L") || table.contains("alpha_deg");
    const char* point_keys[] = {"a_start", "b_start", "a_goal", "b_goal"};
    bool any_point = false;
    for (const char* k : point_keys) any_point = any_point || table.contains(k);
    if (family && any_point) {
      Fail("instance", node,
           "[instance] mixes the paper's family (L, alpha_deg) with explicit points (a_start, "
           "b_start, a_goal, b_goal); use one or the other");
    }
    if (family) {
      for (const char* k : {"L", "alpha_deg"}) {
        if (!table.contains(k)) {
          Fail("instance", node,
               std::string("[instance] gives the paper's family but no ") + k +
                   "; give both L and alpha_deg");
        }
      }
      spec.paper_family = true;
      spec.L = resolved.At("L").number;
      spec.alpha_deg = resolved.At("alpha_deg").number;
    } else if (any_point) {
      spec.paper_family = false;
      Vec2* outs[] = {&spec.a_start, &spec.b_start, &spec.a_goal, &spec.b_goal};
      for (int i = 0; i < 4; ++i) {
        const Value& p = resolved.At(point_keys[i]);
        if (!p.set) {
          Fail("instance", node,
               std::string("[instance] gives explicit points but no ") + point_keys[i] +
                   "; give all of a_start, b_start, a_goal, b_goal as [x, y]");
        }
        *outs[i] = p.point;
      }
    } else {
      // Refused by CheckInstanceOrScene unless a [scene] template places the ladder.
      spec.placed = false;
    }
    return spec;
  }

  // Refuses a config without [instance] whose [scene] gives no payload (the old message: the
  // paper's instance is what most configs give), and one with both.
  void CheckInstanceOrScene(const toml::table& root, bool has_instance,
                            const InstanceSpec& instance, const SceneSpec& scene) const {
    if (!has_instance && !scene.has_payload() && scene.has_template()) {
      Fail("scene", root.get("scene"),
           "[scene] template = \"" + scene.template_name +
               "\" needs a payload to place: give payload = [[x, y], ...] (or polygon_sides and "
               "polygon_radius) in [scene], or an [instance] of the paper's ladder "
               "(ladder_length, robot_radius, max_speed, without L and alpha_deg)");
    }
    if (has_instance && !instance.placed && !scene.has_template()) {
      Fail("instance", root.get("instance"),
           "[instance] describes no instance: give L and alpha_deg (the paper's family) or "
           "a_start, b_start, a_goal, b_goal");
    }
    if (has_instance && instance.placed && scene.has_template()) {
      Fail("instance", root.get("instance"),
           "[instance] places the ladder (L and alpha_deg, or the explicit points), but [scene] "
           "template = \"" +
               scene.template_name +
               "\" places it too; remove them from [instance] (the template gives the start and "
               "goal; scene.start and scene.goal override them)");
    }
    if (!has_instance && !scene.has_payload()) {
      Fail("instance", nullptr,
           "missing [instance]: give L and alpha_deg (the paper's family) or the explicit points "
           "a_start, b_start, a_goal, b_goal");
    }
    if (has_instance && scene.has_payload()) {
      Fail("scene", root.get("scene"),
           "[scene] gives a payload and the config also has [instance]; a scene with a payload "
           "poses the whole instance (robots, start, goal): remove [instance], or remove the "
           "payload from [scene] to add obstacles to the paper's instance");
    }
  }

  // scene.template and its keys (scene_templates.h) into `spec` and `json`: an unknown template is
  // refused with the list of templates, a key of another template (or one without template) with
  // the template that declares it, a value with the words of a plugin parameter's checks.
  void SceneTemplateKeys(const toml::table& table, const Value* name, SceneSpec* spec,
                         nlohmann::ordered_json* json) const {
    const SceneTemplate* chosen = nullptr;
    if (name != nullptr) {
      chosen = FindSceneTemplate(name->text);
      if (chosen == nullptr) {
        std::vector<std::string> names;
        for (const SceneTemplate& t : SceneTemplates()) names.emplace_back(t.name);
        Fail("scene.template", name->node,
             "scene.template = \"" + Printable(name->text) +
                 "\" is not a template of the scene library; the templates are: " +
                 SceneTemplateNames() + DidYouMean(name->text, names));
      }
    }
    for (auto&& [k, v] : table) {
      const std::string key(k.str());
      if (!Contains(SceneTemplateKeyNames(), key)) continue;
      bool own = false;
      if (chosen != nullptr) {
        for (const ParamSpec& p : chosen->keys) own = own || key == p.spec.name;
      }
      if (own) continue;
      const std::string owners = SceneTemplatesDeclaring(key);
      const bool several = owners.find(" and ") != std::string::npos;
      throw InputError(KeyWhere("scene." + key, k, v) + ": scene." + key +
                       " is a key of the scene template" + (several ? "s " : " ") + owners + ", " +
                       (chosen == nullptr
                            ? std::string("but [scene] gives no template; give template = \"") +
                                  owners.substr(0, owners.find(' ')) + "\" or remove " + key
                            : std::string("not of template \"") + chosen->name +
                                  "\"; remove it (the keys of \"" + chosen->name +
                                  "\" are: " + Join(TemplateTable(*chosen).names, ", ") + ")"));
    }
    if (chosen == nullptr) return;
    std::vector<std::string> others = EngineTable("scene").names;
    others.insert(others.end(), SceneTemplateKeyNames().begin(), SceneTemplateKeyNames().end());
    const ResolvedTable keys =
        Resolve(Declarer{"scene", std::string("scene template '") + chosen->name + "'", false},
                table, TemplateTable(*chosen), others);
    spec->template_name = chosen->name;
    for (const Value& v : keys.values) {
      spec->template_numbers.push_back(v.number);
      spec->template_integers.push_back(v.integer);
    }
    for (auto&& [key, value] : keys.json.items()) (*json)[key] = value;
  }

  // [scene], and its values as params into `json`: the keys of the config's [scene] over those of
  // its scene file. Checks what one key can say alone: a payload of at least two distinct points
  // (a simple polygon for three or more), simple obstacles, bounds with min below max.
  SceneSpec Scene(const toml::table& root, nlohmann::ordered_json* json) const {
    SceneSpec spec;
    const toml::node* node = root.get("scene");
    if (node == nullptr) return spec;
    spec.given = true;
    spec.location = Where("scene", node);
    const toml::table& table = Table("scene", *node);
    // The keys of the scene templates pass here, and are checked against their template's
    // declarations below.
    const ResolvedTable resolved = Resolve(Declarer{"scene", "[scene]", false}, table,
                                           EngineTable("scene"), SceneTemplateKeyNames());
    *json = resolved.json;
    auto value = [&](const char* key) -> const Value& { return resolved.At(key); };
    auto given = [&](const char* key) { return value(key).node != nullptr; };
    SceneTemplateKeys(table, given("template") ? &value("template") : nullptr, &spec, json);

    // The scene file: its obstacles and bounds, unless the config's [scene] gives them.
    std::optional<ResolvedTable> from_file;
    std::optional<ConfigReader> file_reader;
    std::optional<toml::table> file_table;
    if (given("file")) {
      spec.file = value("file").text;
      std::filesystem::path path(spec.file);
      if (path.is_relative()) path = std::filesystem::path(source_).parent_path() / path;
      std::string text;
      try {
        text = ReadConfigText(path.string());
      } catch (const InputError& e) {
        Fail("scene.file", value("file").node,
             "scene.file = \"" + spec.file + "\" cannot be used: " + e.what() +
                 " (a relative path is read from the config's folder)");
      }
      spec.file_sha256 = Sha256Hex(text);
      (*json)["file_sha256"] = spec.file_sha256;
      file_table.emplace(ParseTomlDocument(text, path.string()));
      file_reader.emplace(path.string(), std::set<std::string>{});
      for (auto&& [k, v] : *file_table) {
        const std::string key(k.str());
        if (key != "obstacles" && key != "bounds") {
          throw InputError(TomlLocation(path.string(), k.source().begin) + ": unknown key '" + key +
                           "' in a scene file; a scene file gives obstacles and bounds " +
                           "(the rest of the scene is the config's [scene])");
        }
      }
      from_file = file_reader->Resolve(Declarer{"scene", "a scene file", false}, *file_table,
                                       EngineTable("scene"));
    }
    // A key from the config's [scene], or else from the file; with the reader of its file.
    auto pick = [&](const char* key) -> std::pair<const Value*, const ConfigReader*> {
      if (given(key)) return {&value(key), this};
      if (from_file && from_file->At(key).node != nullptr) {
        return {&from_file->At(key), &*file_reader};
      }
      return {nullptr, nullptr};
    };

    // The payload: its points, or a regular polygon.
    const bool polygon = given("polygon_sides") || given("polygon_radius");
    if (given("payload") && polygon) {
      Fail("scene.payload", value("payload").node,
           "[scene] gives both payload and a regular polygon (polygon_sides, polygon_radius); "
           "give one or the other");
    }
    if (polygon) {
      for (const char* k : {"polygon_sides", "polygon_radius"}) {
        if (!given(k)) {
          Fail("scene", node,
               std::string("[scene] gives a regular polygon but no ") + k +
                   "; give both polygon_sides and polygon_radius");
        }
      }
      const int64_t sides = value("polygon_sides").integer;
      const double radius = value("polygon_radius").number;
      constexpr double kPi = 3.141592653589793238462643383279502884;
      for (int64_t i = 0; i < sides; ++i) {
        const double angle = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(sides);
        spec.payload.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
      }
    } else if (given("payload")) {
      spec.payload = value("payload").points;
      const toml::node* at = value("payload").node;
      if (spec.payload.size() < 2) {
        Fail("scene.payload", at,
             "scene.payload has " + std::to_string(spec.payload.size()) + " attachment point" +
                 (spec.payload.size() == 1 ? "" : "s") +
                 "; a payload is carried by at least 2 robots: give at least 2 points");
      }
      for (size_t i = 0; i < spec.payload.size(); ++i) {
        for (size_t j = i + 1; j < spec.payload.size(); ++j) {
          if (spec.payload[i] == spec.payload[j]) {
            Fail("scene.payload", at,
                 "scene.payload's points " + std::to_string(i) + " and " + std::to_string(j) +
                     " coincide at " + PointText(spec.payload[i]) +
                     "; each robot carries its own attachment point: give distinct points");
          }
        }
      }
      if (spec.payload.size() >= 3) {
        if (auto why = WhyNotSimple(spec.payload)) {
          Fail("scene.payload", at,
               "scene.payload is not a simple polygon: " + *why +
                   "; give the attachment points in order around the payload");
        }
      }
    }
    for (const char* k : {"start", "goal"}) {
      if (!given(k)) continue;
      Pose pose{value(k).points[0],
                value(k).number * 3.141592653589793238462643383279502884 / 180.0};
      (k[0] == 's' ? spec.start_pose : spec.goal_pose) = pose;
      (k[0] == 's' ? spec.has_start_pose : spec.has_goal_pose) = true;
    }
    spec.start_points = value("start_points").points;
    spec.goal_points = value("goal_points").points;
    // With a template, [instance]'s ladder takes start and goal poses (or points) of [scene].
    const bool poses =
        given("start") || given("goal") || given("start_points") || given("goal_points");
    const bool robots_keys = (poses && !spec.has_template()) || given("max_speeds") ||
                             given("robot_radii") || given("max_accels") || given("max_speed") ||
                             given("robot_radius") || given("max_accel");
    if (!spec.has_payload() && robots_keys) {
      Fail("scene", node,
           "[scene] gives robots' starts, goals or capabilities but no payload; give payload = "
           "[[x, y], ...] (or polygon_sides and polygon_radius), or set the paper's instance "
           "in [instance] and only obstacles and bounds in [scene]");
    }
    spec.max_speed = value("max_speed").number;
    spec.robot_radius = value("robot_radius").number;
    if (given("max_accel")) spec.max_accel = value("max_accel").number;
    spec.max_speeds = value("max_speeds").numbers;
    spec.robot_radii = value("robot_radii").numbers;
    spec.max_accels = value("max_accels").numbers;
    spec.contact_tolerance = value("contact_tolerance").number;

    if (auto [obstacles, reader] = pick("obstacles"); obstacles != nullptr) {
      spec.obstacles = obstacles->polygons;
      const toml::array* list = obstacles->node->as_array();
      for (size_t i = 0; i < spec.obstacles.size(); ++i) {
        if (auto why = WhyNotSimple(spec.obstacles[i])) {
          const std::string key = "scene.obstacles[" + std::to_string(i) + "]";
          reader->Fail(key, list->get(i),
                       key + " is not a simple polygon: " + *why +
                           "; give its vertices in order around it, without crossings");
        }
      }
    }
    if (auto [bounds, reader] = pick("bounds"); bounds != nullptr) {
      if (bounds->points.size() != 2) {
        reader->Fail("scene.bounds", bounds->node,
                     "scene.bounds must be two points [[x_min, y_min], [x_max, y_max]], not " +
                         std::to_string(bounds->points.size()));
      }
      spec.has_bounds = true;
      spec.bounds_min = bounds->points[0];
      spec.bounds_max = bounds->points[1];
      if (!(spec.bounds_min.x() < spec.bounds_max.x() &&
            spec.bounds_min.y() < spec.bounds_max.y())) {
        reader->Fail("scene.bounds", bounds->node,
                     "scene.bounds = [" + PointText(spec.bounds_min) + ", " +
                         PointText(spec.bounds_max) +
                         "] encloses nothing; give [[x_min, y_min], [x_max, y_max]] with each "
                         "min below its max");
      }
    }
    return spec;
  }

  // [run], and its values as params into `json`.
  RunSettings Run(const toml::table& root, nlohmann::ordered_json* json) const {
    const toml::node* node = root.get("run");
    const toml::table none;
    const ResolvedTable resolved =
        ResolveEngineTable("run", node == nullptr ? none : Table("run", *node));
    *json = resolved.json;
    RunSettings run;
    run.tolerance = resolved.At("tolerance").number;
    run.max_steps = resolved.At("max_steps").integer;
    run.dt = resolved.At("dt").number;
    run.record = resolved.At("record").text;
    run.max_points = resolved.At("max_points").integer;
    run.max_wall_s = resolved.At("max_wall_s").number;
    run.max_recorded_steps = resolved.At("max_recorded_steps").integer;
    // A filter's syntax and keys are checked with the sweep's points (ValidateSweep).
    if (run.record.empty()) {
      Fail("run.record", resolved.At("record").node,
           "run.record must be \"none\", \"all\" or a filter, not empty");
    }
    return run;
  }

 private:
  std::string source_;
  std::set<std::string> overridden_;
  std::string override_flag_;
  std::map<std::string, std::string> swept_;  ///< axis key -> "file:line:column" of the axis
  const Origins* origins_;                    ///< positions of a copied document's nodes
};

// Inserts one --set key=value into the document; the value is read as a TOML value if it is one
// (numbers, booleans, arrays, quoted strings) and as a bare string otherwise.
void ApplyOverride(toml::table& root, const std::string& argument, std::set<std::string>* keys,
                   const std::string& flag = "--set", const std::string& prefix = "") {
  // A TOML document is UTF-8 (toml++ refuses anything else in a file); so must an argument be,
  // or a bare string value would reach the resolved config, which cannot be written as JSON.
  std::string shown;
  if (!IsUtf8(argument, &shown)) {
    throw InputError(flag + " '" + shown +
                     "' is not valid UTF-8 text; write it in UTF-8, as a config file is");
  }
  const size_t eq = argument.find('=');
  if (eq == std::string::npos) {
    throw InputError(flag + " '" + argument + "' has no '='; write " + flag +
                     " key=value, e.g. --set controller.s=2.5");
  }
  const std::string key = prefix + std::string(Trim(std::string_view(argument).substr(0, eq)));
  const std::string value(Trim(std::string_view(argument).substr(eq + 1)));
  const std::vector<std::string> parts = Split(key, '.');
  for (const std::string& part : parts) {
    if (part.empty()) {
      throw InputError(flag + " '" + argument +
                       "': the key must be dotted names like controller.s, not '" + key + "'");
    }
  }
  if (value.empty()) {
    throw InputError(flag + " '" + argument + "' has no value after '='");
  }
  if (parts.front() == "sweep") {
    throw InputError(flag + " '" + argument +
                     "': the [sweep] section is read from the config file and cannot be changed "
                     "with " +
                     flag + "; edit [sweep] in a copy of the config");
  }
  toml::table* table = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = table->get(parts[i]);
    if (child == nullptr) {
      table->insert(parts[i], toml::table{});
      child = table->get(parts[i]);
    }
    if (!child->is_table()) {
      throw InputError(flag + " " + key + ": '" +
                       Join({parts.begin(), parts.begin() + i + 1}, ".") +
                       "' is not a table in this config");
    }
    table = child->as_table();
  }
  const std::string& leaf = parts.back();
  bool inserted = false;
  try {
    const std::string document = "v = " + value;
    toml::table parsed = toml::parse(std::string_view(document), std::string_view("--set"));
    if (parsed.size() == 1 && parsed.contains("v")) {
      parsed.get("v")->visit([&](auto& n) { table->insert_or_assign(leaf, n); });
      inserted = true;
    }
  } catch (const toml::parse_error&) {
  }
  if (!inserted) table->insert_or_assign(leaf, value);
  keys->insert(key);
}

// Refuses a key with a NUL character anywhere in the document: it would be cut short wherever
// it is used as C text, and cannot be shown in a message as written.
void RefuseNulKeys(const toml::node& node, const std::string& source_name) {
  if (const toml::table* t = node.as_table()) {
    for (auto&& [k, v] : *t) {
      if (k.str().find('\0') != std::string_view::npos) {
        throw InputError(TomlLocation(source_name, k.source().begin) + ": the key \"" +
                         Printable(k.str()) +
                         "\" contains a NUL character; keys are names such as controller.s");
      }
      RefuseNulKeys(v, source_name);
    }
  } else if (const toml::array* a = node.as_array()) {
    for (const toml::node& e : *a) RefuseNulKeys(e, source_name);
  }
}

// Where each swept key's value comes from: its axis in [sweep] ("file:line:column"), or
// "[sweep] key" for a key the file's [sweep] does not write as written.
std::map<std::string, std::string> SweptLocations(const std::set<std::string>& keys,
                                                  const toml::table& sweep_document,
                                                  const std::string& source_name) {
  std::map<std::string, std::string> swept;
  const toml::table* sweep = sweep_document["sweep"].as_table();
  for (const std::string& key : keys) {
    const toml::node* axis = sweep != nullptr ? sweep->get(key) : nullptr;
    swept[key] = axis != nullptr && axis->source().begin.line > 0
                     ? TomlLocation(source_name, axis->source().begin)
                     : "[sweep] " + key;
  }
  return swept;
}

// The config's name (`name`, or the file's stem); then `description` is checked to be a string.
std::string ResolveName(const ConfigReader& reader, const toml::table& root,
                        const std::string& source_name) {
  std::string name;
  if (const toml::node* n = root.get("name")) {
    name = reader.String("name", *n);
    // It names the default results DB, results/<name>.db: a plain file name only.
    if (name.find('\0') != std::string::npos) {
      reader.Fail("name", n,
                  "name = \"" + Printable(name) +
                      "\" contains a NUL character, which would cut the default results DB "
                      "results/<name>.db short; give a plain name (e.g. name = \"small\")");
    }
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
      reader.Fail("name", n,
                  "name = \"" + name +
                      "\" cannot name the default results DB results/<name>.db; give a plain "
                      "name without '/' (e.g. name = \"small\")");
    }
  } else {
    const size_t slash = source_name.find_last_of('/');
    std::string stem = slash == std::string::npos ? source_name : source_name.substr(slash + 1);
    const size_t dot = stem.rfind('.');
    name = dot == std::string::npos || dot == 0 ? stem : stem.substr(0, dot);
  }
  if (const toml::node* n = root.get("description")) reader.String("description", *n);
  return name;
}

}  // namespace

struct ConfigDocument::Impl {
  std::string text;
  std::string source_name;
  std::vector<std::string> overrides;
  std::set<std::string> overridden;  ///< keys the --set overrides gave
  toml::table root;                  ///< the document with the overrides, without [sweep]
  toml::table sweep;                 ///< the document's "sweep" node alone (its source kept)
};

ConfigDocument::ConfigDocument(const std::string& text, const std::string& source_name,
                               const std::vector<std::string>& overrides) {
  auto impl = std::make_shared<Impl>();
  impl->text = text;
  impl->source_name = source_name;
  impl->overrides = overrides;
  impl->root = ParseTomlDocument(text, source_name);
  RefuseNulKeys(impl->root, source_name);
  for (const std::string& o : overrides) ApplyOverride(impl->root, o, &impl->overridden);
  // [sweep] is read by SweepPlan; moved out (moves keep source positions, copies do not) so that
  // each point copies only the rest, whatever the number of values the sweep lists.
  if (toml::node* sweep = impl->root.get("sweep")) {
    sweep->visit([&](auto& n) { impl->sweep.insert_or_assign("sweep", std::move(n)); });
    impl->root.erase("sweep");
  }
  impl_ = std::move(impl);
}

const std::string& ConfigDocument::text() const {
  return impl_->text;
}
const std::string& ConfigDocument::source_name() const {
  return impl_->source_name;
}
const std::vector<std::string>& ConfigDocument::overrides() const {
  return impl_->overrides;
}
uint64_t ConfigDocument::TextParses() {
  return TomlDocumentParses().load(std::memory_order_relaxed);
}

ExperimentConfig ConfigDocument::Resolve(const PluginRegistry& registry,
                                         const std::vector<std::string>& sweep_point) const {
  const Impl& doc = *impl_;
  const std::string& source_name = doc.source_name;
  toml::table root = doc.root;
  std::set<std::string> keys;
  for (const std::string& o : sweep_point) ApplyOverride(root, o, &keys, "[sweep]");
  const std::map<std::string, std::string> swept = SweptLocations(keys, doc.sweep, source_name);
  Origins origins;
  MapOrigins(root, doc.root, &origins);

  const ConfigReader reader(source_name, doc.overridden, "--set", swept, &origins);
  reader.RefuseUnknownTopLevelKeys(root);

  ExperimentConfig config;
  config.source_path = source_name;
  config.overrides = doc.overrides;
  config.name = ResolveName(reader, root, source_name);

  for (const char* section : {"world", "controller"}) {
    if (!root.contains(section)) {
      reader.Fail(section, nullptr,
                  std::string("missing [") + section + "] section; add [" + section +
                      "] with plugin = \"<name>\" (see 'ladder plugins')");
    }
  }
  config.world = reader.Plugin(root, "world", LADDER_KIND_WORLD, registry);
  config.controller = reader.Plugin(root, "controller", LADDER_KIND_CONTROLLER, registry);
  if (root.contains("controller_b")) {
    config.controller_b = reader.Plugin(root, "controller_b", LADDER_KIND_CONTROLLER, registry);
  }
  if (root.contains("solver")) {
    config.solver = reader.Plugin(root, "solver", LADDER_KIND_SOLVER, registry);
  }
  config.instance = reader.Instance(root, &config.instance_params, &config.has_instance);
  config.instance_location = reader.Where("instance", root.get("instance"));
  config.scene = reader.Scene(root, &config.scene_params);
  reader.CheckInstanceOrScene(root, config.has_instance, config.instance, config.scene);
  config.run = reader.Run(root, &config.run_params);
  if (const toml::node* n = doc.sweep.get("sweep")) {
    reader.Table("sweep", *n);
    config.has_sweep = true;
  }
  return config;
}

namespace {

// ParamsJson() from each table's JSON dumped (run's without record): the compact dump of the
// object ResolvedJson() makes, written out.
std::string JoinParamsJson(const std::string& world, const std::string& controller,
                           const std::string* controller_b, const std::string* solver,
                           const std::string* instance, const std::string* scene,
                           const std::string& run) {
  std::string out;
  out.reserve(world.size() + controller.size() + (solver != nullptr ? solver->size() : 0) +
              (instance != nullptr ? instance->size() : 0) +
              (scene != nullptr ? scene->size() : 0) + run.size() + 64);
  out += "{\"world\":";
  out += world;
  out += ",\"controller\":";
  out += controller;
  if (controller_b != nullptr) {
    out += ",\"controller_b\":";
    out += *controller_b;
  }
  if (solver != nullptr) {
    out += ",\"solver\":";
    out += *solver;
  }
  if (instance != nullptr) {
    out += ",\"instance\":";
    out += *instance;
  }
  if (scene != nullptr) {
    out += ",\"scene\":";
    out += *scene;
  }
  out += ",\"run\":";
  out += run;
  out += '}';
  return out;
}

std::string RunJsonWithoutRecord(nlohmann::ordered_json run) {
  run.erase("record");
  return run.dump();
}

// The sections a point resolves apart (PointResolver), in the order ConfigDocument::Resolve reads
// them.
constexpr const char* kPointSections[] = {"world", "controller", "solver",      "instance",
                                          "scene", "run",        "controller_b"};
constexpr size_t kPointSectionCount = std::size(kPointSections);

// The section a sweep override sets (its key's first dotted name), or kPointSectionCount for
// any other key or a malformed argument (ApplyOverride says what is wrong with it).
size_t PointSectionOf(const std::string& argument) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos) return kPointSectionCount;
  const std::string_view key = Trim(std::string_view(argument).substr(0, eq));
  const std::string_view first = key.substr(0, key.find('.'));
  for (size_t i = 0; i < kPointSectionCount; ++i) {
    if (first == kPointSections[i]) return i;
  }
  return kPointSectionCount;
}

// One section of a point, resolved alone.
struct ResolvedSection {
  std::optional<PluginChoice> plugin;  ///< world, controller, solver (none: no [solver])
  bool has_instance = false;
  InstanceSpec instance;
  SceneSpec scene;
  nlohmann::ordered_json params;  ///< [instance], [scene] or [run] as resolved
  std::string location;           ///< where [instance] is
  RunSettings run;
  std::string json;  ///< the section's JSON dumped, as ParamsJson() has it (no run.record)
};

}  // namespace

struct PointResolver::Impl {
  ConfigDocument document;
  const PluginRegistry& registry;
  bool whole_only = false;  ///< the document's top level fails: every point says how, as a whole
  std::string name;
  bool has_sweep = false;

  mutable std::shared_mutex mutex;
  /// section index, then each override as its length and text -> the section; null: it fails
  mutable std::unordered_map<std::string, std::shared_ptr<const ResolvedSection>> sections;
  mutable std::atomic<uint64_t> resolved{0}, reused{0}, whole{0};

  Impl(ConfigDocument d, const PluginRegistry& r) : document(std::move(d)), registry(r) {}

  // Section `index` of a point whose overrides of it are `overrides`, read from a copy of that
  // section alone exactly as ConfigDocument::Resolve reads it from a copy of the whole document.
  // Null if resolving it fails: the point is then resolved as a whole, for its exact error.
  std::shared_ptr<const ResolvedSection> Compute(
      size_t index, const std::vector<const std::string*>& overrides) const {
    const ConfigDocument::Impl& doc = *document.impl_;
    const std::string section = kPointSections[index];
    try {
      toml::table root;
      const toml::node* original = doc.root.get(section);
      if (original != nullptr) {
        original->visit([&](auto& n) { root.insert(section, n); });
      }
      std::set<std::string> keys;
      for (const std::string* o : overrides) ApplyOverride(root, *o, &keys, "[sweep]");
      Origins origins;
      const toml::node* copy = root.get(section);
      if (original != nullptr && copy != nullptr) MapOrigins(*copy, *original, &origins);
      const ConfigReader reader(doc.source_name, doc.overridden, "--set",
                                SweptLocations(keys, doc.sweep, doc.source_name), &origins);
      auto out = std::make_shared<ResolvedSection>();
      switch (index) {
        case 0:
        case 1:
          if (copy == nullptr) return nullptr;  // "missing [world]"
          out->plugin = reader.Plugin(
              root, section, index == 0 ? LADDER_KIND_WORLD : LADDER_KIND_CONTROLLER, registry);
          break;
        case 2:
          if (copy != nullptr) {
            out->plugin = reader.Plugin(root, section, LADDER_KIND_SOLVER, registry);
          }
          break;
        case 3:
          out->instance = reader.Instance(root, &out->params, &out->has_instance);
          out->location = reader.Where("instance", copy);
          break;
        case 4:
          out->scene = reader.Scene(root, &out->params);
          break;
        case 5:
          out->run = reader.Run(root, &out->params);
          break;
        default:
          if (copy != nullptr) {
            out->plugin = reader.Plugin(root, section, LADDER_KIND_CONTROLLER, registry);
          }
      }
      if (out->plugin) out->json = out->plugin->params.dump();
      if (index == 3 || index == 4) out->json = out->params.dump();
      if (index == 5) out->json = RunJsonWithoutRecord(out->params);
      return out;
    } catch (const InputError&) {
      return nullptr;
    }
  }

  // Section `index` of a point: from the cache, or resolved (and cached while there is room).
  std::shared_ptr<const ResolvedSection> Section(
      size_t index, const std::vector<const std::string*>& overrides) const {
    std::string key(1, static_cast<char>('0' + index));
    for (const std::string* o : overrides) {
      key += std::to_string(o->size());
      key += ':';
      key += *o;
    }
    {
      const std::shared_lock lock(mutex);
      const auto it = sections.find(key);
      if (it != sections.end()) {
        reused.fetch_add(1, std::memory_order_relaxed);
        return it->second;
      }
    }
    std::shared_ptr<const ResolvedSection> section = Compute(index, overrides);
    resolved.fetch_add(1, std::memory_order_relaxed);
    const std::unique_lock lock(mutex);
    if (sections.size() < kMaxCachedSections) sections.emplace(std::move(key), section);
    return section;
  }
};

PointResolver::PointResolver(ConfigDocument document, const PluginRegistry& registry)
    : impl_(std::make_unique<Impl>(std::move(document), registry)) {
  const ConfigDocument::Impl& doc = *impl_->document.impl_;
  // What ConfigDocument::Resolve checks of the top level, which no override of a section changes;
  // if it fails, it fails for every point, each resolved as a whole to say so.
  try {
    const ConfigReader reader(doc.source_name, doc.overridden);
    reader.RefuseUnknownTopLevelKeys(doc.root);
    impl_->name = ResolveName(reader, doc.root, doc.source_name);
    if (const toml::node* n = doc.sweep.get("sweep")) {
      reader.Table("sweep", *n);
      impl_->has_sweep = true;
    }
  } catch (const InputError&) {
    impl_->whole_only = true;
  }
}

PointResolver::~PointResolver() = default;

PointResolver::Counts PointResolver::counts() const {
  return {impl_->resolved.load(), impl_->reused.load(), impl_->whole.load()};
}

ExperimentConfig PointResolver::Resolve(const std::vector<std::string>& sweep_point,
                                        std::string* params_json) const {
  const Impl& impl = *impl_;
  auto whole = [&] {
    impl.whole.fetch_add(1, std::memory_order_relaxed);
    ExperimentConfig config = impl.document.Resolve(impl.registry, sweep_point);
    if (params_json != nullptr) *params_json = config.ParamsJson();
    return config;
  };
  if (impl.whole_only) return whole();
  std::vector<const std::string*> groups[kPointSectionCount];
  for (const std::string& o : sweep_point) {
    const size_t index = PointSectionOf(o);
    if (index == kPointSectionCount) return whole();
    groups[index].push_back(&o);
  }
  std::shared_ptr<const ResolvedSection> sections[kPointSectionCount];
  for (size_t i = 0; i < kPointSectionCount; ++i) {
    sections[i] = impl.Section(i, groups[i]);
    if (sections[i] == nullptr) return whole();
  }
  const ConfigDocument::Impl& doc = *impl.document.impl_;
  ExperimentConfig config;
  config.name = impl.name;
  config.source_path = doc.source_name;
  config.overrides = doc.overrides;
  config.world = *sections[0]->plugin;
  config.controller = *sections[1]->plugin;
  config.solver = sections[2]->plugin;
  config.controller_b = sections[6]->plugin;
  const ResolvedSection& instance = *sections[3];
  const ResolvedSection& scene = *sections[4];
  // [instance] or a [scene] payload, not both: else the whole document says which is wrong.
  if (instance.has_instance == scene.scene.has_payload()) return whole();
  // An [instance] that places the ladder with a template, or one that does not without.
  if (instance.has_instance && instance.instance.placed == scene.scene.has_template()) {
    return whole();
  }
  config.has_instance = instance.has_instance;
  config.instance = instance.instance;
  config.instance_params = instance.params;
  config.instance_location = instance.location;
  config.scene = scene.scene;
  config.scene_params = scene.params;
  config.run = sections[5]->run;
  config.run_params = sections[5]->params;
  config.has_sweep = impl.has_sweep;
  if (params_json != nullptr) {
    *params_json = JoinParamsJson(sections[0]->json, sections[1]->json,
                                  sections[6]->plugin ? &sections[6]->json : nullptr,
                                  sections[2]->plugin ? &sections[2]->json : nullptr,
                                  instance.has_instance ? &instance.json : nullptr,
                                  scene.scene.given ? &scene.json : nullptr, sections[5]->json);
  }
  return config;
}

ExperimentConfig ParseConfig(const std::string& text, const std::string& source_name,
                             const std::vector<std::string>& overrides,
                             const PluginRegistry& registry,
                             const std::vector<std::string>& sweep_point) {
  ExperimentConfig config =
      ConfigDocument(text, source_name, overrides).Resolve(registry, sweep_point);
  config.text = text;
  return config;
}

void CheckRecordable(const RunSettings& run) {
  if (run.max_steps <= run.max_recorded_steps) return;
  throw InputError(
      "[run] record selects a run that may take run.max_steps = " + std::to_string(run.max_steps) +
      " steps, more than run.max_recorded_steps = " + std::to_string(run.max_recorded_steps) +
      " (a recorded run keeps every state, about 100 bytes each in memory and in "
      "the DB); raise run.max_recorded_steps, lower run.max_steps, or record fewer "
      "runs");
}

std::string ReadConfigText(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("cannot read config file '" + path +
                     "': it is a folder; give the path of a .toml file");
  }
  // O_NONBLOCK: opening a named pipe must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError("cannot read config file '" + path + "': " + std::strerror(errno) +
                     "; check the path");
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const char* kind = S_ISCHR(st.st_mode)    ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISFIFO(st.st_mode) ? "a pipe"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw InputError("cannot read config file '" + path + "': it is " + kind +
                     ", not a regular file; give the path of a .toml file");
  }
  const std::string too_large = "cannot read config file '" + path +
                                "': it is larger than the limit of " +
                                std::to_string(kMaxConfigFileBytes >> 20) +
                                " MiB for a config; write long lists of sweep values as ranges "
                                "{from, to, step}, or split the sweep into several configs";
  if (static_cast<uint64_t>(st.st_size) > kMaxConfigFileBytes) throw InputError(too_large);
  // Read up to one byte past the limit whatever the size said: a file may grow while it is read.
  std::string text;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      throw InputError("cannot read config file '" + path + "': " + std::strerror(errno) +
                       "; check the file");
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
    if (text.size() > kMaxConfigFileBytes) throw InputError(too_large);
  }
  return text;
}

ExperimentConfig LoadConfig(const std::string& path, const std::vector<std::string>& overrides,
                            const PluginRegistry& registry) {
  return ParseConfig(ReadConfigText(path), path, overrides, registry);
}

PluginChoice ResolvePluginArguments(const std::string& section, ladder_kind kind,
                                    const std::string& name,
                                    const std::vector<std::string>& key_values,
                                    const PluginRegistry& registry) {
  toml::table root;
  toml::table table;
  table.insert("plugin", name);
  root.insert(section, std::move(table));
  std::set<std::string> overridden;
  for (const std::string& kv : key_values) {
    ApplyOverride(root, kv, &overridden, "--param", section + ".");
  }
  // Messages about the plugin name point at the --<section> flag, about parameters at --param.
  const ConfigReader reader("--" + section, overridden, "--param");
  return reader.Plugin(root, section, kind, registry);
}

const std::vector<EngineKey>& EngineKeys() {
  using Shape = EngineKeyShape;
  constexpr double kTiny = std::numeric_limits<double>::denorm_min();  // the least double > 0
  constexpr long long kInt64Max = std::numeric_limits<int64_t>::max();
  static const std::vector<EngineKey> keys = {
      {"",
       StringParam("name", "",
                   "the experiment's name; it names the default results DB results/<name>.db, so "
                   "a plain name without '/'"),
       "the file's name without its extension", Shape::kValue, InParams::kNever},
      {"", StringParam("description", "", "free text, checked to be a string, otherwise unused"),
       "no description", Shape::kValue, InParams::kNever},
      {"instance",
       DoubleParam("ladder_length", 100.0, kMinMagnitude, kMaxMagnitude,
                   "l: the ladder's length (paper: 100; the range keeps a run's arithmetic from "
                   "overflowing)")},
      {"instance",
       DoubleParam("robot_radius", 10.0, 0.0, kMaxMagnitude, "r: each robot's radius (paper: 10)")},
      {"instance",
       DoubleParam("max_speed", 1.0, kMinMagnitude, kMaxMagnitude,
                   "v: each robot's largest speed (paper: 1; the range keeps a run's arithmetic "
                   "from overflowing)")},
      {"instance",
       DoubleParam("max_speed_a", 1.0, kMinMagnitude, kMaxMagnitude,
                   "v_A: robot A's largest speed (docs/capabilities.md); unequal speeds make the "
                   "instance a scene of robots of different capabilities"),
       "instance.max_speed"},
      {"instance",
       DoubleParam("max_speed_b", 1.0, kMinMagnitude, kMaxMagnitude,
                   "v_B: robot B's largest speed (docs/capabilities.md)"),
       "instance.max_speed"},
      {"instance",
       DoubleParam("L", 0.0, 0.0, kInfinity,
                   "the paper's family, with alpha_deg: the distance B travels, at most a million "
                   "ladder lengths"),
       "give the explicit points instead"},
      {"instance",
       DoubleParam("alpha_deg", 0.0, 0.0, 180.0,
                   "the paper's family, with L: alpha in degrees, beta = 180 - alpha (the paper "
                   "uses 0 < alpha <= 90)"),
       "give the explicit points instead"},
      {"instance", DoubleParam("a_start", 0.0, -kInfinity, kInfinity, "robot A's start [x, y]"),
       "give L and alpha_deg instead", Shape::kPoint},
      {"instance", DoubleParam("b_start", 0.0, -kInfinity, kInfinity, "robot B's start [x, y]"),
       "give L and alpha_deg instead", Shape::kPoint},
      {"instance", DoubleParam("a_goal", 0.0, -kInfinity, kInfinity, "robot A's goal [x, y]"),
       "give L and alpha_deg instead", Shape::kPoint},
      {"instance", DoubleParam("b_goal", 0.0, -kInfinity, kInfinity, "robot B's goal [x, y]"),
       "give L and alpha_deg instead", Shape::kPoint},
      // [scene] (docs/scenes.md): the general instance, or obstacles for the paper's.
      {"scene",
       StringParam("template", "",
                   "a template of the scene library (docs/scenes.md): corridor-corner, doorway, "
                   "two-rooms, random-polygons, maze; it makes the obstacles, bounds, start and "
                   "goal from its own keys (ladder keys lists them)"),
       "no template"},
      {"scene",
       StringParam("file", "",
                   "a scene file (TOML) whose obstacles and bounds the scene uses unless [scene] "
                   "gives its own; relative to the config's folder; its SHA-256 is stored"),
       "no scene file"},
      {"scene",
       DoubleParam("payload", 0.0, -kInfinity, kInfinity,
                   "the payload's attachment points in its own frame, one per robot, in order "
                   "around it: [[x, y], ...] (2: a segment; 3 or more: a simple polygon)"),
       "the paper's instance of [instance], or polygon_sides", Shape::kPoints},
      {"scene",
       IntParam("polygon_sides", 3, 2, 1024,
                "a regular polygon payload of this many attachment points (2: a segment)"),
       "payload gives the points"},
      {"scene",
       DoubleParam("polygon_radius", 1.0, kMinMagnitude, kMaxMagnitude,
                   "the regular polygon's circumradius; point i at angle 360 i / sides degrees"),
       "payload gives the points"},
      {"scene",
       DoubleParam("start", 0.0, -kInfinity, kInfinity,
                   "the payload's start pose [x, y, theta_deg]: robot i starts at its point placed "
                   "by it"),
       "start_points", Shape::kPose},
      {"scene",
       DoubleParam("goal", 0.0, -kInfinity, kInfinity, "the payload's goal pose [x, y, theta_deg]"),
       "goal_points", Shape::kPose},
      {"scene",
       DoubleParam("start_points", 0.0, -kInfinity, kInfinity,
                   "each robot's start [[x, y], ...], a rigid image of the payload (to 1e-6 of "
                   "its diameter)"),
       "start", Shape::kPoints},
      {"scene",
       DoubleParam("goal_points", 0.0, -kInfinity, kInfinity,
                   "each robot's goal [[x, y], ...], a rigid image of the payload"),
       "goal", Shape::kPoints},
      // In params only when set: [instance] gives the paper's robots when [scene] has no payload.
      {"scene",
       DoubleParam("max_speed", 1.0, kMinMagnitude, kMaxMagnitude,
                   "v_i of every robot that max_speeds does not set"),
       nullptr, Shape::kValue, InParams::kUnlessDefault},
      {"scene",
       DoubleParam("robot_radius", 10.0, 0.0, kMaxMagnitude,
                   "r_i of every robot that robot_radii does not set"),
       nullptr, Shape::kValue, InParams::kUnlessDefault},
      {"scene",
       DoubleParam("max_accel", 1.0, kMinMagnitude, kMaxMagnitude,
                   "a_i of every robot that max_accels does not set, for worlds that use it"),
       "unbounded"},
      {"scene",
       DoubleParam("max_speeds", 1.0, kMinMagnitude, kMaxMagnitude,
                   "each robot's max speed [v_0, v_1, ...]"),
       "max_speed for every robot", Shape::kNumbers},
      {"scene",
       DoubleParam("robot_radii", 10.0, 0.0, kMaxMagnitude, "each robot's radius [r_0, ...]"),
       "robot_radius for every robot", Shape::kNumbers},
      {"scene",
       DoubleParam("max_accels", 1.0, kMinMagnitude, kMaxMagnitude,
                   "each robot's max acceleration [a_0, ...]"),
       "max_accel for every robot", Shape::kNumbers},
      {"scene",
       DoubleParam("obstacles", 0.0, -kInfinity, kInfinity,
                   "static obstacles, each a simple polygon [[x, y], ...]: [[[x, y], ...], ...]"),
       "none (or the scene file's)", Shape::kPolygons},
      {"scene",
       DoubleParam(
           "bounds", 0.0, -kInfinity, kInfinity,
           "the workspace [[x_min, y_min], [x_max, y_max]]: robots and payload stay inside"),
       "the whole plane (or the scene file's)", Shape::kPoints},
      {"scene", DoubleParam("contact_tolerance", 1e-9, 0.0, kMaxMagnitude,
                            "overlap up to this depth (world units) is contact, not collision")},
      {"run",
       DoubleParam("tolerance", 0.5, kTiny, kMaxMagnitude,
                   "epsilon of the arrival test |g_R - p_R| <= epsilon for both robots (> 0, and "
                   "at most 1e100 so that its square cannot overflow)")},
      {"run", IntParam("max_steps", 100000, 0, 1'000'000'000'000LL,
                       "a run that has not arrived after this many steps ends with timeout")},
      {"run",
       DoubleParam("dt", 1.0, kMinMagnitude, kMaxMagnitude,
                   "the control period: positions advance by w * dt (the range keeps a run's "
                   "arithmetic from overflowing: rescale the units beyond it)")},
      {"run",
       StringParam("record", "none",
                   "which runs of the results DB keep their trajectories: \"none\", \"all\" or a "
                   "filter such as instance.L == 200")},
      // The limits of the engine are not parameters of a run; max_wall_s is in params only when
      // set, so that the rows of configs without it keep their params_json.
      {"run",
       IntParam("max_points", kDefaultMaxPoints, 1, kInt64Max,
                "a sweep with more points is refused before anything runs"),
       nullptr, Shape::kValue, InParams::kNever},
      {"run",
       DoubleParam("max_wall_s", 0.0, 0.0, kInfinity,
                   "wall-clock seconds one run may take before it ends with timeout (0: no "
                   "limit)"),
       nullptr, Shape::kValue, InParams::kUnlessDefault},
      {"run",
       IntParam("max_recorded_steps", 1'000'000, 0, kInt64Max,
                "the largest max_steps of a run that record selects (a recorded run keeps every "
                "state, about 100 bytes each)"),
       nullptr, Shape::kValue, InParams::kNever},
  };
  return keys;
}

std::string EngineKey::DottedName() const {
  return *table == '\0' ? std::string(param.spec.name) : std::string(table) + "." + param.spec.name;
}

std::string EngineKey::TypeName() const {
  switch (shape) {
    case EngineKeyShape::kPoint:
      return "point";
    case EngineKeyShape::kPoints:
      return "points";
    case EngineKeyShape::kPolygons:
      return "polygons";
    case EngineKeyShape::kNumbers:
      return "numbers";
    case EngineKeyShape::kPose:
      return "pose";
    case EngineKeyShape::kValue:
      break;
  }
  return ParamTypeName(param.spec.type);
}

std::string RangeText(const ladder_param_spec& spec) {
  if (spec.type == LADDER_PARAM_INT) {
    return "[" + IntText(spec.min_value) + ", " + IntText(spec.max_value) + "]";
  }
  if (spec.type == LADDER_PARAM_DOUBLE) {
    return "[" + FormatNumber(spec.min_value) + ", " + FormatNumber(spec.max_value) + "]";
  }
  return "";
}

uint64_t ConfigMaxPoints(const toml::table& root, const std::string& source_name, uint64_t absent,
                         const std::vector<std::string>& overrides) {
  // The last --set of run.max_points wins over the file, as in a resolved config. Only that
  // override is applied (to a table of its own), so the file's nodes keep their positions.
  std::optional<std::string> set;
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq != std::string::npos && Trim(std::string_view(o).substr(0, eq)) == "run.max_points") {
      set = o;
    }
  }
  if (set) {
    toml::table overridden;
    std::set<std::string> keys;
    ApplyOverride(overridden, *set, &keys);
    const ConfigReader reader(source_name, keys);
    const toml::node* node = overridden.at_path("run.max_points").node();
    return static_cast<uint64_t>(reader.ResolveEngineKey("run", "max_points", *node).integer);
  }
  const toml::node* run = root.get("run");
  const toml::node* node =
      run != nullptr && run->is_table() ? run->as_table()->get("max_points") : nullptr;
  if (node == nullptr) return absent;
  const ConfigReader reader(source_name, {});
  // At least 1 (its declared range), so the cast keeps the value.
  return static_cast<uint64_t>(reader.ResolveEngineKey("run", "max_points", *node).integer);
}

std::string ExperimentConfig::ParamsJson() const {
  const std::string solver_json = solver ? solver->params.dump() : std::string();
  const std::string controller_b_json = controller_b ? controller_b->params.dump() : std::string();
  const std::string instance_json = instance_params.dump();
  const std::string scene_json = scene_params.dump();
  return JoinParamsJson(world.params.dump(), controller.params.dump(),
                        controller_b ? &controller_b_json : nullptr,
                        solver ? &solver_json : nullptr, has_instance ? &instance_json : nullptr,
                        scene.given ? &scene_json : nullptr, RunJsonWithoutRecord(run_params));
}

std::string ExperimentConfig::ControllerName() const {
  std::string name(controller.plugin->name());
  if (controller_b) name += "+" + std::string(controller_b->plugin->name());
  return name;
}

const nlohmann::ordered_json* ExperimentConfig::Table(std::string_view name) const {
  if (name == "world") return &world.params;
  if (name == "controller") return &controller.params;
  if (name == "controller_b") return controller_b ? &controller_b->params : nullptr;
  if (name == "solver") return solver ? &solver->params : nullptr;
  if (name == "instance") return has_instance ? &instance_params : nullptr;
  if (name == "scene") return scene.given ? &scene_params : nullptr;
  if (name == "run") return &run_params;
  return nullptr;
}

nlohmann::ordered_json ExperimentConfig::ResolvedJson() const {
  nlohmann::ordered_json j;
  j["world"] = world.params;
  j["controller"] = controller.params;
  if (controller_b) j["controller_b"] = controller_b->params;
  if (solver) j["solver"] = solver->params;
  if (has_instance) j["instance"] = instance_params;
  if (scene.given) j["scene"] = scene_params;
  j["run"] = run_params;
  return j;
}

}  // namespace ladder
