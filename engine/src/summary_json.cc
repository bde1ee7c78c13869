#include "summary_json.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "reference.h"
#include "results_store.h"
#include "scene_model.h"
#include "text.h"

namespace ladder {
namespace {

using Json = nlohmann::ordered_json;

// A schema bound as JSON: ints as integers, bools as booleans, infinite bounds as null.
Json SchemaValue(const ladder_param_spec& p, double v) {
  if (!std::isfinite(v)) return nullptr;
  if (p.type == LADDER_PARAM_BOOL) return v != 0.0;
  if (p.type == LADDER_PARAM_INT) return static_cast<int64_t>(v);
  return v;
}

// A text the plugin supplies (version, description, docs, default texts), as JSON can hold it:
// nothing checks that a library's strings are UTF-8, and one bad byte must not break the listing
// of every plugin, so bad bytes are written as \xNN.
std::string PluginText(std::string_view text) {
  return EscapeInvalidUtf8(text);
}

Json OptionalBool(const std::optional<bool>& v) {
  return v ? Json(*v) : Json(nullptr);
}

Json Number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace

Json PluginDefaultJson(const PluginInfo& info, uint32_t i) {
  const ladder_param_spec& p = info.table->params[i];
  if (p.type == LADDER_PARAM_STRING) {
    const char* text = info.DefaultText(i);
    return text == nullptr ? Json(nullptr) : Json(PluginText(text));
  }
  return SchemaValue(p, p.default_value);
}

Json PluginBuildJson(const PluginInfo& info) {
  const PluginBuild build = info.Build();
  return Json{{"summary", build.Summary()},
              {"optimised", OptionalBool(build.optimised)},
              {"ndebug", OptionalBool(build.ndebug)}};
}

Json PluginJson(const PluginInfo& info) {
  Json params = Json::array();
  for (uint32_t i = 0; i < info.table->param_count; ++i) {
    const ladder_param_spec& p = info.table->params[i];
    if (p.type == LADDER_PARAM_STRING) {
      params.push_back({{"name", p.name},
                        {"type", ParamTypeName(p.type)},
                        {"default", PluginDefaultJson(info, i)},
                        {"doc", PluginText(p.doc)}});
      continue;
    }
    params.push_back({{"name", p.name},
                      {"type", ParamTypeName(p.type)},
                      {"default", SchemaValue(p, p.default_value)},
                      {"min", SchemaValue(p, p.min_value)},
                      {"max", SchemaValue(p, p.max_value)},
                      {"doc", PluginText(p.doc)}});
  }
  const uint32_t support = info.SceneSupport();
  const uint32_t requires_bits = info.SceneRequires();
  Json requirements = Json::array();
  if ((requires_bits & LADDER_REQUIRES_MAX_ACCEL) != 0) requirements.push_back("max_accel");
  return Json{
      {"kind", KindName(info.kind())},
      {"name", info.name()},
      {"version", PluginText(info.version())},
      {"description", PluginText(info.description())},
      {"path", info.path},
      {"build", PluginBuildJson(info)},
      {"scenes",
       {{"paper", (info.HasPaperFunctions() || info.HasSceneFunctions()) && requires_bits == 0},
        {"scene_functions", info.HasSceneFunctions()},
        {"many_robots", (support & LADDER_SCENE_MANY_ROBOTS) != 0},
        {"unequal_robots", (support & LADDER_SCENE_UNEQUAL_ROBOTS) != 0},
        {"obstacles", (support & LADDER_SCENE_OBSTACLES) != 0},
        {"requires", requirements}}},
      {"params", params}};
}

Json PluginListJson(const PluginRegistry& registry) {
  std::vector<const PluginInfo*> sorted;
  for (const PluginInfo& p : registry.plugins()) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(), [](const PluginInfo* a, const PluginInfo* b) {
    return std::make_pair(a->kind(), a->name()) < std::make_pair(b->kind(), b->name());
  });
  Json all = Json::array();
  for (const PluginInfo* p : sorted) {
    Json j = PluginJson(*p);
    // Every other copy of the same kind and name, in search-path order; this one wins.
    Json copies = Json::array();
    for (const PluginInfo* copy : registry.ShadowedBy(*p)) {
      copies.push_back({{"path", copy->path},
                        {"version", PluginText(copy->version())},
                        {"build", PluginBuildJson(*copy)}});
    }
    j["shadowed"] = copies;
    all.push_back(j);
  }
  return all;
}

Json SingleRunJson(const ExperimentConfig& config, const PointResult& result) {
  const RunRecord& r = result.row;
  const std::optional<ReferenceResult>& reference = result.reference;
  Json out;
  out["name"] = config.name;
  out["status"] = r.status;
  out["steps"] = r.steps;
  out["reached"] = r.reached;
  out["max_sigma"] = r.max_sigma;
  out["mean_sigma"] = r.mean_sigma;
  out["path_length_a"] = r.path_length_a;
  out["path_length_b"] = r.path_length_b;
  out["final_error_a"] = result.final_error_a;
  out["final_error_b"] = result.final_error_b;
  out["wall_us"] = r.wall_us;
  out["error"] = r.error.empty() ? Json(nullptr) : Json(r.error);
  out["controller"] = config.ControllerName();
  out["world"] = config.world.plugin->name();
  out["solver"] = config.solver ? Json(config.solver->plugin->name()) : Json(nullptr);
  out["L"] = r.L;
  out["alpha_deg"] = r.alpha_deg;
  out["beta_deg"] = r.beta_deg;
  if (reference) {
    out["solver_status"] = SolutionStatusName(reference->status);
    out["optimal_time"] = r.optimal_time ? Number(*r.optimal_time) : Json(nullptr);
    out["ratio"] = r.ratio ? Json(*r.ratio) : Json(nullptr);
    out["solver_message"] = reference->message;
  }
  if (result.scene) {
    const SceneRunMetrics& sm = *result.scene;
    Json robots = Json::array();
    for (size_t i = 0; i < sm.robot_count; ++i) {
      robots.push_back({{"path_length", sm.path_length[i]},
                        {"final_error", sm.final_error[i]},
                        {"max_sigma", sm.max_sigma[i]}});
    }
    out["robots"] = robots;
    out["clearance"] = Number(sm.clearance);
    out["collision_step"] = sm.collision_step >= 0 ? Json(sm.collision_step) : Json(nullptr);
    out["collision_part"] = sm.collision_part.empty() ? Json(nullptr) : Json(sm.collision_part);
  }
  out["params"] = config.ResolvedJson();
  return out;
}

}  // namespace ladder
