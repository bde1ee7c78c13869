// The C++ side of the plugin SDK: write an ordinary class, add one export macro.
//
//   class MyController {
//    public:
//     static constexpr const char* kName = "my_controller";
//     static constexpr const char* kVersion = "1.0.0";
//     static constexpr const char* kDescription = "One line saying what it does";
//     static constexpr ladder::ParamSpec kParams[] = {
//         ladder::DoubleParam("gain", 1.0, 0.0, 10.0, "rotation gain (1/rad)"),
//         ladder::StringParam("log_file", "", "where to log (empty: nowhere)")};
//     explicit MyController(const ladder::ParamValues& params);
//     ladder::Vec2 Compute(const ladder::Observation& observation);  // target velocity
//   };
//   LADDER_EXPORT_CONTROLLER(MyController)
//
// A world implements `void Reset(const ladder::Instance&, ladder::WorldState*)` and
// `void Step(const ladder::Vec2& command_a, const ladder::Vec2& command_b, ladder::WorldState*)`
// and is exported with LADDER_EXPORT_WORLD. A solver implements
// `ladder::Solution Solve(const ladder::Instance&, const ladder::TrajectorySink& sink)` and is
// exported with LADDER_EXPORT_SOLVER. A plugin without parameters declares
// `static constexpr std::array<ladder::ParamSpec, 0> kParams{};`.
//
// The constructor receives values the engine has already checked against kParams (type and
// range), so it only reads them. Any exception thrown by the constructor or a method is caught at
// the library boundary and reported to the engine as an error with its what() text; the engine
// then ends that run with status "error". One object is created per robot (controllers) or per
// run (worlds, solvers); keep all state in the object, never in statics.
//
// A plugin of any kind whose instances use something physical that two runs must not use at
// once (the robots at two endpoints) also implements
// `std::vector<std::string> ExclusiveResources() const`, naming those things (ABI 1.3): the
// engine never runs two instances that name a common resource at the same time, so the plugin
// needs no lock of its own.
#ifndef LADDER_PLUGIN_H_
#define LADDER_PLUGIN_H_

#include <Eigen/Core>
#include <array>
#include <concepts>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "ladder/plugin_abi.h"
#include "ladder/scene.h"

namespace ladder {
/// One declared parameter: the C schema entry plus, for a string parameter, its default text.
/// Build them with DoubleParam, IntParam, BoolParam and StringParam.
struct ParamSpec {
  ladder_param_spec spec;
  const char* default_text = nullptr;  ///< string parameters only
};

constexpr ParamSpec DoubleParam(const char* name, double default_value, double min_value,
                                double max_value, const char* doc) {
  return ParamSpec{{name, LADDER_PARAM_DOUBLE, default_value, min_value, max_value, doc}};
}
constexpr ParamSpec IntParam(const char* name, long long default_value, long long min_value,
                             long long max_value, const char* doc) {
  return ParamSpec{{name, LADDER_PARAM_INT, static_cast<double>(default_value),
                    static_cast<double>(min_value), static_cast<double>(max_value), doc}};
}
constexpr ParamSpec BoolParam(const char* name, bool default_value, const char* doc) {
  return ParamSpec{{name, LADDER_PARAM_BOOL, default_value ? 1.0 : 0.0, 0.0, 1.0, doc}};
}
/// A text parameter (ABI 1.1), e.g. a network endpoint or a file name.
constexpr ParamSpec StringParam(const char* name, const char* default_text, const char* doc) {
  return ParamSpec{{name, LADDER_PARAM_STRING, 0.0, 0.0, 0.0, doc}, default_text};
}

/// Read-only view of the validated parameter values handed to a plugin's constructor.
class ParamValues {
 public:
  /// `texts` may be NULL (a host of ABI 1.0); then string parameters read as their defaults.
  ParamValues(const ParamSpec* specs, uint32_t count, const double* values,
              const char* const* texts = nullptr)
      : specs_(specs), count_(count), values_(values), texts_(texts) {}

  /// @throws std::invalid_argument if `name` is not a declared parameter.
  double Double(std::string_view name) const { return values_[IndexOf(name)]; }
  long long Int(std::string_view name) const {
    return static_cast<long long>(values_[IndexOf(name)]);
  }
  bool Bool(std::string_view name) const { return values_[IndexOf(name)] != 0.0; }
  /// @throws std::invalid_argument if `name` is not a declared string parameter.
  std::string String(std::string_view name) const {
    const uint32_t i = IndexOf(name);
    if (specs_[i].spec.type != LADDER_PARAM_STRING) {
      throw std::invalid_argument("plugin asked for parameter '" + std::string(name) +
                                  "' as a string, but it is not declared as one");
    }
    if (texts_ != nullptr && texts_[i] != nullptr) return texts_[i];
    return specs_[i].default_text != nullptr ? specs_[i].default_text : "";
  }

 private:
  uint32_t IndexOf(std::string_view name) const {
    for (uint32_t i = 0; i < count_; ++i) {
      if (name == specs_[i].spec.name) return i;
    }
    throw std::invalid_argument("plugin asked for undeclared parameter '" + std::string(name) +
                                "'");
  }
  const ParamSpec* specs_;
  uint32_t count_;
  const double* values_;
  const char* const* texts_;
};

/// What one robot's controller sees (see ladder_observation): "self" is the driven robot.
struct Observation {
  Vec2 self_position;
  Vec2 other_position;
  Vec2 self_goal;
  Vec2 other_goal;
  Vec2 spring;
  Vec2 force;
  double ladder_length;
  double robot_radius;
  double max_speed;
  double dt;
};

struct Instance {
  Vec2 a_start;
  Vec2 b_start;
  Vec2 a_goal;
  Vec2 b_goal;
  double ladder_length;
  double robot_radius;
  double max_speed;
  double dt;
};

inline ladder_instance ToC(const Instance& i) {
  return ladder_instance{ToC(i.a_start),  ToC(i.b_start), ToC(i.a_goal), ToC(i.b_goal),
                         i.ladder_length, i.robot_radius, i.max_speed,   i.dt};
}

/// What a world reports; index 0 is robot A, 1 is robot B.
struct WorldState {
  std::array<Vec2, 2> position;
  std::array<Vec2, 2> ladder_end;
  std::array<Vec2, 2> spring;
  std::array<Vec2, 2> force;
};

struct Solution {
  ladder_solution_status status = LADDER_SOLUTION_UNSOLVED;
  double optimal_time = 0.0;
  double c = 0.0;
  double delta = 0.0;
  bool b_is_robot_b = true;
  bool counterclockwise = true;
  std::string message;
  // ABI 1.6, for numerical solvers (see ladder_solution): NaN and -1 are "not given".
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  int iterations = -1;
  int mesh_intervals = -1;
};

/// Receives sampled reference trajectories (t, A, B); a no-op when the host asked for none.
class TrajectorySink {
 public:
  TrajectorySink(ladder_trajectory_sink fn, void* context, double sample_dt)
      : fn_(fn), context_(context), sample_dt_(sample_dt) {}
  bool wanted() const { return fn_ != nullptr; }
  double sample_dt() const { return sample_dt_; }
  void operator()(double t, const Vec2& a, const Vec2& b) const {
    if (fn_ != nullptr) fn_(context_, t, ToC(a), ToC(b));
  }

 private:
  ladder_trajectory_sink fn_;
  void* context_;
  double sample_dt_;
};

/// Receives a sampled reference motion of n robots (ABI 1.4): (t, every robot's position).
class SceneTrajectorySink {
 public:
  SceneTrajectorySink(ladder_scene_trajectory_sink fn, void* context, double sample_dt)
      : fn_(fn), context_(context), sample_dt_(sample_dt) {}
  bool wanted() const { return fn_ != nullptr; }
  double sample_dt() const { return sample_dt_; }
  void operator()(double t, const std::vector<Vec2>& positions) const {
    if (fn_ == nullptr) return;
    std::vector<ladder_vec2> c;
    c.reserve(positions.size());
    for (const Vec2& p : positions) c.push_back(ToC(p));
    fn_(context_, t, c.data(), static_cast<uint32_t>(c.size()));
  }

 private:
  ladder_scene_trajectory_sink fn_;
  void* context_;
  double sample_dt_;
};

namespace internal {

// Copies `text` into a caller's buffer; a text that does not fit ends in "..." so that a reader
// knows it was cut.
inline void WriteError(char* buffer, size_t size, const char* text) {
  if (buffer == nullptr || size == 0) return;
  if (text == nullptr) text = "";
  const size_t length = std::strlen(text);
  if (length < size) {
    std::memcpy(buffer, text, length + 1);
    return;
  }
  std::memcpy(buffer, text, size - 1);
  buffer[size - 1] = '\0';
  if (size > 4) std::memcpy(buffer + size - 4, "...", 4);
}

// Runs `body`, turning any exception into LADDER_ERROR plus its message.
template <class Body>
int32_t Guard(char* error, size_t error_size, Body&& body) noexcept {
  try {
    body();
    return LADDER_OK;
  } catch (const std::exception& e) {
    WriteError(error, error_size, e.what());
  } catch (...) {
    WriteError(error, error_size, "plugin threw a non-standard exception");
  }
  return LADDER_ERROR;
}

inline Observation FromC(const ladder_observation& o) {
  return Observation{ToVec2(o.self_position),
                     ToVec2(o.other_position),
                     ToVec2(o.self_goal),
                     ToVec2(o.other_goal),
                     ToVec2(o.spring),
                     ToVec2(o.force),
                     o.ladder_length,
                     o.robot_radius,
                     o.max_speed,
                     o.dt};
}

inline Instance FromC(const ladder_instance& i) {
  return Instance{ToVec2(i.a_start), ToVec2(i.b_start), ToVec2(i.a_goal), ToVec2(i.b_goal),
                  i.ladder_length,   i.robot_radius,    i.max_speed,      i.dt};
}

inline void WriteState(const WorldState& s, ladder_world_state* out) {
  for (int r = 0; r < 2; ++r) {
    out->position[r] = ToC(s.position[r]);
    out->ladder_end[r] = ToC(s.ladder_end[r]);
    out->spring[r] = ToC(s.spring[r]);
    out->force[r] = ToC(s.force[r]);
  }
}

// The C schema of a class's kParams: its ladder_param_spec entries and default texts, as the
// table's two parallel arrays.
template <class T>
struct Schema {
  static constexpr size_t kCount = std::size(T::kParams);
  static constexpr std::array<ladder_param_spec, kCount> kSpecs = [] {
    std::array<ladder_param_spec, kCount> out{};
    for (size_t i = 0; i < kCount; ++i) out[i] = T::kParams[i].spec;
    return out;
  }();
  static constexpr std::array<const char*, kCount> kTexts = [] {
    std::array<const char*, kCount> out{};
    for (size_t i = 0; i < kCount; ++i) out[i] = T::kParams[i].default_text;
    return out;
  }();
};

// Whether T names exclusive resources: `std::vector<std::string> ExclusiveResources() const`.
template <class T, class = void>
struct NamesExclusiveResources : std::false_type {};
template <class T>
struct NamesExclusiveResources<T,
                               std::void_t<decltype(std::declval<const T&>().ExclusiveResources())>>
    : std::true_type {};

// What a class provides (ABI 1.4): the paper's entry points, the scene's, the scenes it handles.
template <class T>
concept PaperController = requires(T& t, const Observation& o) {
  { t.Compute(o) } -> std::convertible_to<Vec2>;
};
template <class T>
concept SceneController = requires(T& t, const SceneObservation& o) {
  { t.Compute(o) } -> std::convertible_to<Vec2>;
};
template <class T>
concept PaperWorld = requires(T& t, const Instance& i, const Vec2& c, WorldState* s) {
  t.Reset(i, s);
  t.Step(c, c, s);
};
template <class T>
concept SceneWorld = requires(T& t, const SceneView& v, const SceneCommands& c, SceneState& s) {
  t.Reset(v, s);
  t.Step(c, s);
};
template <class T>
concept PaperSolver = requires(T& t, const Instance& i, const TrajectorySink& k) {
  { t.Solve(i, k) } -> std::convertible_to<Solution>;
};
template <class T>
concept SceneSolver = requires(T& t, const SceneView& v, const SceneTrajectorySink& k) {
  { t.Solve(v, k) } -> std::convertible_to<Solution>;
};
template <class T>
constexpr uint32_t SceneSupport() {
  if constexpr (requires { T::kSceneSupport; }) {
    return static_cast<uint32_t>(T::kSceneSupport);
  } else {
    return 0u;
  }
}

template <class T>
constexpr uint32_t SceneRequires() {
  if constexpr (requires { T::kSceneRequires; }) {
    return static_cast<uint32_t>(T::kSceneRequires);
  } else {
    return 0u;
  }
}

template <class T>
struct Common {
  // ABI 1.3: the names, each ended by a newline, NUL-terminated.
  static int32_t ExclusiveResources(void* self, char* names, size_t names_size, char* error,
                                    size_t error_size) noexcept {
    return Guard(error, error_size, [&] {
      std::string list;
      for (const std::string& name : static_cast<const T*>(self)->ExclusiveResources()) {
        if (name.empty() || name.find_first_of(std::string_view("\n\0", 2)) != std::string::npos) {
          throw std::invalid_argument(
              "an exclusive resource's name must be a non-empty text "
              "without newline or NUL");
        }
        list += name;
        list += '\n';
      }
      if (list.size() + 1 > names_size) {
        throw std::length_error("the names of the exclusive resources take " +
                                std::to_string(list.size() + 1) + " bytes; the engine gives " +
                                std::to_string(names_size));
      }
      std::memcpy(names, list.c_str(), list.size() + 1);
    });
  }

  static void* CreateWithTexts(const double* values, const char* const* texts, uint32_t count,
                               char* error, size_t error_size) {
    T* created = nullptr;
    const int32_t rc = Guard(error, error_size, [&] {
      created = new T(ParamValues(std::data(T::kParams), count, values, texts));
    });
    return rc == LADDER_OK ? created : nullptr;
  }
  static void* Create(const double* values, uint32_t count, char* error, size_t error_size) {
    return CreateWithTexts(values, nullptr, count, error, error_size);
  }
  static void Destroy(void* self) { delete static_cast<T*>(self); }

  static ladder_plugin Header(ladder_kind kind, uint32_t build_flags) {
    ladder_plugin table{};
    table.abi_major = LADDER_ABI_MAJOR;
    table.abi_minor = LADDER_ABI_MINOR;
    table.struct_size = sizeof(ladder_plugin);
    table.kind = kind;
    table.name = T::kName;
    table.version = T::kVersion;
    table.description = T::kDescription;
    constexpr size_t count = Schema<T>::kCount;
    table.params = count == 0 ? nullptr : Schema<T>::kSpecs.data();
    table.param_count = static_cast<uint32_t>(count);
    table.create = &Create;
    table.destroy = &Destroy;
    table.param_default_texts = count == 0 ? nullptr : Schema<T>::kTexts.data();
    table.create_with_texts = &CreateWithTexts;
    table.build_flags = build_flags;
    if constexpr (NamesExclusiveResources<T>::value) {
      table.exclusive_resources = &ExclusiveResources;
    }
    table.scene_support = SceneSupport<T>();
    table.scene_requires = SceneRequires<T>();
    return table;
  }
};

inline void WriteSolution(const Solution& s, ladder_solution* out) {
  out->status = s.status;
  out->optimal_time = s.optimal_time;
  out->c = s.c;
  out->delta = s.delta;
  out->b_is_robot_b = s.b_is_robot_b ? 1 : 0;
  out->counterclockwise = s.counterclockwise ? 1 : 0;
  WriteError(out->message, sizeof(out->message), s.message.c_str());
  if (out->struct_size >= LADDER_SOLUTION_SIZE_V1_6) {  // a host of ABI 1.6 or later
    out->lower_bound = s.lower_bound;
    out->iterations = s.iterations;
    out->mesh_intervals = s.mesh_intervals;
  }
}

template <class T>
struct ControllerAdapter {
  static_assert(PaperController<T> || SceneController<T>,
                "a controller implements Vec2 Compute(const Observation&), "
                "Vec2 Compute(const SceneObservation&), or both");
  static int32_t Compute(void* self, const ladder_observation* observation, ladder_vec2* velocity,
                         char* error, size_t error_size) noexcept {
    if constexpr (PaperController<T>) {
      return Guard(error, error_size,
                   [&] { *velocity = ToC(static_cast<T*>(self)->Compute(FromC(*observation))); });
    } else {
      return LADDER_ERROR;
    }
  }
  static int32_t ComputeScene(void* self, const ladder_scene_observation* observation,
                              ladder_vec2* velocity, char* error, size_t error_size) noexcept {
    if constexpr (SceneController<T>) {
      return Guard(error, error_size, [&] {
        *velocity = ToC(static_cast<T*>(self)->Compute(SceneObservation(*observation)));
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static const ladder_plugin* Table(uint32_t build_flags) {
    static const ladder_plugin table = [build_flags] {
      ladder_plugin t = Common<T>::Header(LADDER_KIND_CONTROLLER, build_flags);
      if constexpr (PaperController<T>) t.controller_compute = &Compute;
      if constexpr (SceneController<T>) t.controller_compute_scene = &ComputeScene;
      return t;
    }();
    return &table;
  }
};

template <class T>
struct WorldAdapter {
  static_assert(PaperWorld<T> || SceneWorld<T>,
                "a world implements Reset(const Instance&, WorldState*) and "
                "Step(const Vec2&, const Vec2&, WorldState*), or Reset(const SceneView&, "
                "SceneState&) and Step(const SceneCommands&, SceneState&), or both");
  static int32_t Reset(void* self, const ladder_instance* instance, ladder_world_state* state,
                       char* error, size_t error_size) noexcept {
    if constexpr (PaperWorld<T>) {
      return Guard(error, error_size, [&] {
        WorldState s;
        static_cast<T*>(self)->Reset(FromC(*instance), &s);
        WriteState(s, state);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static int32_t Step(void* self, const ladder_vec2* commands, ladder_world_state* state,
                      char* error, size_t error_size) noexcept {
    if constexpr (PaperWorld<T>) {
      return Guard(error, error_size, [&] {
        WorldState s;
        static_cast<T*>(self)->Step(ToVec2(commands[0]), ToVec2(commands[1]), &s);
        WriteState(s, state);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static int32_t ResetScene(void* self, const ladder_scene* scene, ladder_scene_state* state,
                            char* error, size_t error_size) noexcept {
    if constexpr (SceneWorld<T>) {
      return Guard(error, error_size, [&] {
        state->contact = -1;
        SceneState s(*state);
        static_cast<T*>(self)->Reset(SceneView(*scene), s);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static int32_t StepScene(void* self, const ladder_vec2* commands, ladder_scene_state* state,
                           char* error, size_t error_size) noexcept {
    if constexpr (SceneWorld<T>) {
      return Guard(error, error_size, [&] {
        SceneState s(*state);
        static_cast<T*>(self)->Step(SceneCommands(commands, state->robot_count), s);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static const ladder_plugin* Table(uint32_t build_flags) {
    static const ladder_plugin table = [build_flags] {
      ladder_plugin t = Common<T>::Header(LADDER_KIND_WORLD, build_flags);
      if constexpr (PaperWorld<T>) {
        t.world_reset = &Reset;
        t.world_step = &Step;
      }
      if constexpr (SceneWorld<T>) {
        t.world_reset_scene = &ResetScene;
        t.world_step_scene = &StepScene;
      }
      return t;
    }();
    return &table;
  }
};

template <class T>
struct SolverAdapter {
  static_assert(PaperSolver<T> || SceneSolver<T>,
                "a solver implements Solution Solve(const Instance&, const TrajectorySink&), "
                "Solution Solve(const SceneView&, const SceneTrajectorySink&), or both");
  static int32_t Solve(void* self, const ladder_instance* instance, ladder_solution* out,
                       char* error, size_t error_size) noexcept {
    if constexpr (PaperSolver<T>) {
      return Guard(error, error_size, [&] {
        if (out->struct_size < LADDER_SOLUTION_SIZE_V1_0) {
          throw std::invalid_argument("host's ladder_solution is smaller than ABI 1.0's");
        }
        const TrajectorySink sink(out->sink, out->sink_context, out->sample_dt);
        WriteSolution(static_cast<T*>(self)->Solve(FromC(*instance), sink), out);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static int32_t SolveScene(void* self, const ladder_scene* scene, ladder_solution* out,
                            char* error, size_t error_size) noexcept {
    if constexpr (SceneSolver<T>) {
      return Guard(error, error_size, [&] {
        if (out->struct_size < LADDER_SOLUTION_SIZE_V1_4) {
          throw std::invalid_argument("host's ladder_solution is smaller than ABI 1.4's");
        }
        const SceneTrajectorySink sink(out->scene_sink, out->scene_sink_context, out->sample_dt);
        const bool has_query = out->struct_size >= LADDER_SOLUTION_SIZE_V1_6 + sizeof(void*);
        const SceneView view(*scene, has_query ? out->pose_query : nullptr);
        WriteSolution(static_cast<T*>(self)->Solve(view, sink), out);
      });
    } else {
      return LADDER_ERROR;
    }
  }
  static const ladder_plugin* Table(uint32_t build_flags) {
    static const ladder_plugin table = [build_flags] {
      ladder_plugin t = Common<T>::Header(LADDER_KIND_SOLVER, build_flags);
      if constexpr (PaperSolver<T>) t.solver_solve = &Solve;
      if constexpr (SceneSolver<T>) t.solver_solve_scene = &SolveScene;
      return t;
    }();
    return &table;
  }
};

}  // namespace internal
}  // namespace ladder

// How the plugin's own translation unit is compiled (the table's build_flags, ABI 1.2): the
// export macro below expands in the plugin's source, so these are the plugin's compiler flags,
// not the engine's. `ladder plugins` shows them and `ladder run` warns about an unoptimised one.
#ifdef __OPTIMIZE__
#define LADDER_INTERNAL_BUILD_OPTIMISED LADDER_BUILD_OPTIMISED
#else
#define LADDER_INTERNAL_BUILD_OPTIMISED 0u
#endif
#ifdef NDEBUG
#define LADDER_INTERNAL_BUILD_NDEBUG LADDER_BUILD_NDEBUG
#else
#define LADDER_INTERNAL_BUILD_NDEBUG 0u
#endif
#define LADDER_INTERNAL_BUILD_FLAGS \
  (LADDER_BUILD_KNOWN | LADDER_INTERNAL_BUILD_OPTIMISED | LADDER_INTERNAL_BUILD_NDEBUG)

// The host passes its ABI major; this SDK serves exactly LADDER_ABI_MAJOR and says so in the table,
// so the host, not the plugin, decides about compatibility and can explain a refusal.
#define LADDER_INTERNAL_EXPORT(Adapter, Class)                                                \
  extern "C" __attribute__((visibility("default"))) const ladder_plugin* ladder_plugin_entry( \
      uint32_t host_abi_major) {                                                              \
    (void)host_abi_major;                                                                     \
    return ::ladder::internal::Adapter<Class>::Table(LADDER_INTERNAL_BUILD_FLAGS);            \
  }

/// Exports `Class` as this library's controller plugin.
#define LADDER_EXPORT_CONTROLLER(Class) LADDER_INTERNAL_EXPORT(ControllerAdapter, Class)
/// Exports `Class` as this library's world plugin.
#define LADDER_EXPORT_WORLD(Class) LADDER_INTERNAL_EXPORT(WorldAdapter, Class)
/// Exports `Class` as this library's solver plugin.
#define LADDER_EXPORT_SOLVER(Class) LADDER_INTERNAL_EXPORT(SolverAdapter, Class)

#endif  // LADDER_PLUGIN_H_
