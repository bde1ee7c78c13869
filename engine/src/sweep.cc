#include "sweep.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <toml++/toml.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string_view>
#include <unordered_set>

#include "error.h"
#include "record_filter.h"
#include "sweep_runner.h"
#include "text.h"
#include "toml_document.h"

namespace ladder {
namespace {

// A TOML basic string: quotes and backslashes escaped, and every control character too (TOML
// refuses them raw, and --set would then take the text for a bare string, quotes included).
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      static const char* kHex = "0123456789ABCDEF";
      out += "\\u00";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// FormatNumber's text of a float, which is TOML's too, except that FormatNumber writes a float of
// 2^63 or more without a fraction or an exponent ("12345678901234567168"): TOML reads that as an
// integer too large to hold, so --set would take it for a bare string. Those get ".0".
// -0.0 is 0: the two are equal, so they are one point (and one value of an axis).
std::string CanonicalFloat(double v) {
  std::string text = FormatNumber(v == 0.0 ? 0.0 : v);
  if (text.find_first_not_of("-0123456789") == std::string::npos) {
    int64_t integer = 0;
    if (std::from_chars(text.data(), text.data() + text.size(), integer).ec != std::errc()) {
      text += ".0";
    }
  }
  return text;
}

// TOML text of a value that reads back as the same value, with numbers in their shortest form
// (integers and floats alike) and table keys sorted, so that equal values give equal text.
std::string Canonical(const toml::node& node, const std::string& where) {
  if (auto s = node.as_string()) return Quote(s->get());
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto f = node.as_floating_point()) return CanonicalFloat(f->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (auto a = node.as_array()) {
    std::vector<std::string> parts;
    for (const toml::node& e : *a) parts.push_back(Canonical(e, where));
    return "[" + Join(parts, ", ") + "]";
  }
  if (auto t = node.as_table()) {
    std::vector<std::string> parts;
    for (auto&& [k, v] : *t) {  // toml++ keeps table keys sorted
      const std::string key(k.str());
      parts.push_back((IsIdentifier(key) ? key : Quote(key)) + " = " + Canonical(v, where));
    }
    return "{" + Join(parts, ", ") + "}";
  }
  throw InputError(where + ": dates and times cannot be swept");
}

std::string Location(const std::string& source, const toml::node& node) {
  return TomlLocation(source, node.source().begin);
}

double RangeNumber(const toml::table& range, const char* name, const std::string& where) {
  const toml::node* n = range.get(name);
  if (n == nullptr || !n->is_number()) {
    throw InputError(where +
                     ": a range needs numbers from, to and step, e.g. { from = 200, "
                     "to = 1600, step = 200 }; '" +
                     name + "' is " + (n == nullptr ? "missing" : "not a number"));
  }
  const double v = NumberValue(*n);
  if (!std::isfinite(v)) {
    throw InputError(where + ": range " + name + " = " + FormatNumber(v) + " is not finite");
  }
  return v;
}

// from, from + step, ..., up to and including `to` (within a millionth of a step). A range of more
// than `most` values throws `too_many` before any value is made (a billion would not fit in
// memory).
std::vector<std::string> RangeValues(const toml::table& range, const std::string& where,
                                     uint64_t most, const InputError& too_many) {
  for (auto&& [k, v] : range) {
    const std::string key(k.str());
    if (key != "from" && key != "to" && key != "step") {
      throw InputError(where + ": unknown key '" + key + "' in a range; use from, to, step");
    }
  }
  const double from = RangeNumber(range, "from", where);
  const double to = RangeNumber(range, "to", where);
  const double step = RangeNumber(range, "step", where);
  if (step == 0.0) throw InputError(where + ": the range's step is 0; give a step != 0");
  if ((to - from) / step < 0.0) {
    throw InputError(where + ": the range from " + FormatNumber(from) + " to " + FormatNumber(to) +
                     " with step " + FormatNumber(step) +
                     " is empty (the step has the wrong sign)");
  }
  const double span = (to - from) / step;
  if (span > 1e9) throw InputError(where + ": the range has more than a billion values");
  const auto count = static_cast<uint64_t>(std::floor(span + 1e-6)) + 1;
  if (count > most) throw too_many;
  std::vector<std::string> values;
  values.reserve(count);
  for (uint64_t i = 0; i < count; ++i) {
    double v = from + static_cast<double>(i) * step;
    if (i + 1 == count && std::abs(v - to) <= 1e-6 * std::abs(step)) v = to;
    values.push_back(CanonicalFloat(v));
  }
  return values;
}

// One axis of a sweep, `key` with the values of `v` (a list, or a range table), `where` naming it
// in messages; a range of more than `most` values throws `too_many`.
SweepAxis ReadAxis(const std::string& key, const toml::node& v, const std::string& where,
                   uint64_t most, const InputError& too_many) {
  SweepAxis axis;
  axis.key = key;
  for (const std::string& part : Split(axis.key, '.')) {
    if (part.empty()) throw InputError(where + " is not a dotted config key");
  }
  if (const toml::array* list = v.as_array()) {
    if (list->empty()) throw InputError(where + " has an empty list of values");
    for (const toml::node& value : *list) axis.values.push_back(Canonical(value, where));
  } else if (const toml::table* range = v.as_table()) {
    axis.values = RangeValues(*range, where, most, too_many);
  } else {
    throw InputError(where +
                     " must be a list [a, b, ...], a range {from, to, step} or a list "
                     "of tables, not a single value (use --set for that)");
  }
  if (axis.values.size() > most) throw too_many;
  // In a hash set: comparing every pair takes some 18 minutes for a range of a million values.
  std::unordered_set<std::string_view> seen;
  for (const std::string& value : axis.values) {
    if (!seen.insert(value).second) {
      throw InputError(where + " lists the value " + value + " twice");
    }
  }
  return axis;
}

// `text` cut at the commas (or colons) that are outside quotes, brackets and braces.
std::vector<std::string> SplitTopLevel(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  int depth = 0;
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == '\\' && quote == '"' && i + 1 < text.size()) {
        parts.back() += c;
        parts.back() += text[++i];
        continue;
      }
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == separator && depth == 0) {
      parts.emplace_back();
      continue;
    }
    parts.back() += c;
  }
  return parts;
}

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") + 1 - begin);
}

// A --sweep argument, KEY=VALUES: a range FROM:TO:STEP, or a list of values separated by commas,
// each TOML (a number, true, "text", { plugin = "alg1" }) or else a bare word taken as text.
SweepAxis CommandLineAxis(const std::string& arg, uint64_t most, const InputError& too_many) {
  const std::string where = "--sweep '" + arg + "'";
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where +
                     ": give KEY=VALUES, a range FROM:TO:STEP or a list A,B,...: e.g. --sweep "
                     "instance.alpha_deg=1:90:1 or --sweep controller.c=0,0.5,1");
  }
  const std::string key = Trim(arg.substr(0, eq)), values = Trim(arg.substr(eq + 1));
  if (values.empty()) {
    throw InputError(where + ": no values after '='; give a range FROM:TO:STEP or a list A,B,...");
  }
  const std::vector<std::string> items = SplitTopLevel(values, ',');
  const std::vector<std::string> bounds = SplitTopLevel(values, ':');
  std::string toml_text;
  if (items.size() == 1 && bounds.size() > 1) {
    if (bounds.size() != 3) {
      throw InputError(where + ": a range is FROM:TO:STEP, three numbers, e.g. 1:90:1; this one " +
                       "has " + std::to_string(bounds.size()) + " parts");
    }
    const char* names[] = {"from", "to", "step"};
    toml::table range;
    for (size_t i = 0; i < 3; ++i) {
      const std::string part = Trim(bounds[i]);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
      if (part.empty() || ec != std::errc() || end != part.data() + part.size()) {
        throw InputError(where + ": the range's " + names[i] + " '" + part +
                         "' is not a number; a range is FROM:TO:STEP, e.g. 1:90:1");
      }
      range.insert(names[i], v);
    }
    return ReadAxis(key, range, where, most, too_many);
  }
  std::vector<std::string> texts;
  for (const std::string& raw : items) {
    const std::string item = Trim(raw);
    if (item.empty()) {
      throw InputError(where + ": an empty value in the list; separate values by single commas");
    }
    // TOML where the item is one (a number, a boolean, a quoted string, an inline table or
    // array), a string otherwise.
    bool is_toml = false;
    try {
      const toml::table t = toml::parse("v = " + item);
      is_toml = t.size() == 1 && t.contains("v");
    } catch (const toml::parse_error&) {
      is_toml = false;
    }
    texts.push_back(is_toml ? item : Quote(item));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = [" + Join(texts, ", ") + "]");
  } catch (const toml::parse_error& e) {
    throw InputError(where + ": the values do not make a list: " + std::string(e.description()));
  }
  return ReadAxis(key, *parsed.get("v"), where, most, too_many);
}

}  // namespace

SweepPlan SweepPlan::Parse(const std::string& text, const std::string& source_name,
                           uint64_t max_points, const std::vector<std::string>& overrides,
                           const std::vector<std::string>& sweeps) {
  const toml::table root = ParseTomlDocument(text, source_name);
  max_points = ConfigMaxPoints(root, source_name, max_points, overrides);
  const InputError too_many(
      TomlLocation(source_name) + ": the sweep has more than " + std::to_string(max_points) +
      " points; narrow it, split it with --shard, or raise [run] max_points (or --set "
      "run.max_points=N)");
  SweepPlan plan;
  const toml::node* sweep_node = root.get("sweep");
  const toml::table* sweep = sweep_node != nullptr ? sweep_node->as_table() : nullptr;
  if (sweep_node != nullptr && sweep == nullptr) {
    throw InputError(Location(source_name, *sweep_node) + ": [sweep] must be a table");
  }
  // The file's axes, then the command line's: one of those replaces the file's axis of its key.
  // Axes are in key order either way (toml++ keeps a table's keys sorted), so a --sweep gives the
  // points the same axis in [sweep] would.
  std::map<std::string, SweepAxis> axes;
  uint64_t size = 1;
  const auto add = [&](SweepAxis axis) {
    if (const auto it = axes.find(axis.key); it != axes.end()) {
      size /= it->second.values.size();
      axes.erase(it);
    }
    if (size > max_points / axis.values.size()) throw too_many;
    size *= axis.values.size();
    axes.emplace(axis.key, std::move(axis));
  };
  if (sweep != nullptr) {
    for (auto&& [k, v] : *sweep) {
      const std::string key(k.str());
      add(ReadAxis(key, v, Location(source_name, v) + ": sweep key '" + key + "'",
                   max_points / size, too_many));
    }
  }
  for (const std::string& arg : sweeps) add(CommandLineAxis(arg, max_points / size, too_many));
  for (auto& [key, axis] : axes) plan.axes_.push_back(std::move(axis));
  plan.size_ = size;
  if (plan.size_ > max_points) {
    throw InputError(TomlLocation(source_name) + ": the sweep has " + std::to_string(plan.size_) +
                     " points, more than the limit of " + std::to_string(max_points) +
                     "; narrow it, split it with --shard, or raise [run] max_points");
  }
  return plan;
}

std::vector<std::string> SweepPlan::Overrides(uint64_t index) const {
  std::vector<std::string> out(axes_.size());
  for (size_t a = axes_.size(); a-- > 0;) {
    const uint64_t n = axes_[a].values.size();
    out[a] = axes_[a].key + "=" + axes_[a].values[index % n];
    index /= n;
  }
  return out;
}

std::string SweepPlan::PointKey(uint64_t index) const {
  return Join(Overrides(index), "; ");
}

namespace {

// Whether the dotted `key` names a value in `resolved`.
bool HasKey(const nlohmann::ordered_json& resolved, const std::string& key) {
  const nlohmann::ordered_json* node = &resolved;
  size_t begin = 0;
  while (begin <= key.size()) {
    const size_t dot = std::min(key.find('.', begin), key.size());
    if (!node->is_object()) return false;
    const auto it = node->find(key.substr(begin, dot - begin));
    if (it == node->end()) return false;
    node = &*it;
    begin = dot + 1;
  }
  return true;
}

}  // namespace

SweepCheck ValidateSweep(const SweepPlan& plan, const std::string& text,
                         const std::string& source_name, const std::vector<std::string>& overrides,
                         const PluginRegistry& registry, uint64_t exhaustive_limit) {
  return ValidateSweep(plan, ConfigDocument(text, source_name, overrides), registry,
                       exhaustive_limit);
}

SweepCheck ValidateSweep(const SweepPlan& plan, const ConfigDocument& document,
                         const PluginRegistry& registry, uint64_t exhaustive_limit) {
  const std::string& source_name = document.source_name();
  const PointResolver resolver(document, registry);
  auto parse = [&](const std::vector<std::string>& point, const std::string& label) {
    try {
      ExperimentConfig c = resolver.Resolve(point);
      if (c.has_instance && c.instance.placed)
        BuildInstance(c.instance, c.run.dt);  // its message as it always was
      BuildProblem(c);
      // Only a run that may exceed the cap needs its filter evaluated; a malformed filter is
      // reported below, once, for the whole file.
      if (c.run.record != "none" && c.run.max_steps > c.run.max_recorded_steps) {
        bool recorded = false;
        try {
          recorded = RecordFilter::Parse(c.run.record).Matches(c.ResolvedJson());
        } catch (const InputError&) {
        }
        if (recorded && plan.axes().empty()) {
          try {
            CheckRecordable(c.run);
          } catch (const InputError& e) {
            throw InputError(TomlLocation(source_name) + ": " + e.what());
          }
        }
        if (recorded) CheckRecordable(c.run);
      }
      return c;
    } catch (const InputError& e) {
      // A config without [sweep] has one point and nothing to name.
      if (plan.axes().empty()) throw;
      throw InputError("sweep point " + label + ": " + e.what());
    }
  };
  // The first point and every value of every axis: each plugin and each [run] record filter of
  // the sweep appears in one of them. The filters' keys must exist in some point.
  std::map<std::string, std::map<std::string, bool>> filter_keys;
  auto check_sample = [&](const std::vector<std::string>& point, const std::string& label) {
    const ExperimentConfig c = parse(point, label);
    auto [it, is_new] = filter_keys.try_emplace(c.run.record);
    if (is_new) {
      try {
        for (const std::string& key : RecordFilter::Parse(c.run.record).Keys()) {
          it->second[key] = false;
        }
      } catch (const InputError& e) {
        throw InputError(TomlLocation(source_name) + ": " + e.what());
      }
    }
    if (!it->second.empty()) {
      const nlohmann::ordered_json resolved = c.ResolvedJson();
      for (auto& [key, seen] : it->second) seen = seen || HasKey(resolved, key);
    }
  };
  const std::vector<std::string> first = plan.Overrides(0);
  check_sample(first, plan.PointKey(0));
  for (size_t a = 0; a < plan.axes().size(); ++a) {
    for (const std::string& value : plan.axes()[a].values) {
      std::vector<std::string> point = first;
      point[a] = plan.axes()[a].key + "=" + value;
      check_sample(point, Join(point, "; "));
    }
  }
  SweepCheck check;
  uint64_t samples = 1;  // distinct points among those: each axis's first value is the first point
  for (const SweepAxis& axis : plan.axes()) samples += axis.values.size() - 1;
  check.checked = std::min(plan.size(), samples);
  // A point that differs from the first in at most one axis was checked above.
  auto sampled = [&](uint64_t index) {
    int differing = 0;
    for (size_t a = plan.axes().size(); a-- > 0;) {
      const uint64_t values = plan.axes()[a].values.size();
      differing += index % values != 0 ? 1 : 0;
      index /= values;
    }
    return differing <= 1;
  };
  // Then every other point, on all cores; the first bad point in sweep order is the one reported.
  if (plan.size() <= exhaustive_limit) {
    const uint64_t n = plan.size();
    std::atomic<uint64_t> first_bad{n};
    std::mutex mutex;
    std::string message;
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, n, 64),
                      [&](const tbb::blocked_range<uint64_t>& r) {
                        for (uint64_t i = r.begin(); i != r.end() && i < first_bad.load(); ++i) {
                          if (sampled(i)) continue;
                          try {
                            parse(plan.Overrides(i), plan.PointKey(i));
                          } catch (const InputError& e) {
                            const std::lock_guard<std::mutex> lock(mutex);
                            if (i < first_bad.load()) {
                              first_bad = i;
                              message = e.what();
                            }
                          }
                        }
                      });
    if (first_bad.load() < n) throw InputError(message);
    check.checked = n;
    check.every_point = true;
  }
  for (const auto& [filter, keys] : filter_keys) {
    for (const auto& [key, seen] : keys) {
      if (!seen) {
        throw InputError(TomlLocation(source_name) +
                         ": [run] record: no point of the sweep has the key '" + key + "' (in \"" +
                         filter +
                         "\"); use keys of the resolved config such as instance.L, "
                         "instance.alpha_deg, controller.plugin, controller.s");
      }
    }
  }
  return check;
}

}  // namespace ladder
