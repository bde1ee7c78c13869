// The scene library (docs/scenes.md, "The scene library"): `[scene] template = "NAME"` makes a
// scene's obstacles, workspace bounds and the payload's start and goal poses from a few declared
// keys. Each template declares its keys as a plugin declares its parameters (name, type, default,
// range, one-line doc); the config reader checks the values against them, and the generator here
// turns them, the payload and the robots' radius into geometry. Sizes a template derives from the
// payload (a key whose default 0 means "derived") come from the payload's diameter and the
// robots' largest radius, so that the start and goal always fit.
#ifndef LADDER_ENGINE_SCENE_TEMPLATES_H_
#define LADDER_ENGINE_SCENE_TEMPLATES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "instance.h"
#include "ladder/plugin.h"
#include "ladder/scene.h"
#include "scene_model.h"

namespace ladder {

/// What a template is given: the payload's attachment points (in its own frame), the robots'
/// largest radius, and one value per declared key (declaration order; an int key's exact value in
/// `integers`, its double in `numbers`).
struct SceneTemplateInput {
  std::vector<Vec2> payload;
  double robot_radius = 0.0;
  std::vector<double> numbers;
  std::vector<int64_t> integers;
};

/// What a template makes.
struct SceneTemplateOutput {
  std::vector<std::vector<Vec2>> obstacles;
  Vec2 bounds_min = Vec2::Zero(), bounds_max = Vec2::Zero();
  Pose start, goal;  ///< theta in radians
};

/// One template of the library.
struct SceneTemplate {
  const char* name;
  const char* description;
  std::vector<ParamSpec> keys;
  /// @throws InputError when the keys cannot make a scene (the caller adds where).
  SceneTemplateOutput (*generate)(const SceneTemplateInput& input);
};

/// Every template, in the order docs/scenes.md documents them.
const std::vector<SceneTemplate>& SceneTemplates();

/// The template of this name, or null.
const SceneTemplate* FindSceneTemplate(std::string_view name);

/// "corridor-corner, doorway, two-rooms, random-polygons, maze".
std::string SceneTemplateNames();

/// The names of the templates that declare `key`, joined by " and " ("" when none does).
std::string SceneTemplatesDeclaring(std::string_view key);

/// Every key name any template declares (each once).
const std::vector<std::string>& SceneTemplateKeyNames();

/// The scene of a [scene] with a template: the payload of [scene] (or, with `instance`, the paper's
/// segment of instance.ladder_length with robots of the instance's speeds and radius), the
/// template's obstacles followed by [scene]'s own, the template's bounds unless [scene] gives
/// bounds, and the template's start and goal poses unless [scene] gives its own start (start or
/// start_points) or goal; then BuildScene's checks. @throws InputError (the caller adds where).
Scene BuildTemplateScene(const SceneSpec& spec, const InstanceSpec* instance, double dt);

/// The payload's diameter: the largest distance between two attachment points.
double PayloadDiameter(const std::vector<Vec2>& payload);

/// A double in [0, 1) from the raw output of std::mt19937_64 (whose sequence the standard fixes):
/// its top 53 bits times 2^-53, the same on every platform.
double UnitDouble(uint64_t raw);

}  // namespace ladder

#endif  // LADDER_ENGINE_SCENE_TEMPLATES_H_
