#include "config.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <unordered_map>

#include "error.h"
#include "text.h"
#include "toml_document.h"

namespace ladder {
namespace {

const std::vector<std::string> kTopLevelKeys = {"name",   "description", "world", "controller",
                                                "solver", "instance",    "run",   "sweep"};
const std::vector<std::string> kInstanceKeys = {
    "ladder_length", "robot_radius", "max_speed", "L",     "alpha_deg",
    "a_start",       "b_start",      "a_goal",    "b_goal"};
const std::vector<std::string> kRunKeys = {
    "tolerance", "max_steps", "dt", "record", "max_points", "max_wall_s", "max_recorded_steps"};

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

std::string DescribeSpec(const ladder_param_spec& p, const char* default_text) {
  std::string out = std::string(p.name) + " (" + ParamTypeName(p.type);
  if (p.type == LADDER_PARAM_STRING) {
    out += std::string(", default \"") + (default_text != nullptr ? default_text : "") + "\"";
  } else if (p.type == LADDER_PARAM_BOOL) {
    out += std::string(", default ") + (p.default_value != 0.0 ? "true" : "false");
  } else {
    out += ", default " + FormatNumber(p.default_value) + ", range [" + FormatNumber(p.min_value) +
           ", " + FormatNumber(p.max_value) + "]";
  }
  return out + ")";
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
      if (key == entry.first || key.rfind(entry.first + ".", 0) == 0) return true;
    }
    return false;
  }

  std::string Where(const std::string& key, const toml::node* node) const {
    // A value set by a sweep point is where its axis is in the file; the key may lie inside a
    // swept table (controller.s of a swept controller).
    for (const auto& [axis, where] : swept_) {
      if (key == axis || key.rfind(axis + ".", 0) == 0) return where;
    }
    if (overridden_.count(key) > 0) return override_flag_ + " " + key;
    if (const toml::source_position* begin = Begin(node)) {
      return source_ + ":" + std::to_string(begin->line) + ":" + std::to_string(begin->column);
    }
    return source_;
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

  void RefuseUnknownKeys(const std::string& section, const toml::table& table,
                         const std::vector<std::string>& known) const {
    for (auto&& [k, v] : table) {
      const std::string key(k.str());
      if (!Contains(known, key)) {
        const std::string full = section.empty() ? key : section + "." + key;
        const std::string where =
            overridden_.count(full) > 0 || Swept(full) || k.source().begin.line == 0
                ? Where(full, &v)
                : TomlLocation(source_, k.source().begin);
        throw InputError(
            where + ": " + "unknown key '" + full + "'; the keys allowed " +
            (section.empty() ? std::string("at the top level") : "in [" + section + "]") +
            " are: " + Join(known, ", "));
      }
    }
  }

  double ParamValue(const std::string& key, const toml::node& node, const ladder_param_spec& spec,
                    const std::string& allowed) const {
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
    if (v < spec.min_value || v > spec.max_value) {
      Fail(key, &node,
           key + " = " + FormatNumber(v) + " is out of range; " + allowed + " — " + spec.doc);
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
    const std::string owner = std::string(KindName(kind)) + " '" + name + "'";
    std::vector<std::string> declared;
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      declared.push_back(DescribeSpec(info.table->params[i], info.DefaultText(i)));
    }
    for (auto&& [k, v] : table) {
      const std::string key(k.str());
      if (key == "plugin") continue;
      if (info.FindParam(key) == nullptr) {
        Fail(section + "." + key, &v,
             "unknown parameter '" + key + "' for " + owner + "; " +
                 (declared.empty() ? std::string("it has no parameters")
                                   : "its parameters are: " + Join(declared, "; ")));
      }
    }
    choice.params["plugin"] = name;
    choice.values.texts.resize(info.table->param_count);
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      const ladder_param_spec& spec = info.table->params[i];
      const std::string key = section + "." + spec.name;
      const toml::node* value = table.get(spec.name);
      const std::string allowed = owner + " declares " + declared[i];
      if (spec.type == LADDER_PARAM_STRING) {
        std::string text = info.DefaultText(i);
        if (value != nullptr) text = TextValue(key, *value, allowed);
        choice.values.numbers.push_back(0.0);
        choice.params[spec.name] = text;
        choice.values.texts[i] = std::move(text);
        continue;
      }
      const double v =
          value == nullptr ? spec.default_value : ParamValue(key, *value, spec, allowed);
      choice.values.numbers.push_back(v);
      if (spec.type == LADDER_PARAM_BOOL) {
        choice.params[spec.name] = v != 0.0;
      } else if (spec.type == LADDER_PARAM_INT) {
        choice.params[spec.name] = static_cast<int64_t>(v);
      } else {
        choice.params[spec.name] = v;
      }
    }
    return choice;
  }

  InstanceSpec Instance(const toml::table& root) const {
    const toml::node* node = root.get("instance");
    if (node == nullptr) {
      Fail("instance", nullptr,
           "missing [instance]: give L and alpha_deg (the paper's family) or the explicit points "
           "a_start, b_start, a_goal, b_goal");
    }
    const toml::table& table = Table("instance", *node);
    RefuseUnknownKeys("instance", table, kInstanceKeys);
    InstanceSpec spec;
    auto number = [&](const char* key, double* out) {
      if (const toml::node* n = table.get(key)) *out = Number(std::string("instance.") + key, *n);
    };
    number("ladder_length", &spec.ladder_length);
    number("robot_radius", &spec.robot_radius);
    number("max_speed", &spec.max_speed);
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
      number("L", &spec.L);
      number("alpha_deg", &spec.alpha_deg);
    } else if (any_point) {
      spec.paper_family = false;
      Vec2* outs[] = {&spec.a_start, &spec.b_start, &spec.a_goal, &spec.b_goal};
      for (int i = 0; i < 4; ++i) {
        const toml::node* p = table.get(point_keys[i]);
        if (p == nullptr) {
          Fail("instance", node,
               std::string("[instance] gives explicit points but no ") + point_keys[i] +
                   "; give all of a_start, b_start, a_goal, b_goal as [x, y]");
        }
        *outs[i] = Point(std::string("instance.") + point_keys[i], *p);
      }
    } else {
      Fail("instance", node,
           "[instance] describes no instance: give L and alpha_deg (the paper's family) or "
           "a_start, b_start, a_goal, b_goal");
    }
    return spec;
  }

  RunSettings Run(const toml::table& root) const {
    RunSettings run;
    const toml::node* node = root.get("run");
    if (node == nullptr) return run;
    const toml::table& table = Table("run", *node);
    RefuseUnknownKeys("run", table, kRunKeys);
    if (const toml::node* n = table.get("tolerance")) {
      run.tolerance = Number("run.tolerance", *n);
      if (run.tolerance <= 0.0) Fail("run.tolerance", n, "run.tolerance must be > 0");
      // Its square is the arrival test's bound: beyond 1e154 it is infinite and every run
      // "arrives" at step 0.
      if (run.tolerance > kMaxMagnitude) {
        Fail("run.tolerance", n,
             "run.tolerance = " + FormatNumber(run.tolerance) + " is too large: at most " +
                 FormatNumber(kMaxMagnitude) + ", so that the arrival test cannot overflow");
      }
    }
    if (const toml::node* n = table.get("dt")) {
      run.dt = Number("run.dt", *n);
      if (run.dt <= 0.0) Fail("run.dt", n, "run.dt must be > 0");
    }
    if (const toml::node* n = table.get("max_steps")) {
      if (!n->is_integer()) {
        Fail("run.max_steps", n, "run.max_steps must be an integer, not " + Describe(*n));
      }
      run.max_steps = n->value<int64_t>().value();
      if (run.max_steps < 0 || run.max_steps > 1'000'000'000'000LL) {
        Fail("run.max_steps", n, "run.max_steps must be in [0, 1e12]");
      }
    }
    if (const toml::node* n = table.get("max_points")) {
      if (!n->is_integer() || n->value<int64_t>().value() < 1) {
        Fail("run.max_points", n, "run.max_points must be an integer >= 1");
      }
      run.max_points = n->value<int64_t>().value();
    }
    if (const toml::node* n = table.get("max_wall_s")) {
      run.max_wall_s = Number("run.max_wall_s", *n);
      if (run.max_wall_s < 0.0) {
        Fail("run.max_wall_s", n,
             "run.max_wall_s must be >= 0 (seconds of wall-clock time per run; 0: no limit)");
      }
    }
    if (const toml::node* n = table.get("max_recorded_steps")) {
      if (!n->is_integer() || n->value<int64_t>().value() < 0) {
        Fail("run.max_recorded_steps", n,
             "run.max_recorded_steps must be an integer >= 0, not " + Describe(*n));
      }
      run.max_recorded_steps = n->value<int64_t>().value();
    }
    if (const toml::node* n = table.get("record")) {
      run.record = String("run.record", *n);
      if (run.record.empty()) {
        Fail("run.record", n, "run.record must be \"none\", \"all\" or a filter, not empty");
      }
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
  std::map<std::string, std::string> swept;
  if (!sweep_point.empty()) {
    const toml::table* sweep = doc.sweep["sweep"].as_table();
    std::set<std::string> keys;
    for (const std::string& o : sweep_point) ApplyOverride(root, o, &keys, "[sweep]");
    for (const std::string& key : keys) {
      const toml::node* axis = sweep != nullptr ? sweep->get(key) : nullptr;
      swept[key] = axis != nullptr && axis->source().begin.line > 0
                       ? TomlLocation(source_name, axis->source().begin)
                       : "[sweep] " + key;
    }
  }
  Origins origins;
  MapOrigins(root, doc.root, &origins);

  const ConfigReader reader(source_name, doc.overridden, "--set", swept, &origins);
  reader.RefuseUnknownKeys("", root, kTopLevelKeys);

  ExperimentConfig config;
  config.source_path = source_name;
  config.overrides = doc.overrides;
  if (const toml::node* n = root.get("name")) {
    config.name = reader.String("name", *n);
    // It names the default results DB, results/<name>.db: a plain file name only.
    if (config.name.find('\0') != std::string::npos) {
      reader.Fail("name", n,
                  "name = \"" + Printable(config.name) +
                      "\" contains a NUL character, which would cut the default results DB "
                      "results/<name>.db short; give a plain name (e.g. name = \"small\")");
    }
    if (config.name.empty() || config.name == "." || config.name == ".." ||
        config.name.find('/') != std::string::npos) {
      reader.Fail("name", n,
                  "name = \"" + config.name +
                      "\" cannot name the default results DB results/<name>.db; give a plain "
                      "name without '/' (e.g. name = \"small\")");
    }
  } else {
    const size_t slash = source_name.find_last_of('/');
    std::string stem = slash == std::string::npos ? source_name : source_name.substr(slash + 1);
    const size_t dot = stem.rfind('.');
    config.name = dot == std::string::npos || dot == 0 ? stem : stem.substr(0, dot);
  }
  if (const toml::node* n = root.get("description")) reader.String("description", *n);

  for (const char* section : {"world", "controller"}) {
    if (!root.contains(section)) {
      reader.Fail(section, nullptr,
                  std::string("missing [") + section + "] section; add [" + section +
                      "] with plugin = \"<name>\" (see 'ladder plugins')");
    }
  }
  config.world = reader.Plugin(root, "world", LADDER_KIND_WORLD, registry);
  config.controller = reader.Plugin(root, "controller", LADDER_KIND_CONTROLLER, registry);
  if (root.contains("solver")) {
    config.solver = reader.Plugin(root, "solver", LADDER_KIND_SOLVER, registry);
  }
  config.instance = reader.Instance(root);
  config.instance_location = reader.Where("instance", root.get("instance"));
  config.run = reader.Run(root);
  if (const toml::node* n = doc.sweep.get("sweep")) {
    reader.Table("sweep", *n);
    config.has_sweep = true;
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

nlohmann::ordered_json ExperimentConfig::ResolvedJson() const {
  nlohmann::ordered_json j;
  j["world"] = world.params;
  j["controller"] = controller.params;
  if (solver) j["solver"] = solver->params;
  nlohmann::ordered_json inst;
  inst["ladder_length"] = instance.ladder_length;
  inst["robot_radius"] = instance.robot_radius;
  inst["max_speed"] = instance.max_speed;
  if (instance.paper_family) {
    inst["L"] = instance.L;
    inst["alpha_deg"] = instance.alpha_deg;
  } else {
    auto point = [](const Vec2& p) { return nlohmann::ordered_json::array({p.x(), p.y()}); };
    inst["a_start"] = point(instance.a_start);
    inst["b_start"] = point(instance.b_start);
    inst["a_goal"] = point(instance.a_goal);
    inst["b_goal"] = point(instance.b_goal);
  }
  j["instance"] = inst;
  j["run"] = {{"tolerance", run.tolerance},
              {"max_steps", run.max_steps},
              {"dt", run.dt},
              {"record", run.record}};
  // Only when set, so that the rows of configs without it keep their params_json.
  if (run.max_wall_s > 0.0) j["run"]["max_wall_s"] = run.max_wall_s;
  return j;
}

}  // namespace ladder
