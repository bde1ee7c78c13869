// A dynamic world (paper section 4's flexible mechanism, in physical form): a rigid ladder with
// mass and inertia, joined to each robot by a spring and a damper; velocity-controlled robots with
// a maximum speed and acceleration that yield to the force they sense. The physics is in
// engine/physics/spring_damper_model.h; docs/spring-damper.md gives the model, its parameters and
// units. In a scene of n robots (docs/spring-damper.md, "Scenes of n robots") the ladder is a
// rigid payload with n attachment points and every robot has its own limits; that physics is in
// engine/physics/spring_damper_scene_model.h, and the paper's instance keeps its own model.
#include <gsl/gsl_errno.h>

#include <memory>
#include <mutex>

#include "ladder/plugin.h"
#include "spring_damper_model.h"
#include "spring_damper_scene_model.h"

namespace ladder::spring_damper {

class SpringDamperWorld {
 public:
  static constexpr const char* kName = "spring_damper";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "rigid ladder with mass, spring and damper at each end, robots with speed and acceleration "
      "limits yielding to the sensed force (w = v + k_a f); any scene: a rigid payload with a "
      "spring and damper at each attachment point, each robot with its own limits";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("mass", 1.0, 1e-9, 1e9, "ladder mass (mass units)"),
      DoubleParam("stiffness", 1.0, 0.0, 1e9, "each spring, force per length unit"),
      DoubleParam("damping", 1.0, 0.0, 1e9, "each damper, force per speed unit"),
      DoubleParam("admittance", 0.1, 0.0, 1e6,
                  "robot yields at this speed per force unit (k_a; k_a * stiffness = k / l of "
                  "the ideal spring)"),
      DoubleParam("max_acceleration", 1.0, 1e-9, 1e12,
                  "each robot's acceleration limit, length units per step squared"),
      BoolParam("shared_speed_limit", false,
                "true: scale both robots' velocities together when one is too fast (paper 5.1); "
                "false: each robot limits its own"),
      DoubleParam("substep", 0.05, 1e-6, 1.0, "largest integrator step, in control steps"),
      DoubleParam("tolerance", 1e-9, 1e-14, 1e-3, "integrator error per step (abs and rel)")};
  // Obstacles are the engine's to check; this world only moves the robots and the payload.
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit SpringDamperWorld(const ParamValues& params) {
    static std::once_flag once;  // GSL's failures are reported as errors of the run
    std::call_once(once, [] { gsl_set_error_handler_off(); });
    Parameters p;
    p.mass = params.Double("mass");
    p.stiffness = params.Double("stiffness");
    p.damping = params.Double("damping");
    p.admittance = params.Double("admittance");
    p.max_acceleration = params.Double("max_acceleration");
    p.shared_speed_limit = params.Bool("shared_speed_limit");
    p.substep = params.Double("substep");
    p.tolerance = params.Double("tolerance");
    model_ = std::make_unique<Model>(p);
    scene_model_ = std::make_unique<SceneModel>(p);
  }

  void Reset(const Instance& instance, WorldState* state) {
    model_->Reset(instance);
    model_->Report(state);
  }

  void Step(const Vec2& command_a, const Vec2& command_b, WorldState* state) {
    model_->Step(command_a, command_b);
    model_->Report(state);
  }

  void Reset(const SceneView& scene, SceneState& state) {
    scene_model_->Reset(scene);
    scene_model_->Report(state);
  }

  void Step(const SceneCommands& commands, SceneState& state) {
    scene_model_->Step(commands);
    scene_model_->Report(state);
  }

 private:
  std::unique_ptr<Model> model_;             // the paper's instance: two robots, a rod
  std::unique_ptr<SceneModel> scene_model_;  // a scene: n robots, a rigid payload
};

}  // namespace ladder::spring_damper

LADDER_EXPORT_WORLD(ladder::spring_damper::SpringDamperWorld)
