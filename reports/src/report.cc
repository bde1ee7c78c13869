#include "report.h"

#include <fcntl.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "claims.h"
#include "error.h"
#include "instance.h"
#include "plot.h"
#include "results_query.h"
#include "text.h"
#include "toml_document.h"
#include "trajectory_render.h"
#include "viewer.h"

namespace ladder::reports {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const std::vector<std::string> kFigureTypes = {"lines", "heatmap", "trajectory"};
const std::vector<std::string> kFigureKeys = {
    "id",       "title",     "caption", "type",        "query",    "x_label",         "y_label",
    "x_log",    "y_log",     "x_min",   "x_max",       "y_min",    "y_max",           "reference",
    "markers",  "z_label",   "z_min",   "z_max",       "source",   "overlay_optimal", "snapshots",
    "width_in", "height_in", "dpi",     "categorical", "annotate", "categories"};
// The category of a categorical heat map drawn in the tie colour.
const char* const kTie = "tie";
const std::vector<std::string> kTopKeys = {"title",    "intro",     "figure", "claims",
                                           "width_in", "height_in", "dpi"};

// One figure of a spec, as read from the file.
struct FigureSpec {
  std::string id, title, caption, type, query;
  std::string x_label, y_label, z_label, reference = "optimal", source = "run";
  bool x_log = false, y_log = false, markers = true, overlay_optimal = false;
  bool categorical = false;  ///< heatmap: z values are categories, "tie" drawn in kTieColor
  bool annotate = false;     ///< heatmap of numbers: every cell shows its value
  /// categorical heatmap: the categories' order (legend and colours), before any others found
  std::vector<std::string> categories;
  std::optional<double> x_min, x_max, y_min, y_max, z_min, z_max;
  int snapshots = 12;
  ImageSize size;
  std::string where;  // "<spec>: figure '<id>'" for messages
};

struct Spec {
  std::string path, title, intro;
  bool claims = true;  ///< check the paper's claims (a spec for another experiment turns it off)
  std::vector<FigureSpec> figures;
};

[[noreturn]] void SpecError(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

std::string Location(const std::string& path, const toml::node& node) {
  return TomlLocation(path, node.source().begin);
}

std::string StringKey(const toml::table& t, const char* key, const std::string& where,
                      bool required) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) SpecError(where, "the key '" + std::string(key) + "' is missing");
    return "";
  }
  if (!n->is_string()) SpecError(where, "'" + std::string(key) + "' must be a string");
  return n->as_string()->get();
}

std::optional<double> NumberKey(const toml::table& t, const char* key, const std::string& where) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  if (const auto v = n->value<double>()) {
    if (std::isfinite(*v)) return v;
  }
  SpecError(where, "'" + std::string(key) + "' must be a finite number");
}

bool BoolKey(const toml::table& t, const char* key, const std::string& where, bool fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  if (!n->is_boolean()) SpecError(where, "'" + std::string(key) + "' must be true or false");
  return n->as_boolean()->get();
}

ImageSize SizeKeys(const toml::table& t, const std::string& where, ImageSize fallback) {
  if (auto w = NumberKey(t, "width_in", where)) fallback.width_in = *w;
  if (auto h = NumberKey(t, "height_in", where)) fallback.height_in = *h;
  if (auto d = NumberKey(t, "dpi", where)) fallback.dpi = *d;
  if (fallback.width_in <= 0 || fallback.height_in <= 0 || fallback.dpi < 20 ||
      fallback.dpi > 1200 || fallback.width_px() > 20000 || fallback.height_px() > 20000 ||
      fallback.width_px() < 100 || fallback.height_px() < 100) {
    SpecError(where, "the image size " + FormatNumber(fallback.width_in) + " x " +
                         FormatNumber(fallback.height_in) + " in at " + FormatNumber(fallback.dpi) +
                         " dpi is out of range (100 to 20000 pixels a side, 20 to 1200 dpi)");
  }
  return fallback;
}

void CheckKeys(const toml::table& t, const std::vector<std::string>& allowed,
               const std::string& where) {
  for (const auto& [key, node] : t) {
    if (std::find(allowed.begin(), allowed.end(), std::string(key.str())) == allowed.end()) {
      SpecError(where, "unknown key '" + std::string(key.str()) + "'; the keys are " +
                           Join(allowed, ", "));
    }
  }
}

Spec ReadSpec(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError("report spec '" + path + "' does not exist; give --spec FILE");
  }
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(TomlLocation(path, e.source().begin) + ": " + std::string(e.description()));
  }
  Spec spec;
  spec.path = path;
  CheckKeys(root, kTopKeys, path);
  spec.title = StringKey(root, "title", path, false);
  spec.intro = StringKey(root, "intro", path, false);
  spec.claims = BoolKey(root, "claims", path, true);
  const ImageSize size = SizeKeys(root, path, ImageSize{8.0, 5.0, 150.0});
  const toml::array* figures = root["figure"].as_array();
  if (figures == nullptr || figures->empty()) {
    SpecError(path, "no figures: add [[figure]] tables with id, type and query");
  }
  std::set<std::string> ids;
  for (const toml::node& node : *figures) {
    const toml::table* t = node.as_table();
    if (t == nullptr) SpecError(Location(path, node), "each [[figure]] must be a table");
    const std::string at = Location(path, node);
    FigureSpec f;
    f.id = StringKey(*t, "id", at, true);
    f.where = at + ": figure '" + f.id + "'";
    if (f.id.empty() || f.id.find_first_not_of(
                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") !=
                            std::string::npos) {
      SpecError(f.where, "an id is letters, digits, '-' and '_' (it names the PNG)");
    }
    if (!ids.insert(f.id).second) SpecError(f.where, "the id is used twice");
    CheckKeys(*t, kFigureKeys, f.where);
    f.type = StringKey(*t, "type", f.where, true);
    if (std::find(kFigureTypes.begin(), kFigureTypes.end(), f.type) == kFigureTypes.end()) {
      SpecError(f.where,
                "unknown plot type '" + f.type + "'; the types are " + Join(kFigureTypes, ", "));
    }
    f.query = StringKey(*t, "query", f.where, true);
    f.title = StringKey(*t, "title", f.where, false);
    f.caption = StringKey(*t, "caption", f.where, false);
    f.x_label = StringKey(*t, "x_label", f.where, false);
    f.y_label = StringKey(*t, "y_label", f.where, false);
    f.z_label = StringKey(*t, "z_label", f.where, false);
    if (t->contains("reference")) f.reference = StringKey(*t, "reference", f.where, false);
    if (t->contains("source")) f.source = StringKey(*t, "source", f.where, false);
    if (f.source != "run" && f.source != "optimal") {
      SpecError(f.where,
                "source must be \"run\" (the recorded motion) or \"optimal\" (the "
                "solver's motion), not '" +
                    f.source + "'");
    }
    f.x_log = BoolKey(*t, "x_log", f.where, false);
    f.y_log = BoolKey(*t, "y_log", f.where, false);
    f.markers = BoolKey(*t, "markers", f.where, true);
    f.overlay_optimal = BoolKey(*t, "overlay_optimal", f.where, false);
    f.categorical = BoolKey(*t, "categorical", f.where, false);
    f.annotate = BoolKey(*t, "annotate", f.where, false);
    if (f.annotate && f.categorical) {
      SpecError(f.where,
                "annotate shows the numbers of a map of numbers; a categorical map's "
                "legend already names its cells: drop one of the two");
    }
    if (const toml::node* n = t->get("categories")) {
      const toml::array* list = n->as_array();
      if (list == nullptr || list->empty()) {
        SpecError(f.where, "'categories' must be a non-empty list of strings");
      }
      if (!f.categorical) {
        SpecError(f.where,
                  "'categories' orders the categories of a categorical map; add categorical = "
                  "true or drop it");
      }
      for (const toml::node& item : *list) {
        if (!item.is_string()) SpecError(f.where, "'categories' must be a list of strings");
        const std::string name = item.as_string()->get();
        if (name == kTie) {
          SpecError(f.where, "'categories' cannot list \"tie\": it is always drawn last, in grey");
        }
        if (std::find(f.categories.begin(), f.categories.end(), name) != f.categories.end()) {
          SpecError(f.where, "'categories' lists \"" + name + "\" twice");
        }
        f.categories.push_back(name);
      }
    }
    f.x_min = NumberKey(*t, "x_min", f.where);
    f.x_max = NumberKey(*t, "x_max", f.where);
    f.y_min = NumberKey(*t, "y_min", f.where);
    f.y_max = NumberKey(*t, "y_max", f.where);
    f.z_min = NumberKey(*t, "z_min", f.where);
    f.z_max = NumberKey(*t, "z_max", f.where);
    if (auto s = NumberKey(*t, "snapshots", f.where)) {
      if (*s < 2 || *s > 500 || *s != std::floor(*s)) {
        SpecError(f.where, "snapshots must be a whole number from 2 to 500");
      }
      f.snapshots = static_cast<int>(*s);
    }
    f.size = SizeKeys(*t, f.where, size);
    spec.figures.push_back(std::move(f));
  }
  return spec;
}

// The query with `:experiments` replaced by every reported experiment's id, comma-separated (for
// `experiment_id IN (:experiments)`), and `:experiment` by `experiment`'s.
std::string Bind(const std::string& query, int64_t experiment, const std::vector<int64_t>& all) {
  std::vector<std::string> ids;
  ids.reserve(all.size());
  for (int64_t id : all) ids.push_back(std::to_string(id));
  const std::string list = Join(ids, ", ");
  std::string out;
  out.reserve(query.size());
  const std::string name = ":experiment";
  size_t from = 0;
  for (size_t at = query.find(name); at != std::string::npos; at = query.find(name, from)) {
    out.append(query, from, at - from);
    const bool plural = at + name.size() < query.size() && query[at + name.size()] == 's';
    out += plural ? list : std::to_string(experiment);
    from = at + name.size() + (plural ? 1 : 0);
  }
  out.append(query, from, std::string::npos);
  return out;
}

// Whether the query names `:experiment` (not only `:experiments`): it then runs once for each
// experiment reported, else once for all.
bool PerExperiment(const std::string& query) {
  const std::string name = ":experiment";
  for (size_t at = query.find(name); at != std::string::npos; at = query.find(name, at + 1)) {
    if (at + name.size() >= query.size() || query[at + name.size()] != 's') return true;
  }
  return false;
}

QueryResult RunQuery(const std::string& db, const std::string& sql, const std::string& where) {
  try {
    return QueryResultsDb(db, sql);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

size_t Column(const QueryResult& r, const std::string& name, const std::string& where,
              const std::string& needed) {
  for (size_t c = 0; c < r.columns.size(); ++c) {
    if (r.columns[c] == name) return c;
  }
  throw InputError(where + ": the query has no column '" + name + "' (it returns " +
                   (r.columns.empty() ? std::string("nothing") : Join(r.columns, ", ")) + "); a " +
                   needed);
}

double Number(const Json& v) {
  return v.is_number() ? v.get<double>() : std::nan("");
}

std::string Text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  return v.dump();
}

// The legend's lines that stand for the experiments compared: a dark grey, apart from every line's
// colour and from the reference's black.
constexpr Color kExperimentKeyColor{110, 110, 110};

// A figure's query result for one experiment of a comparison (`label` its tag or "experiment 2"),
// or its only one (`label` empty).
struct Part {
  int64_t experiment = 0;
  std::string label;
  const QueryResult* result = nullptr;
};

// A lines figure: each `series` a line. Comparing experiments, a series keeps its colour in every
// experiment, the first experiment's lines are solid and the others' dashed, each experiment with
// a marker of its own; the legend has a row per series (its colour) and one per experiment (its
// dash and marker). Series of one name only (no series column) take a colour per experiment
// instead. References that agree in every experiment are drawn once.
Canvas LinesFigure(const FigureSpec& f, const std::vector<Part>& parts) {
  const std::string need = "lines figure needs columns x and y, and optionally series";
  const bool compare = parts.size() > 1;
  struct Line {
    Series s;
    std::string name;  // the series column's value
    size_t part = 0;
  };
  std::vector<Line> all;
  std::vector<std::string> names;  // distinct non-reference names, in order of first appearance
  const auto is_reference = [&](const std::string& name) {
    return !f.reference.empty() && name == f.reference;
  };
  for (size_t p = 0; p < parts.size(); ++p) {
    const QueryResult& r = *parts[p].result;
    const size_t x = Column(r, "x", f.where, need), y = Column(r, "y", f.where, need);
    std::optional<size_t> series;
    for (size_t c = 0; c < r.columns.size(); ++c) {
      if (r.columns[c] == "series") series = c;
    }
    std::map<std::string, size_t> index;
    for (const auto& row : r.rows) {
      const std::string name = series ? Text(row[*series]) : "";
      auto [it, fresh] = index.try_emplace(name, all.size());
      if (fresh) {
        Line line;
        line.name = name;
        line.part = p;
        line.s.label = name;
        line.s.markers = f.markers;
        all.push_back(line);
        if (!is_reference(name) && std::find(names.begin(), names.end(), name) == names.end())
          names.push_back(name);
      }
      all[it->second].s.x.push_back(Number(row[x]));
      all[it->second].s.y.push_back(Number(row[y]));
    }
  }
  LinePlot plot;
  plot.title = f.title;
  plot.x = AxisSpec{f.x_label, f.x_log, f.x_min, f.x_max};
  plot.y = AxisSpec{f.y_label, f.y_log, f.y_min, f.y_max};
  // The reference series (the optimal time, say) in black, dashed, last; every other line in a
  // colour of its own.
  const bool colour_by_part = compare && names.size() == 1 && names[0].empty();
  const std::vector<Color> colours = DistinctColors(colour_by_part ? parts.size() : names.size());
  std::vector<Line> references;
  size_t colour = 0;
  for (Line& line : all) {
    Series& s = line.s;
    if (is_reference(line.name)) {
      s.color = kBlack;
      s.dashed = true;
      s.markers = false;
      s.line_width_pt = 1.5;
      references.push_back(line);
      continue;
    }
    if (!compare) {
      s.color = colours[colour];
      s.marker = PaletteMarker(colour);
      ++colour;
    } else if (colour_by_part) {
      s.label = parts[line.part].label;
      s.color = colours[line.part];
      s.marker = PaletteMarker(line.part);
    } else {
      s.label.clear();  // the legend's rows come below
      s.color = colours[std::find(names.begin(), names.end(), line.name) - names.begin()];
      s.marker = PaletteMarker(line.part);
      s.dashed = line.part > 0;
    }
    plot.series.push_back(s);
  }
  if (compare && !colour_by_part) {
    // The legend: a row per series in its colour, then a row per experiment in its dash and
    // marker (in grey, apart from the black of the reference).
    for (size_t k = 0; k < names.size(); ++k) {
      Series key;
      key.label = names[k];
      key.color = colours[k];
      key.markers = false;
      plot.series.push_back(key);
    }
    for (size_t p = 0; p < parts.size(); ++p) {
      Series key;
      key.label = parts[p].label;
      key.color = kExperimentKeyColor;
      key.marker = PaletteMarker(p);
      key.markers = f.markers;
      key.dashed = p > 0;
      plot.series.push_back(key);
    }
  }
  const bool same_references =
      std::all_of(references.begin(), references.end(), [&](const Line& r) {
        return r.s.x == references.front().s.x && r.s.y == references.front().s.y;
      });
  for (Line& r : references) {
    if (compare && same_references && r.part != references.front().part) continue;
    if (compare && !same_references) {
      r.s.label = r.name + ", " + parts[r.part].label;
      r.s.marker = PaletteMarker(r.part);
      r.s.markers = f.markers;
    }
    plot.series.push_back(r.s);
  }
  return RenderLinePlot(plot, f.size);
}

// The heat map of `data`, its axes (cells, names) and categories laid out from the rows of every
// part of `layout` (which holds `data`), so that the maps of compared experiments share them.
HeatMap HeatMapFigure(const FigureSpec& f, const std::vector<Part>& layout,
                      const QueryResult& data) {
  const std::string need = "heatmap figure needs columns x, y and z";
  const size_t x = Column(data, "x", f.where, need), y = Column(data, "y", f.where, need),
               z = Column(data, "z", f.where, need);
  // Every row of the layout (the parts' queries are one query, so their columns agree).
  std::vector<const std::vector<Json>*> rows;
  for (const Part& p : layout) {
    for (const auto& row : p.result->rows) rows.push_back(&row);
  }
  // An axis with a text among its values is one of names, in order of first appearance (a number
  // there is a name too); otherwise its cells are its distinct numbers, ascending.
  const auto named = [&](size_t col) {
    return std::any_of(rows.begin(), rows.end(),
                       [&](const auto* row) { return (*row)[col].is_string(); });
  };
  const bool x_named = named(x), y_named = named(y);
  std::vector<std::string> x_names, y_names;
  const auto name_of = [](const Json& v) { return v.is_null() ? std::string() : Text(v); };
  const auto add_name = [&](std::vector<std::string>& names, const Json& v) {
    if (v.is_null()) return;
    if (std::find(names.begin(), names.end(), name_of(v)) == names.end()) {
      names.push_back(name_of(v));
    }
  };
  // A cell's coordinate on an axis: its name's index, or its number (NaN: not drawn).
  const auto coordinate = [&](const Json& v, bool is_named, const std::vector<std::string>& names) {
    if (!is_named) return Number(v);
    if (v.is_null()) return std::nan("");
    return static_cast<double>(std::find(names.begin(), names.end(), name_of(v)) - names.begin());
  };
  std::set<double> xs, ys;
  for (const auto* row : rows) {
    if (x_named) add_name(x_names, (*row)[x]);
    if (y_named) add_name(y_names, (*row)[y]);
  }
  for (const auto* row : rows) {
    const double vx = coordinate((*row)[x], x_named, x_names);
    const double vy = coordinate((*row)[y], y_named, y_names);
    if (std::isfinite(vx) && std::isfinite(vy)) {
      xs.insert(vx);
      ys.insert(vy);
    }
  }
  HeatMap map;
  map.title = f.title;
  map.x = AxisSpec{f.x_label, false, std::nullopt, std::nullopt};
  map.y = AxisSpec{f.y_label, false, std::nullopt, std::nullopt};
  // A named axis keeps every name, even one whose cells are all missing.
  const auto centres = [](const std::set<double>& values, const std::vector<std::string>& names) {
    if (names.empty()) return std::vector<double>(values.begin(), values.end());
    std::vector<double> out(names.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<double>(i);
    return out;
  };
  map.xs = centres(xs, x_names);
  map.ys = centres(ys, y_names);
  map.x_names = x_names;
  map.y_names = y_names;
  map.annotate = f.annotate;
  map.z.assign(map.xs.size() * map.ys.size(), std::nan(""));
  map.z_label = f.z_label;
  map.z_min = f.z_min;
  map.z_max = f.z_max;
  // A categorical map: the spec's `categories` in their order, then the other distinct z values,
  // numbers ascending, then texts in order of first appearance, "tie" last in its own grey; each
  // cell holds its category's index. A listed category keeps its colour (its place in the list)
  // whether or not the data has it, and is in the legend only when it does.
  std::map<std::string, size_t> category;
  if (f.categorical) {
    std::set<double> numbers;
    std::vector<std::string> texts;
    bool tie = false;
    for (const auto* row : rows) {
      const Json& v = (*row)[z];
      if (v.is_number()) {
        if (std::isfinite(v.get<double>())) numbers.insert(v.get<double>());
      } else if (v.is_string()) {
        if (v.get<std::string>() == kTie) {
          tie = true;
        } else if (std::find(texts.begin(), texts.end(), v.get<std::string>()) == texts.end()) {
          texts.push_back(v.get<std::string>());
        }
      }
    }
    std::vector<std::string> found;
    found.reserve(numbers.size() + texts.size());
    for (double v : numbers) found.push_back(FormatTickLabel(v));
    found.insert(found.end(), texts.begin(), texts.end());
    std::vector<std::string> labels = f.categories;
    for (const std::string& label : found) {
      if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
    }
    const std::vector<Color> colours = DistinctColors(labels.size());
    for (size_t k = 0; k < labels.size(); ++k) {
      if (std::find(found.begin(), found.end(), labels[k]) == found.end()) continue;
      category.try_emplace(labels[k], map.categories.size());
      map.categories.push_back({labels[k], colours[k]});
    }
    if (tie) {
      category.try_emplace(kTie, map.categories.size());
      map.categories.push_back({kTie, kTieColor});
    }
  }
  for (const auto& row : data.rows) {
    const double vx = coordinate(row[x], x_named, x_names);
    const double vy = coordinate(row[y], y_named, y_names);
    if (!std::isfinite(vx) || !std::isfinite(vy)) continue;
    const size_t i =
        std::distance(map.xs.begin(), std::lower_bound(map.xs.begin(), map.xs.end(), vx));
    const size_t j =
        std::distance(map.ys.begin(), std::lower_bound(map.ys.begin(), map.ys.end(), vy));
    double value = Number(row[z]);
    if (f.categorical) {
      const Json& v = row[z];
      const std::string label = v.is_number()   ? FormatTickLabel(v.get<double>())
                                : v.is_string() ? v.get<std::string>()
                                                : "";
      const auto it = category.find(label);
      value = it == category.end() ? std::nan("") : static_cast<double>(it->second);
    }
    map.z[j * map.xs.size() + i] = value;
  }
  return map;
}

// What is known of one run for drawing it.
struct RunInfo {
  int64_t id = 0;
  std::string controller, status;
  Json params;
  int64_t steps = 0;
  std::optional<double> optimal_time;
  double L = 0, alpha_deg = 0, max_sigma = 0;
  size_t robot_count = 2;
  std::string collision_part;  ///< "robot 3", "the payload", or "" (no collision)
  std::string error;           ///< the run's error column: what a collision met, and when
  Json scene;                  ///< the run's scene (the scenes table), null when not stored
};

// Whether the DB's table `table` has a column `column` (older schemas lack the newer ones).
bool HasColumn(const std::string& db, const std::string& table, const std::string& column,
               const std::string& where) {
  return !RunQuery(db,
                   "SELECT 1 FROM pragma_table_info('" + table + "') WHERE name = '" + column + "'",
                   where)
              .rows.empty();
}

bool HasTable(const std::string& db, const std::string& table, const std::string& where) {
  return !RunQuery(db,
                   "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = '" + table + "'",
                   where)
              .rows.empty();
}

bool IsHex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

RunInfo ReadRun(const std::string& db, int64_t run_id, const std::string& where) {
  // Schema 3 added the scene's columns; a DB of an older schema is read without them.
  const bool scenes = HasColumn(db, "runs", "robot_count", where);
  const QueryResult r = RunQuery(db,
                                 "SELECT id, controller, status, params_json, steps, "
                                 "optimal_time, L, alpha_deg, max_sigma, error" +
                                     std::string(scenes ? ", robot_count, scene_sha256, "
                                                          "collision_part"
                                                        : "") +
                                     " FROM runs WHERE id = " + std::to_string(run_id),
                                 where);
  if (r.rows.empty()) {
    throw InputError(where + ": there is no run " + std::to_string(run_id) + " in '" + db +
                     "'; list them with: ladder query " + db +
                     " \"SELECT id, point_key FROM runs\"");
  }
  const auto& row = r.rows[0];
  RunInfo info;
  info.id = run_id;
  info.controller = Text(row[1]);
  info.status = Text(row[2]);
  try {
    info.params = Json::parse(Text(row[3]));
  } catch (const std::exception&) {
    info.params = Json::object();
  }
  info.steps = row[4].is_number() ? row[4].get<int64_t>() : 0;
  if (row[5].is_number()) info.optimal_time = row[5].get<double>();
  info.L = Number(row[6]);
  info.alpha_deg = Number(row[7]);
  info.max_sigma = Number(row[8]);
  info.error = Text(row[9]);
  if (!scenes) return info;
  if (row[10].is_number_integer() && row[10].get<int64_t>() >= 2) {
    info.robot_count = static_cast<size_t>(row[10].get<int64_t>());
  }
  info.collision_part = Text(row[12]);
  const std::string sha = Text(row[11]);
  if (IsHex(sha) && HasTable(db, "scenes", where)) {
    const QueryResult scene =
        RunQuery(db, "SELECT scene_json FROM scenes WHERE sha256 = '" + sha + "'", where);
    if (!scene.rows.empty()) {
      try {
        info.scene = Json::parse(Text(scene.rows[0][0]));
      } catch (const std::exception&) {
        info.scene = Json();
      }
    }
  }
  return info;
}

// The goals of a run's instance, from its resolved parameters.
std::pair<Vec2, Vec2> Goals(const RunInfo& run) {
  const Json& inst = run.params.contains("instance") ? run.params["instance"] : Json::object();
  auto number = [&](const char* key, double fallback) {
    return inst.contains(key) && inst[key].is_number() ? inst[key].get<double>() : fallback;
  };
  if (inst.contains("a_goal") && inst.contains("b_goal")) {
    return {Vec2(inst["a_goal"][0].get<double>(), inst["a_goal"][1].get<double>()),
            Vec2(inst["b_goal"][0].get<double>(), inst["b_goal"][1].get<double>())};
  }
  const Instance i = PaperFamilyInstance(
      number("L", run.L), number("alpha_deg", run.alpha_deg), number("ladder_length", 100.0),
      number("robot_radius", 10.0), number("max_speed", 1.0), 1.0);
  return {i.a_goal, i.b_goal};
}

double RobotRadius(const RunInfo& run) {
  const Json& inst = run.params.contains("instance") ? run.params["instance"] : Json::object();
  return inst.contains("robot_radius") && inst["robot_radius"].is_number()
             ? inst["robot_radius"].get<double>()
             : 10.0;
}

// A point [x, y] of the stored scene; throws when it is not one.
Vec2 ScenePoint(const Json& p) {
  if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
    throw std::invalid_argument("not a point [x, y]");
  }
  return {p[0].get<double>(), p[1].get<double>()};
}

// The run's goals, radii, obstacles and bounds: from its stored scene when there is one (a DB of
// schema 3), else the paper's instance of its parameters. A stored scene that does not describe
// the run's robots is not used.
void SetScene(const RunInfo& run, TrajectoryView& v, const std::string& where) {
  const size_t n = v.motion.robot_count();
  const Json& scene = run.scene;
  if (scene.is_object()) {
    try {
      TrajectoryView out;
      const Json &goal = scene.at("goal"), &robots = scene.at("robots");
      if (goal.size() != n || robots.size() != n) throw std::invalid_argument("robot count");
      for (size_t i = 0; i < n; ++i) {
        out.goals.push_back(ScenePoint(goal[i]));
        out.robot_radii.push_back(robots[i].at("radius").get<double>());
      }
      for (const Json& obstacle : scene.at("obstacles")) {
        std::vector<Vec2>& polygon = out.obstacles.emplace_back();
        for (const Json& p : obstacle) polygon.push_back(ScenePoint(p));
      }
      const Json& bounds = scene.at("bounds");
      if (bounds.is_array() && bounds.size() == 2) {
        out.bounds = std::make_pair(ScenePoint(bounds[0]), ScenePoint(bounds[1]));
      }
      v.goals = std::move(out.goals);
      v.robot_radii = std::move(out.robot_radii);
      v.obstacles = std::move(out.obstacles);
      v.bounds = out.bounds;
      return;
    } catch (const std::exception&) {
      // Fall through to the parameters (a DB written by hand or by another tool).
    }
  }
  if (n != 2) {
    throw InputError(where + ": run " + std::to_string(run.id) + " has " + std::to_string(n) +
                     " robots but its scene is not stored in the DB's scenes table; it cannot be "
                     "drawn");
  }
  const auto [goal_a, goal_b] = Goals(run);
  v.goals = {goal_a, goal_b};
  v.robot_radii.assign(2, RobotRadius(run));
}

// A drawn motion keeps at most this many samples: a longer recorded run (up to
// run.max_recorded_steps states, of n robots each) is read every k-th state, and its last, so
// that drawing it needs bounded memory. No figure of the paper's family comes near it.
constexpr int64_t kMaxDrawnSamples = 100'000;

// Hands `sql`'s rows to `row` one at a time, as SQLite steps to them.
void StreamRows(const std::string& db, const std::string& sql, const std::string& where,
                const std::function<void(const std::vector<Json>&)>& row) {
  try {
    StreamResultsQuery(
        db, sql, QueryBindings{}, [](const std::vector<std::string>&) {},
        [&](const std::vector<Json>& r) {
          row(r);
          return true;
        });
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

// Every how many samples of `samples` a drawing keeps (1: all).
int64_t Stride(int64_t samples) {
  return samples > kMaxDrawnSamples ? (samples + kMaxDrawnSamples - 1) / kMaxDrawnSamples : 1;
}

int64_t Count(const std::string& db, const std::string& sql, const std::string& where) {
  const QueryResult r = RunQuery(db, sql, where);
  return r.rows.empty() || !r.rows[0][0].is_number_integer() ? 0 : r.rows[0][0].get<int64_t>();
}

// The paper's two-robot motion of the trajectories (or optimal_trajectories) table.
Motion ReadPaperMotion(const std::string& db, int64_t run_id, bool optimal,
                       const std::string& where) {
  const std::string table = optimal ? "optimal_trajectories" : "trajectories";
  const std::string of_run = " FROM " + table + " WHERE run_id = " + std::to_string(run_id);
  const int64_t samples = Count(db, "SELECT count(*)" + of_run, where);
  const int64_t stride = Stride(samples);
  const std::string sql = optimal
                              ? "SELECT t, ax, ay, bx, by" + of_run + " ORDER BY t"
                              : "SELECT t, ax, ay, bx, by, eax, eay, ebx, eby, sigma_a, sigma_b" +
                                    of_run + " ORDER BY t";
  Motion m;
  m.robots.resize(2);
  if (!optimal) {
    m.attachments.resize(2);
    m.sigma.resize(2);
  }
  int64_t index = 0;
  StreamRows(db, sql, where, [&](const std::vector<Json>& row) {
    const int64_t k = index++;
    if (k % stride != 0 && k + 1 != samples) return;
    m.t.push_back(Number(row[0]));
    m.robots[0].emplace_back(Number(row[1]), Number(row[2]));
    m.robots[1].emplace_back(Number(row[3]), Number(row[4]));
    if (!optimal) {
      m.attachments[0].emplace_back(Number(row[5]), Number(row[6]));
      m.attachments[1].emplace_back(Number(row[7]), Number(row[8]));
      m.sigma[0].push_back(Number(row[9]));
      m.sigma[1].push_back(Number(row[10]));
    }
  });
  return m;
}

// The motion of n robots of the scene_trajectories table: one row per robot per state, each
// state checked to hold every robot once.
Motion ReadSceneMotion(const std::string& db, int64_t run_id, size_t n, const std::string& where) {
  Motion m;
  if (!HasTable(db, "scene_trajectories", where)) return m;
  const std::string of_run = " FROM scene_trajectories WHERE run_id = " + std::to_string(run_id);
  const int64_t rows = Count(db, "SELECT count(*)" + of_run, where);
  const int64_t samples = (rows + static_cast<int64_t>(n) - 1) / static_cast<int64_t>(n);
  const int64_t stride = Stride(samples);
  m.robots.resize(n);
  m.attachments.resize(n);
  m.sigma.resize(n);
  struct Row {
    double t;
    Json robot;
    Vec2 p, e;
    double sigma;
  };
  std::vector<Row> state;  // the rows of the state being read
  int64_t index = 0;
  const auto finish_state = [&] {
    const double t = state.front().t;
    for (size_t i = 0; i < n; ++i) {
      const bool complete = i < state.size() && state.size() == n && state[i].t == t &&
                            state[i].robot.is_number_integer() &&
                            state[i].robot.get<int64_t>() == static_cast<int64_t>(i);
      if (!complete) {
        throw InputError(where + ": run " + std::to_string(run_id) +
                         "'s scene_trajectories do not hold each of its " + std::to_string(n) +
                         " robots once at t = " + FormatNumber(t) +
                         "; the DB was changed by hand or is damaged");
      }
    }
    const int64_t k = index++;
    if (k % stride == 0 || k + 1 == samples) {
      m.t.push_back(t);
      for (size_t i = 0; i < n; ++i) {
        m.robots[i].push_back(state[i].p);
        m.attachments[i].push_back(state[i].e);
        m.sigma[i].push_back(state[i].sigma);
      }
    }
    state.clear();
  };
  StreamRows(db, "SELECT t, robot, x, y, ex, ey, sigma" + of_run + " ORDER BY t, robot", where,
             [&](const std::vector<Json>& row) {
               const double t = Number(row[0]);
               if (!state.empty() && t != state.front().t) finish_state();
               if (state.size() > n) finish_state();  // refused there: a robot twice
               state.push_back({t, row[1], Vec2(Number(row[2]), Number(row[3])),
                                Vec2(Number(row[4]), Number(row[5])), Number(row[6])});
             });
  if (!state.empty()) finish_state();
  return m;
}

Motion ReadMotion(const std::string& db, const RunInfo& run, bool optimal,
                  const std::string& where) {
  if (run.robot_count == 2 || optimal) return ReadPaperMotion(db, run.id, optimal, where);
  return ReadSceneMotion(db, run.id, run.robot_count, where);
}

std::string ControllerLabel(const RunInfo& run) {
  const Json& c = run.params.contains("controller") ? run.params["controller"] : Json::object();
  std::string label = run.controller == "alg1"   ? "ALG1"
                      : run.controller == "alg2" ? "ALG2"
                                                 : run.controller;
  for (auto it = c.begin(); it != c.end(); ++it) {
    if (it.key() == "plugin" || !it->is_number()) continue;
    label += " " + it.key() + " = " + FormatNumber(it->get<double>());
  }
  return label;
}

// Whether `optimal`, the solver's motion for `run`, is one optimal motion of many (Theorem 1).
bool RunHasManyOptima(const RunInfo& run, const Motion& optimal) {
  if (!run.optimal_time || optimal.size() == 0 || optimal.robot_count() != 2) return false;
  const Json& inst = run.params.contains("instance") ? run.params["instance"] : Json::object();
  const double v = inst.contains("max_speed") && inst["max_speed"].is_number()
                       ? inst["max_speed"].get<double>()
                       : 1.0;
  const auto [goal_a, goal_b] = Goals(run);
  return OneOfManyOptima(*run.optimal_time, optimal.robots[0].front(), optimal.robots[1].front(),
                         goal_a, goal_b, v);
}

// The part a collision names ("robot 3", "the payload") as TrajectoryView counts it: robot i,
// or n for the payload; nothing for another text.
std::optional<size_t> CollisionPart(const std::string& part, size_t n) {
  if (part == "the payload") return n;
  const std::string prefix = "robot ";
  if (part.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string digits = part.substr(prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
      digits.size() > 6) {
    return std::nullopt;
  }
  const size_t i = std::stoul(digits);
  return i < n ? std::optional<size_t>(i) : std::nullopt;
}

// A run's motion (or its optimal motion) as a view; nullopt with the reason when not recorded.
std::optional<TrajectoryView> RunView(const std::string& db, const RunInfo& run, bool optimal,
                                      bool overlay_optimal, const std::string& where,
                                      std::string* missing) {
  TrajectoryView v;
  v.motion = ReadMotion(db, run, optimal, where);
  if (v.motion.size() == 0) {
    *missing = optimal ? "run " + std::to_string(run.id) + " has no optimal motion stored"
                       : "run " + std::to_string(run.id) + " has no recorded trajectory";
    return std::nullopt;
  }
  SetScene(run, v, where);
  const size_t n = v.motion.robot_count();
  std::string instance =
      n == 2 && std::isfinite(run.L)
          ? "L = " + FormatNumber(run.L) + ", alpha = " + FormatNumber(run.alpha_deg) + " deg"
          : std::to_string(n) + " robots";
  if (!v.obstacles.empty()) {
    instance += ", " + std::to_string(v.obstacles.size()) + " obstacle" +
                (v.obstacles.size() == 1 ? "" : "s");
  }
  if (optimal) {
    const bool many = RunHasManyOptima(run, v.motion);
    v.notes.push_back(std::string(many ? "one of many optimal motions" : "optimal motion") + ", " +
                      instance + ": time " +
                      (run.optimal_time ? FormatNumber(std::round(*run.optimal_time * 100) / 100)
                                        : std::string("?")) +
                      (many ? " = the lower bound (Theorem 1)" : ""));
  } else {
    std::string note =
        ControllerLabel(run) + ", " + instance + ": N = " + std::to_string(run.steps) + " steps";
    if (run.optimal_time) {
      note += " (optimal " + FormatNumber(std::round(*run.optimal_time * 100) / 100) + ")";
    }
    v.notes.push_back(note);
    if (run.status == "collision") {
      v.collision_part = CollisionPart(run.collision_part, n);
      v.notes.push_back("collision: " + (run.error.empty() ? run.collision_part + " at step " +
                                                                 std::to_string(run.steps)
                                                           : run.error));
    }
  }
  if (overlay_optimal && !optimal) {
    Motion o = ReadMotion(db, run, true, where);
    if (o.size() > 0 && o.robot_count() == n) {
      if (RunHasManyOptima(run, o)) v.overlay_label = "one optimal motion of many";
      v.overlay = std::move(o);
    }
  }
  return v;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
  return buffer;
}

// An experiment reported: its row of the experiments table (id, name, status, created_at,
// config_sha256, engine_version, runs, tag) and how figures name it: its tag, or "experiment 2".
struct ReportedExperiment {
  int64_t id = 0;
  Json row;
  std::string label;
};

// One image of a figure: the figure's only one, or one experiment's of a compared heat map or
// trajectory.
struct RenderedImage {
  std::string file;
  std::string label;                 // the experiment's label; "" for a figure of one image
  std::string no_data;               // the reason when drawn as "no data"
  std::vector<std::string> missing;  // compared lines: the experiments without rows
  std::string viewer{};              // a trajectory's interactive viewer (HTML), or ""
};

struct RenderedFigure {
  const FigureSpec* spec;
  std::vector<RenderedImage> images;
  std::string csv;  // its data file, the query's rows
  size_t rows = 0;
  bool per_experiment = true;  // the query ran once for each experiment (it names :experiment)
};

// A figure's data: its query's columns and rows as CSV (RFC 4180), cells as `ladder query
// --format csv` writes them. Comparing experiments, each part's rows follow one another, each
// led by its experiment's id in a first column `experiment`.
void WriteFigureData(const std::string& path, const std::vector<Part>& parts) {
  std::ofstream out(path, std::ios::binary);
  const bool compare = parts.size() > 1;
  std::vector<std::string> cells;
  if (compare) cells.emplace_back("experiment");
  for (const std::string& c : parts.front().result->columns) cells.push_back(CsvField(c));
  out << Join(cells, ",") << "\n";
  for (const Part& p : parts) {
    for (const auto& row : p.result->rows) {
      cells.clear();
      if (compare) cells.push_back(std::to_string(p.experiment));
      for (const Json& v : row) cells.push_back(CsvField(QueryCellText(v)));
      out << Join(cells, ",") << "\n";
    }
  }
  out.close();
  if (!out) throw InputError("cannot write '" + path + "'; check that the folder is writable");
}

const char* VerdictClass(Verdict v) {
  return v == Verdict::kHolds ? "holds" : v == Verdict::kDoesNotHold ? "fails" : "nodatarow";
}

// The table of the paper's claims with their verdicts: for one experiment a verdict and its
// numbers per claim; comparing experiments, a column per experiment holding both.
void WriteClaims(std::ostream& h, const std::vector<ReportedExperiment>& experiments,
                 const std::vector<std::vector<ClaimResult>>& claims) {
  const bool compare = experiments.size() > 1;
  h << "<h2 id=\"claims\">The paper's claims, checked against this DB</h2>\n<table>\n<tr><th>#</th>"
    << "<th>claim</th>";
  if (compare) {
    for (const ReportedExperiment& e : experiments) {
      h << "<th>experiment " << e.id
        << (Text(e.row["tag"]).empty() ? "" : " (" + HtmlEscape(Text(e.row["tag"])) + ")")
        << "</th>";
    }
  } else {
    h << "<th>verdict</th><th>the numbers</th>";
  }
  h << "<th>figure</th></tr>\n";
  for (size_t k = 0; k < claims.front().size(); ++k) {
    const ClaimResult& c = claims.front()[k];
    if (compare) {
      h << "<tr><td>" << c.number << "</td><td>" << HtmlEscape(c.statement) << "</td>";
      for (const auto& of_experiment : claims) {
        const ClaimResult& e = of_experiment[k];
        h << "<td class=\"" << VerdictClass(e.verdict) << "\"><b>" << VerdictName(e.verdict)
          << "</b>: " << HtmlEscape(e.evidence) << "</td>";
      }
    } else {
      h << "<tr class=\"" << VerdictClass(c.verdict) << "\"><td>" << c.number << "</td><td>"
        << HtmlEscape(c.statement) << "</td><td>" << VerdictName(c.verdict) << "</td><td>"
        << HtmlEscape(c.evidence) << "</td>";
    }
    h << "<td><a href=\"#" << HtmlEscape(c.figure) << "\">" << HtmlEscape(c.figure)
      << "</a></td></tr>\n";
  }
  h << "</table>\n";
}

// One experiment as the page's header describes it.
std::string DescribeExperiment(const ReportedExperiment& e) {
  const Json& x = e.row;
  std::string out = "experiment " + HtmlEscape(Text(x["id"])) + " (<code>" +
                    HtmlEscape(Text(x["name"])) + "</code>";
  if (!Text(x["tag"]).empty()) out += ", tag <code>" + HtmlEscape(Text(x["tag"])) + "</code>";
  out += ", " + HtmlEscape(Text(x["status"])) + ", created " + HtmlEscape(Text(x["created_at"])) +
         ", " + HtmlEscape(Text(x["runs"])) + " runs, config SHA-256 <code>" +
         HtmlEscape(Text(x["config_sha256"]).substr(0, 16)) + "</code>, engine " +
         HtmlEscape(Text(x["engine_version"])) + ")";
  return out;
}

void WriteIndex(const std::string& path, const Spec& spec, const std::string& db,
                const std::vector<ReportedExperiment>& experiments,
                const std::vector<RenderedFigure>& figures,
                const std::vector<std::vector<ClaimResult>>& claims) {
  const bool compare = experiments.size() > 1;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>" << HtmlEscape(spec.title.empty() ? "ladder report" : spec.title) << "</title>\n"
    << "<style>\n"
       "body{font-family:sans-serif;margin:2em auto;max-width:1400px;padding:0 1em;color:#222}\n"
       "h1{font-size:1.6em} h2{font-size:1.25em;margin-top:2em}\n"
       ".meta{color:#555;font-size:.9em} .meta code{font-size:.95em}\n"
       ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(560px,1fr));gap:1.5em}\n"
       "figure{margin:0} figure img{width:100%;height:auto;border:1px solid #ddd}\n"
       "figure.wide{grid-column:1/-1} .panels{display:grid;gap:.8em;"
       "grid-template-columns:repeat(auto-fit,minmax(420px,1fr))}\n"
       "figcaption{font-size:.9em;color:#333;margin-top:.3em}\n"
       ".nodata{color:#a33}\n"
       "table{border-collapse:collapse;font-size:.92em}\n"
       "th,td{border:1px solid #ccc;padding:.35em .6em;vertical-align:top;text-align:left}\n"
       "th{background:#f3f3f3} .holds{background:#e3f4e8} .fails{background:#fbe3e0}\n"
       ".nodatarow{background:#eee}\n"
       "nav ol{margin:.2em 0} nav li{margin:.1em 0}\n"
       "details{margin-top:.3em} details pre{white-space:pre-wrap;font-size:.85em;"
       "background:#f6f6f6;padding:.5em;border:1px solid #ddd}\n"
       "</style>\n</head>\n<body>\n";
  h << "<h1>" << HtmlEscape(spec.title.empty() ? "ladder report" : spec.title) << "</h1>\n";
  if (!spec.intro.empty()) h << "<p>" << HtmlEscape(spec.intro) << "</p>\n";
  h << "<p class=\"meta\">Results DB <code>" << HtmlEscape(db) << "</code>, ";
  if (compare) {
    h << experiments.size() << " experiments compared:</p>\n<ul class=\"meta\">\n";
    for (const ReportedExperiment& e : experiments) {
      h << "<li><b>" << HtmlEscape(e.label) << "</b>: " << DescribeExperiment(e) << "</li>\n";
    }
    h << "</ul>\n<p class=\"meta\">";
  } else {
    h << DescribeExperiment(experiments.front()) << ". ";
  }
  h << "Report spec <code>" << HtmlEscape(fs::path(spec.path).filename().string())
    << "</code>, written " << NowUtc() << ".</p>\n";
  // Contents: the claims, then every figure by its title.
  h << "<nav id=\"contents\"><h2>Contents</h2>\n<ol>\n";
  if (spec.claims) h << "<li><a href=\"#claims\">The paper's claims</a></li>\n";
  h << "<li><a href=\"#figures\">Figures</a>\n<ol>\n";
  for (const RenderedFigure& f : figures) {
    const bool no_data = std::all_of(f.images.begin(), f.images.end(),
                                     [](const RenderedImage& i) { return !i.no_data.empty(); });
    h << "<li><a href=\"#" << HtmlEscape(f.spec->id) << "\">"
      << HtmlEscape(f.spec->title.empty() ? f.spec->id : f.spec->title) << "</a>"
      << (no_data ? " <span class=\"nodata\">(no data)</span>" : "") << "</li>\n";
  }
  h << "</ol></li>\n</ol></nav>\n";
  if (spec.claims) WriteClaims(h, experiments, claims);
  h << "<h2 id=\"figures\">Figures</h2>\n<div class=\"grid\">\n";
  std::vector<std::string> ids;
  ids.reserve(experiments.size());
  for (const ReportedExperiment& e : experiments) ids.push_back(std::to_string(e.id));
  for (const RenderedFigure& f : figures) {
    const bool panels = f.images.size() > 1;
    h << "<figure id=\"" << HtmlEscape(f.spec->id) << "\"" << (panels ? " class=\"wide\"" : "")
      << ">" << (panels ? "<div class=\"panels\">" : "");
    for (const RenderedImage& image : f.images) {
      h << (panels ? "<div>" : "") << "<img src=\"" << HtmlEscape(image.file) << "\" alt=\""
        << HtmlEscape(f.spec->title + (image.label.empty() ? "" : ", " + image.label)) << "\">"
        << image.viewer << (panels ? "</div>" : "");
    }
    h << (panels ? "</div>" : "") << "<figcaption><b>" << HtmlEscape(f.spec->id) << "</b>. "
      << HtmlEscape(f.spec->caption);
    if (panels && f.spec->type == "heatmap" && !f.spec->categorical &&
        (!f.spec->z_min || !f.spec->z_max)) {
      h << " <i>Compared, the experiments' maps share one colour scale, from the smallest to the "
           "largest value of them all.</i>";
    }
    for (const RenderedImage& image : f.images) {
      if (!image.missing.empty()) {
        h << " <span class=\"nodata\">No rows for " << HtmlEscape(Join(image.missing, ", "))
          << ".</span>";
      }
      if (image.no_data.empty()) continue;
      h << " <span class=\"nodata\">No data"
        << (image.label.empty() ? "" : " for " + HtmlEscape(image.label)) << ": "
        << HtmlEscape(image.no_data) << "</span>";
    }
    // Where its numbers come from: the query's rows as a file, and the query itself.
    h << " <span class=\"data\"><a href=\"" << HtmlEscape(f.csv) << "\">data (" << f.rows
      << (f.rows == 1 ? " row" : " rows") << ", CSV)</a>, ";
    // Each image also as vectors (a compared figure's panels each by its experiment).
    for (size_t i = 0; i < f.images.size(); ++i) {
      const RenderedImage& image = f.images[i];
      h << (i == 0 ? "" : ", ") << "<a href=\""
        << HtmlEscape(fs::path(image.file).replace_extension(".svg").string()) << "\">"
        << (f.images.size() == 1 ? std::string("SVG") : "SVG of " + HtmlEscape(image.label))
        << "</a>";
    }
    h << "</span>"
      << "<details><summary>SQL</summary><pre>" << HtmlEscape(f.spec->query) << "</pre><p>";
    if (!compare) {
      h << "with :experiment = " << HtmlEscape(ids.front()) << "; run it with <code>ladder query "
        << HtmlEscape(db) << " \"...\" --experiment " << HtmlEscape(ids.front()) << "</code>";
    } else if (f.per_experiment) {
      h << "run once for each experiment, with :experiment = " << HtmlEscape(Join(ids, ", then "))
        << " and :experiments = " << HtmlEscape(Join(ids, ", "))
        << "; run it with <code>ladder query " << HtmlEscape(db)
        << " \"...\" --experiment ID</code>";
    } else {
      h << "run once, with :experiments = " << HtmlEscape(Join(ids, ", "));
    }
    h << "</p></details></figcaption></figure>\n";
  }
  // Marks the page once loaded with how many of its images the browser could show (read by the
  // headless-browser test); nothing is fetched from anywhere.
  h << "</div>\n<script>\nwindow.addEventListener('load', function () {\n"
       "  var images = document.images, shown = 0;\n"
       "  for (var i = 0; i < images.length; ++i) {\n"
       "    if (images[i].complete && images[i].naturalWidth > 0) ++shown;\n"
       "  }\n"
       "  document.body.setAttribute('data-images-shown', shown + '/' + images.length);\n"
       "});\n</script>\n</body>\n</html>\n";
  std::ofstream out(path);
  out << h.str();
  out.close();
  if (!out) throw InputError("cannot write '" + path + "'; check that the folder is writable");
}

}  // namespace

bool OneOfManyOptima(double optimal_time, const Vec2& a_start, const Vec2& b_start,
                     const Vec2& a_goal, const Vec2& b_goal, double max_speed) {
  const double da = (a_goal - a_start).norm(), db = (b_goal - b_start).norm();
  const double far = std::max(da, db), bound = far / max_speed;
  if (!(max_speed > 0) || !std::isfinite(bound) || !std::isfinite(optimal_time)) return false;
  return std::abs(optimal_time - bound) <= 1e-9 * std::max(1.0, bound) &&
         std::abs(da - db) > 1e-9 * std::max(1.0, far);
}

std::string ShippedSpecPath(const std::string& file) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/ladder/reports" / file;
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  return std::string(LADDER_REPORT_SPEC_DIR) + "/" + file;
}

std::string DefaultSpecPath() {
  return ShippedSpecPath("paper.toml");
}

ReportSummary WriteReport(const ReportOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  // The experiments: the ones asked for, in that order, or the newest. (The tag came with
  // schema 4.)
  const bool has_tag =
      !QueryResultsDb(options.db,
                      "SELECT 1 FROM pragma_table_info('experiments') WHERE name = 'tag'")
           .rows.empty();
  const QueryResult rows = QueryResultsDb(
      options.db,
      std::string("SELECT e.id, e.name, e.status, e.created_at, e.config_sha256, "
                  "e.engine_version, (SELECT count(*) FROM runs r WHERE r.experiment_id = e.id) "
                  "AS runs, ") +
          (has_tag ? "coalesce(e.tag, '')" : "''") +
          " AS tag FROM experiments e ORDER BY e.id DESC");
  if (rows.rows.empty()) {
    throw InputError("the results DB '" + options.db +
                     "' holds no experiment; run a sweep into it "
                     "first (ladder run configs/paper.toml --db " +
                     options.db + ")");
  }
  const auto experiment = [&](const std::vector<Json>& row) {
    ReportedExperiment e;
    e.id = row[0].get<int64_t>();
    for (size_t c = 0; c < rows.columns.size(); ++c) e.row[rows.columns[c]] = row[c];
    e.label =
        Text(e.row["tag"]).empty() ? "experiment " + std::to_string(e.id) : Text(e.row["tag"]);
    return e;
  };
  std::vector<ReportedExperiment> experiments;
  if (options.experiment_ids.empty()) experiments.push_back(experiment(rows.rows.front()));
  for (const int64_t wanted : options.experiment_ids) {
    if (std::any_of(experiments.begin(), experiments.end(),
                    [&](const ReportedExperiment& e) { return e.id == wanted; })) {
      throw InputError("experiment " + std::to_string(wanted) +
                       " is given twice; give each experiment to compare once");
    }
    const auto it = std::find_if(rows.rows.begin(), rows.rows.end(), [&](const auto& row) {
      return row[0].template get<int64_t>() == wanted;
    });
    if (it == rows.rows.end()) {
      throw InputError("the results DB '" + options.db + "' has no experiment " +
                       std::to_string(wanted) + "; see them with: ladder query " + options.db);
    }
    experiments.push_back(experiment(*it));
  }
  // Two experiments of one tag are told apart by their ids.
  for (ReportedExperiment& e : experiments) {
    if (std::count_if(experiments.begin(), experiments.end(),
                      [&](const ReportedExperiment& o) {
                        return Text(o.row["tag"]) == Text(e.row["tag"]);
                      }) > 1 &&
        !Text(e.row["tag"]).empty()) {
      e.label = "experiment " + std::to_string(e.id) + " (" + Text(e.row["tag"]) + ")";
    }
  }
  const bool compare = experiments.size() > 1;
  std::vector<int64_t> ids;
  std::vector<std::string> id_texts;
  ids.reserve(experiments.size());
  id_texts.reserve(experiments.size());
  for (const ReportedExperiment& e : experiments) {
    ids.push_back(e.id);
    id_texts.push_back(std::to_string(e.id));
  }
  // Without --spec: the paper's report, or, for experiments of controllers it does not draw
  // (anything but ALG1 and ALG2, or scenes of more than two robots), the comparison of them.
  std::string spec_path = options.spec;
  ReportSummary summary;
  if (spec_path.empty()) {
    // (robot_count came with schema 3: before it, every run was of the paper's two robots.)
    const QueryResult columns = QueryResultsDb(
        options.db, "SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'robot_count'");
    const bool has_robot_count = !columns.rows.empty() && columns.rows[0][0].is_number_integer() &&
                                 columns.rows[0][0].get<int64_t>() > 0;
    const QueryResult others = QueryResultsDb(
        options.db, "SELECT count(*) FROM runs WHERE experiment_id IN (" + Join(id_texts, ", ") +
                        ") AND (controller NOT IN ('alg1', 'alg2')" +
                        (has_robot_count ? " OR coalesce(robot_count, 2) != 2)" : ")"));
    const bool compare_controllers = !others.rows.empty() &&
                                     others.rows[0][0].is_number_integer() &&
                                     others.rows[0][0].get<int64_t>() > 0;
    spec_path =
        compare_controllers ? ShippedSpecPath("compare-controllers.toml") : DefaultSpecPath();
    if (compare_controllers) {
      summary.note = std::string(compare ? "the experiments have" : "the experiment has") +
                     " controllers the paper's figures do not draw (not ALG1 or ALG2), so "
                     "the report compares them (reports/specs/compare-controllers.toml); give "
                     "--spec reports/specs/paper.toml for the paper's figures";
    }
  }
  const Spec spec = ReadSpec(spec_path);
  // Every query is prepared (and so checked) before anything is drawn or written: once for each
  // experiment if it names :experiment, else once.
  std::vector<std::vector<QueryResult>> results;
  std::vector<std::vector<Part>> parts;
  for (const FigureSpec& f : spec.figures) {
    const bool each = PerExperiment(f.query);
    std::vector<QueryResult>& of_figure = results.emplace_back();
    for (size_t e = 0; e < (each ? experiments.size() : 1); ++e) {
      of_figure.push_back(RunQuery(options.db, Bind(f.query, ids[e], ids), f.where));
      const QueryResult& r = of_figure.back();
      if (f.type == "trajectory")
        Column(r, "run_id", f.where, "trajectory figure needs a column run_id");
      if (f.type == "lines") {
        Column(r, "x", f.where, "lines figure needs columns x and y, and optionally series");
        Column(r, "y", f.where, "lines figure needs columns x and y, and optionally series");
      }
      if (f.type == "heatmap") {
        for (const char* c : {"x", "y", "z"})
          Column(r, c, f.where, "heatmap figure needs columns x, y and z");
      }
    }
    std::vector<Part>& p = parts.emplace_back();
    for (size_t e = 0; e < of_figure.size(); ++e) {
      p.push_back(
          Part{each ? ids[e] : 0, each && compare ? experiments[e].label : "", &of_figure[e]});
    }
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir, ec) || access(options.out_dir.c_str(), W_OK) != 0) {
    throw InputError("cannot write the report into '" + options.out_dir +
                     "': the folder cannot be created or is not writable; choose another -o");
  }
  summary.experiment_id = ids.front();
  summary.experiment_ids = ids;
  const std::string which =
      compare ? "experiments " + Join(id_texts, ", ") : "experiment " + id_texts.front();
  std::vector<RenderedFigure> rendered;
  bool any_viewer = false;  // the page's first viewer carries the viewers' script
  for (size_t k = 0; k < spec.figures.size(); ++k) {
    const FigureSpec& f = spec.figures[k];
    const std::vector<Part>& of_figure = parts[k];
    RenderedFigure out{&f, {}, f.id + ".csv", 0, of_figure.front().experiment != 0};
    for (const Part& p : of_figure) out.rows += p.result->rows.size();
    WriteFigureData((fs::path(options.out_dir) / out.csv).string(), of_figure);
    // The images: one, or for a compared heat map or trajectory one per experiment, each with
    // what it draws (nullopt: drawn as "no data", the reason in the image's no_data).
    struct Drawing {
      RenderedImage image;
      std::optional<Canvas> canvas;
      std::optional<HeatMap> map;
    };
    std::vector<Drawing> drawings;
    const auto empty = [](const Part& p) { return p.result->rows.empty(); };
    if (f.type == "lines" || of_figure.size() == 1) {
      Drawing& d = drawings.emplace_back();
      d.image.file = f.id + ".png";
      if (std::all_of(of_figure.begin(), of_figure.end(), empty)) {
        d.image.no_data = "the query returned no rows for " + which;
      } else if (f.type == "lines") {
        d.canvas = LinesFigure(f, of_figure);
        for (const Part& p : of_figure) {
          if (empty(p) && compare) d.image.missing.push_back(p.label);
        }
      } else if (f.type == "heatmap") {
        d.map = HeatMapFigure(f, of_figure, *of_figure.front().result);
      }
    } else {
      for (const Part& p : of_figure) {
        Drawing& d = drawings.emplace_back();
        d.image.file = f.id + "-e" + std::to_string(p.experiment) + ".png";
        d.image.label = p.label;
        if (empty(p)) {
          d.image.no_data =
              "the query returned no rows for experiment " + std::to_string(p.experiment);
        } else if (f.type == "heatmap") {
          d.map = HeatMapFigure(f, of_figure, *p.result);
          d.map->title = f.title + ": " + p.label;
        }
      }
    }
    // Compared heat maps share one colour scale, unless the spec fixes it.
    if (f.type == "heatmap" && drawings.size() > 1 && !f.categorical) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Drawing& d : drawings) {
        if (!d.map) continue;
        const auto [a, b] = HeatMapRange(*d.map);
        lo = std::min(lo, a);
        hi = std::max(hi, b);
      }
      for (Drawing& d : drawings) {
        if (!d.map) continue;
        if (!f.z_min) d.map->z_min = lo;
        if (!f.z_max) d.map->z_max = hi;
        if (!f.z_min || !f.z_max) d.map->z_label += " (shared scale)";
      }
    }
    for (size_t i = 0; i < drawings.size(); ++i) {
      Drawing& d = drawings[i];
      const Part& p = of_figure[std::min(i, of_figure.size() - 1)];
      // Rows whose every x or y is NULL (or not a number on an axis of numbers) make no cell.
      if (d.map && (d.map->xs.empty() || d.map->ys.empty())) {
        d.map.reset();
        d.image.no_data = "no row has both an x and a y (NULL or not a number)";
      }
      if (d.map) d.canvas = RenderHeatMap(*d.map, f.size);
      if (f.type == "trajectory" && d.image.no_data.empty()) {
        const Json& cell = p.result->rows[0][Column(*p.result, "run_id", f.where, "")];
        if (!cell.is_number_integer()) {
          d.image.no_data = "the query's run_id is not a run id";
        } else {
          const RunInfo run = ReadRun(options.db, cell.get<int64_t>(), f.where);
          const std::optional<TrajectoryView> view = RunView(
              options.db, run, f.source == "optimal", f.overlay_optimal, f.where, &d.image.no_data);
          if (view) {
            TrajectoryView v = *view;
            v.title = d.image.label.empty() ? f.title : f.title + ": " + d.image.label;
            v.snapshots = f.snapshots;
            d.canvas = RenderTrajectory(v, f.size);
            d.image.viewer =
                ViewerFigure(v, fs::path(d.image.file).stem().string() + "-viewer", !any_viewer);
            any_viewer = true;
          }
        }
      }
      if (!d.canvas) {
        d.canvas = RenderMessage(d.image.label.empty() ? f.title : f.title + ": " + d.image.label,
                                 "no data: " + d.image.no_data, f.size);
      }
      if (!d.image.no_data.empty()) ++summary.no_data;
      const std::string file = (fs::path(options.out_dir) / d.image.file).string();
      try {
        d.canvas->WritePng(file);
        d.canvas->WriteSvg(fs::path(file).replace_extension(".svg").string());  // the same drawing
      } catch (const std::exception& e) {
        throw InputError(std::string(e.what()) + "; check that '" + options.out_dir +
                         "' is writable");
      }
      out.images.push_back(d.image);
      ++summary.figures;
    }
    rendered.push_back(out);
  }
  std::vector<std::vector<ClaimResult>> claims;
  summary.claims_checked = spec.claims;
  try {
    if (spec.claims) {
      for (int64_t id : ids) claims.push_back(EvaluateClaims(options.db, id));
    }
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("evaluating the paper's claims: ") + e.what());
  }
  for (const auto& of_experiment : claims) {
    for (const ClaimResult& c : of_experiment) {
      if (c.verdict == Verdict::kHolds) ++summary.claims_hold;
      if (c.verdict == Verdict::kDoesNotHold) ++summary.claims_fail;
      if (c.verdict == Verdict::kNoData) ++summary.claims_no_data;
    }
  }
  summary.index_html = (fs::path(options.out_dir) / "index.html").string();
  WriteIndex(summary.index_html, spec, options.db, experiments, rendered, claims);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

void RenderRun(const RenderOptions& options) {
  const std::string where = "ladder render";
  const RunInfo run = ReadRun(options.db, options.run_id, where);
  std::string missing;
  std::optional<TrajectoryView> view =
      RunView(options.db, run, false, options.optimal, where, &missing);
  if (!view) {
    throw InputError(missing +
                     "; keep it with [run] record (e.g. --set 'run.record=\"all\"') "
                     "and run the sweep again");
  }
  if (options.optimal && !view->overlay) {
    throw InputError("run " + std::to_string(run.id) +
                     " has no optimal motion stored (no [solver], or the solver did not solve it); "
                     "render without --optimal");
  }
  view->title = "run " + std::to_string(run.id);
  const std::string ext = fs::path(options.out).extension().string();
  const fs::path parent = fs::path(options.out).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError("cannot write '" + options.out + "': the folder '" + parent.string() +
                     "' does not exist");
  }
  if (ext == ".png" || ext == ".svg") {
    try {
      const Canvas picture = RenderTrajectory(*view, ImageSize{8.0, 6.0, 150.0});
      if (ext == ".png") {
        picture.WritePng(options.out);
      } else {
        picture.WriteSvg(options.out);
      }
    } catch (const std::runtime_error& e) {
      throw InputError(std::string(e.what()) + "; check that the folder is writable");
    }
    return;
  }
  // The animations: WebM (VP8) and MP4 (H.264) play in browsers; Motion-JPEG in an AVI plays in
  // most desktop players.
  struct VideoFormat {
    const char* ext;
    int api;  // OpenCV's video backend
    int fourcc;
    const char* codec;
    const char* instead;
  };
  const VideoFormat formats[] = {
      {".webm", cv::CAP_FFMPEG, cv::VideoWriter::fourcc('V', 'P', '8', '0'), "VP8 (libvpx)",
       ".mp4 or .avi"},
      {".mp4", cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), "H.264 (libx264)",
       ".webm or .avi"},
      {".avi", cv::CAP_ANY, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), "Motion-JPEG",
       ".webm or .mp4"},
  };
  const auto format = std::find_if(std::begin(formats), std::end(formats),
                                   [&](const VideoFormat& f) { return ext == f.ext; });
  if (format == std::end(formats)) {
    throw InputError("cannot render to '" + options.out +
                     "': give a file ending in .png or .svg (a picture), .webm, .mp4 or .avi (an "
                     "animation)");
  }
  if (!(options.fps > 0 && options.fps <= 240) ||
      !(options.seconds > 0 && options.seconds <= 600)) {
    throw InputError("--fps must be in (0, 240] and --seconds in (0, 600]");
  }
  // Whether the file can be made at all, apart from whether OpenCV has the codec.
  if (!std::ofstream(options.out, std::ios::binary | std::ios::app)) {
    throw RuntimeFailure("cannot write the animation '" + options.out +
                         "': the file cannot be created; check that the folder is writable");
  }
  const ImageSize size{8.0, 6.0, 120.0};
  cv::VideoWriter writer;
  {
    // OpenCV's FFmpeg backend tells stderr that the WebM muxer has no table of codec tags ("tag
    // 0x30385056/'VP80' is not supported with codec id 139 and format 'webm / WebM'") and goes on
    // without one: nothing for the user, who is told below if the writer does not open.
    const bool quiet = ext == ".webm";
    const int saved = quiet ? dup(STDERR_FILENO) : -1;
    const int null = quiet ? open("/dev/null", O_WRONLY | O_CLOEXEC) : -1;
    if (saved >= 0 && null >= 0) {
      std::fflush(stderr);
      dup2(null, STDERR_FILENO);
    }
    writer.open(options.out, format->api, format->fourcc, options.fps,
                cv::Size(size.width_px(), size.height_px()));
    if (saved >= 0 && null >= 0) {
      std::fflush(stderr);
      dup2(saved, STDERR_FILENO);
    }
    if (saved >= 0) close(saved);
    if (null >= 0) close(null);
  }
  if (!writer.isOpened()) {
    std::error_code removed;
    if (fs::is_regular_file(options.out, removed) && fs::file_size(options.out, removed) == 0) {
      fs::remove(options.out, removed);
    }
    throw InputError("cannot write the animation '" + options.out + "': OpenCV here has no " +
                     format->codec + " encoder; write " + format->instead + " instead");
  }
  // --seconds at --fps: that many frames, spread evenly over the motion's samples (a sample shown
  // on several frames when the motion has fewer samples than frames).
  const size_t samples = view->motion.size();
  const size_t frames =
      std::max<size_t>(2, static_cast<size_t>(std::llround(options.fps * options.seconds)));
  std::optional<size_t> drawn;
  cv::Mat frame;
  for (size_t k = 0; k < frames; ++k) {
    const size_t i = (samples - 1) * k / (frames - 1);
    if (drawn != i) frame = RenderTrajectoryFrame(*view, i, size).image().clone();
    drawn = i;
    writer.write(frame);
  }
  writer.release();
}

}  // namespace ladder::reports
