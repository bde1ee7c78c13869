// `ladder new-plugin KIND NAME [-o DIR]`: writes a small, buildable plugin project that uses the
// installed SDK (find_package(Ladder)): the plugin class with its parameters, a GoogleTest that
// loads the built library through the C ABI, a README and a config that runs it.
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>

#include "commands.h"
#include "error.h"
#include "plugin_registry.h"
#include "text.h"
#include "version.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;

// "my_ctrl" -> "MyCtrl".
std::string CamelCase(const std::string& name) {
  std::string out;
  bool upper = true;
  for (char c : name) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out.empty() || std::isdigit(static_cast<unsigned char>(out[0])) ? "P" + out : out;
}

std::string Substitute(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values) {
    const std::string token = "@" + key + "@";
    for (size_t at = text.find(token); at != std::string::npos;
         at = text.find(token, at + value.size())) {
      text.replace(at, token.size(), value);
    }
  }
  return text;
}

// The install prefix of the running ladder, if it is an installed one (it has the CMake package).
std::string InstalledPrefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path prefix = exe.parent_path().parent_path();
  return fs::is_regular_file(prefix / "lib/cmake/Ladder/LadderConfig.cmake", ec)
             ? prefix.lexically_normal().string()
             : "";
}

const char* kCMakeLists = R"(# The @KIND@ plugin '@NAME@', built against an installed ladder:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ladder's install prefix>
#   cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(@NAME@ VERSION 0.1.0 LANGUAGES CXX)
# Without a build type CMake compiles with no optimisation, and a plugin runs many times slower:
# Release unless another is asked for (-DCMAKE_BUILD_TYPE=Debug to step through it).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Ladder @ABI_MAJOR@ REQUIRED)  # Ladder::sdk and ladder_add_plugin()

# build/lib/ladder/plugins/@NAME@.so; `cmake --install` puts it in <prefix>/lib/ladder/plugins.
ladder_add_plugin(@NAME@ KIND @KIND@ SOURCES src/@NAME@.cc)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(@NAME@_test test/@NAME@_test.cc)
target_link_libraries(@NAME@_test PRIVATE Ladder::sdk GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_definitions(@NAME@_test PRIVATE
  PLUGIN_LIBRARY="$<TARGET_FILE:ladder_plugin_@NAME@>")
add_dependencies(@NAME@_test ladder_plugin_@NAME@)
gtest_discover_tests(@NAME@_test)
)";

const char* kControllerSource =
    R"(// @NAME@: a controller plugin for ladder. Each robot runs one instance: it sees its own
// position, its partner's, both goals, its spring and force (ladder::Observation) and returns its
// target velocity. Replace Compute with your algorithm; keep all state in the object.
#include <algorithm>
#include <cmath>

#include "ladder/plugin.h"

class @CLASS@ {
 public:
  static constexpr const char* kName = "@NAME@";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDescription = "drives straight to the goal at a fraction of v";
  static constexpr ladder::ParamSpec kParams[] = {
      ladder::DoubleParam("gain", 1.0, 0.0, 1.0, "fraction of the maximum speed v")};

  explicit @CLASS@(const ladder::ParamValues& params) : gain_(params.Double("gain")) {}

  ladder::Vec2 Compute(const ladder::Observation& o) const {
    const ladder::Vec2 to_goal = o.self_goal - o.self_position;
    const double distance = to_goal.norm();
    if (distance == 0.0) return ladder::Vec2::Zero();
    // Never overshoot: at most the remaining distance in one step.
    const double speed = std::min(gain_ * o.max_speed, distance / o.dt);
    return to_goal * (speed / distance);
  }

 private:
  double gain_;
};

LADDER_EXPORT_CONTROLLER(@CLASS@)
)";

const char* kWorldSource =
    R"(// @NAME@: a world plugin for ladder. Reset places the robots at an instance's start; Step moves
// them by the two commanded velocities and reports positions, ladder ends, springs and forces.
// This one is kinematic: each robot moves exactly as commanded and holds its end of a ladder
// laid along the line between them; the spring is that end minus the position (zero while the
// robots keep the ladder's length) and the force is stiffness times the spring. Replace Step with
// your physics; keep all state in the object.
#include <array>

#include "ladder/plugin.h"

class @CLASS@ {
 public:
  static constexpr const char* kName = "@NAME@";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDescription = "kinematic robots holding a ladder along their line";
  static constexpr ladder::ParamSpec kParams[] = {
      ladder::DoubleParam("stiffness", 1.0, 0.0, 1e6, "force per unit of spring stretch")};

  explicit @CLASS@(const ladder::ParamValues& params) : stiffness_(params.Double("stiffness")) {}

  void Reset(const ladder::Instance& instance, ladder::WorldState* state) {
    length_ = instance.ladder_length;
    dt_ = instance.dt;
    position_ = {instance.a_start, instance.b_start};
    Report(state);
  }

  void Step(const ladder::Vec2& command_a, const ladder::Vec2& command_b,
            ladder::WorldState* state) {
    position_[0] += command_a * dt_;
    position_[1] += command_b * dt_;
    Report(state);
  }

 private:
  void Report(ladder::WorldState* state) const {
    const ladder::Vec2 middle = (position_[0] + position_[1]) / 2.0;
    ladder::Vec2 axis = position_[0] - position_[1];
    axis = axis.norm() > 0.0 ? ladder::Vec2(axis.normalized()) : ladder::Vec2(1.0, 0.0);
    for (int r = 0; r < 2; ++r) {
      state->position[r] = position_[r];
      state->ladder_end[r] = middle + (r == 0 ? 0.5 : -0.5) * length_ * axis;
      state->spring[r] = state->ladder_end[r] - position_[r];
      state->force[r] = stiffness_ * state->spring[r];
    }
  }

  double stiffness_;
  double length_ = 0.0;
  double dt_ = 1.0;
  std::array<ladder::Vec2, 2> position_;
};

LADDER_EXPORT_WORLD(@CLASS@)
)";

const char* kSolverSource =
    R"(// @NAME@: a solver plugin for ladder. Solve returns a reference time for an instance (the engine
// stores it as optimal_time and ratio = steps / optimal_time). This one returns a lower bound:
// the longer of the two robots' straight-line distances at top speed, which no motion can beat.
// Replace Solve with your method; keep all state in the object.
#include <algorithm>
#include <string>

#include "ladder/plugin.h"

class @CLASS@ {
 public:
  static constexpr const char* kName = "@NAME@";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDescription = "lower bound: the longer straight distance over v";
  static constexpr ladder::ParamSpec kParams[] = {
      ladder::DoubleParam("margin", 1.0, 1.0, 10.0, "factor applied to the bound")};

  explicit @CLASS@(const ladder::ParamValues& params) : margin_(params.Double("margin")) {}

  ladder::Solution Solve(const ladder::Instance& i, const ladder::TrajectorySink&) const {
    const double distance =
        std::max((i.a_goal - i.a_start).norm(), (i.b_goal - i.b_start).norm());
    ladder::Solution s;
    s.status = LADDER_SOLUTION_THEOREM1;  // "the lower bound": replace with your own verdict
    s.optimal_time = margin_ * distance / i.max_speed;
    s.message = "straight-line lower bound x " + std::to_string(margin_);
    return s;
  }

 private:
  double margin_;
};

LADDER_EXPORT_SOLVER(@CLASS@)
)";

const char* kTestHead =
    R"(// @NAME@ through its built library and the C ABI, exactly as ladder loads it.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ladder/plugin_abi.h"

namespace {

class Library {
 public:
  Library() : handle_(dlopen(PLUGIN_LIBRARY, RTLD_NOW | RTLD_LOCAL)) {}
  ~Library() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  const ladder_plugin* Table() const {
    if (handle_ == nullptr) return nullptr;
    auto entry = reinterpret_cast<ladder_plugin_entry_fn>(dlsym(handle_, LADDER_ENTRY_SYMBOL));
    return entry == nullptr ? nullptr : entry(LADDER_ABI_MAJOR);
  }

 private:
  void* handle_;
};

// One object made with the schema's defaults, destroyed at the end of the scope.
class Object {
 public:
  explicit Object(const ladder_plugin* t) : table_(t) {
    std::vector<double> values;
    std::vector<const char*> texts;
    for (uint32_t i = 0; i < t->param_count; ++i) {
      values.push_back(t->params[i].default_value);
      texts.push_back(t->param_default_texts == nullptr ? nullptr : t->param_default_texts[i]);
    }
    self_ = t->create_with_texts(values.data(), texts.data(), t->param_count, error_,
                                 sizeof error_);
  }
  ~Object() {
    if (self_ != nullptr) table_->destroy(self_);
  }
  void* get() const { return self_; }
  const char* error() const { return error_; }

 private:
  const ladder_plugin* table_;
  void* self_ = nullptr;
  char error_[512] = "";
};

TEST(@CLASS@, TheLibraryIsAUsablePluginOfThisAbi) {
  const Library library;
  const ladder_plugin* t = library.Table();
  ASSERT_NE(t, nullptr) << dlerror();
  EXPECT_EQ(t->abi_major, LADDER_ABI_MAJOR);
  EXPECT_GE(t->struct_size, LADDER_PLUGIN_MIN_SIZE_V1_1);
  EXPECT_EQ(t->kind, @KIND_CODE@);
  EXPECT_STREQ(t->name, "@NAME@");
  const Object object(t);
  EXPECT_NE(object.get(), nullptr) << object.error();
}

)";

const char* kControllerTest = R"(// Towards the goal, never faster than v, and at rest on the goal.
TEST(@CLASS@, DrivesTowardsTheGoalWithinTheSpeedLimit) {
  const Library library;
  const ladder_plugin* t = library.Table();
  ASSERT_NE(t, nullptr);
  const Object object(t);
  ASSERT_NE(object.get(), nullptr) << object.error();
  ladder_observation o{};
  o.self_position = {0, 0};
  o.other_position = {0, -100};
  o.self_goal = {300, 0};
  o.other_goal = {300, -100};
  o.ladder_length = 100;
  o.robot_radius = 10;
  o.max_speed = 1;
  o.dt = 1;
  ladder_vec2 v{};
  char error[512] = "";
  ASSERT_EQ(t->controller_compute(object.get(), &o, &v, error, sizeof error), LADDER_OK) << error;
  EXPECT_GT(v.x, 0.0);
  EXPECT_LE(std::hypot(v.x, v.y), o.max_speed + 1e-12);
  o.self_position = o.self_goal;
  ASSERT_EQ(t->controller_compute(object.get(), &o, &v, error, sizeof error), LADDER_OK) << error;
  EXPECT_EQ(std::hypot(v.x, v.y), 0.0);
}

}  // namespace
)";

const char* kWorldTest = R"(// Reset reports the start; a step moves the robots by the commands.
TEST(@CLASS@, ResetsToTheStartAndMovesByTheCommands) {
  const Library library;
  const ladder_plugin* t = library.Table();
  ASSERT_NE(t, nullptr);
  const Object object(t);
  ASSERT_NE(object.get(), nullptr) << object.error();
  const ladder_instance instance{{0, 100}, {0, 0}, {300, 100}, {300, 0}, 100, 10, 1, 1};
  ladder_world_state s{};
  char error[512] = "";
  ASSERT_EQ(t->world_reset(object.get(), &instance, &s, error, sizeof error), LADDER_OK) << error;
  EXPECT_DOUBLE_EQ(s.position[0].y, 100.0);
  EXPECT_DOUBLE_EQ(s.position[1].y, 0.0);
  const ladder_vec2 commands[2] = {{1, 0}, {1, 0}};
  ASSERT_EQ(t->world_step(object.get(), commands, &s, error, sizeof error), LADDER_OK) << error;
  EXPECT_DOUBLE_EQ(s.position[0].x, 1.0);
  EXPECT_DOUBLE_EQ(s.position[1].x, 1.0);
  EXPECT_NEAR(std::hypot(s.spring[0].x, s.spring[0].y), 0.0, 1e-9);
}

}  // namespace
)";

const char* kSolverTest =
    R"(// No motion can take less than the longer straight distance at top speed.
TEST(@CLASS@, GivesATimeNoShorterThanTheStraightLineBound) {
  const Library library;
  const ladder_plugin* t = library.Table();
  ASSERT_NE(t, nullptr);
  const Object object(t);
  ASSERT_NE(object.get(), nullptr) << object.error();
  const ladder_instance instance{{0, 100}, {0, 0}, {300, 100}, {400, 0}, 100, 10, 1, 1};
  ladder_solution s{};
  s.struct_size = sizeof s;
  char error[512] = "";
  ASSERT_EQ(t->solver_solve(object.get(), &instance, &s, error, sizeof error), LADDER_OK) << error;
  EXPECT_NE(s.status, LADDER_SOLUTION_UNSOLVED);
  EXPECT_GE(s.optimal_time, 400.0 - 1e-9);
}

}  // namespace
)";

const char* kConfig =
    R"(# Runs the @KIND@ plugin '@NAME@' over a small sweep of the paper's instances:
#   ladder --plugin-path build/lib/ladder/plugins run @NAME@.toml --db results/@NAME@.db
name = "@NAME@"

[world]
plugin = "@WORLD@"

[controller]
plugin = "@CONTROLLER@"

[solver]
plugin = "@SOLVER@"

[instance]
L = 400.0
alpha_deg = 45.0

[run]
max_steps = 5000

[sweep]
"instance.alpha_deg" = { from = 10, to = 90, step = 10 }
)";

const char* kReadme = R"(# @NAME@

A ladder @KIND@ plugin: @DESCRIPTION@.

Build and test it against an installed ladder:

```
cmake -S . -B build -DCMAKE_PREFIX_PATH=@PREFIX@
cmake --build build
ctest --test-dir build
```

Run it (the library is `build/lib/ladder/plugins/@NAME@.so`):

```
ladder --plugin-path build/lib/ladder/plugins plugins
ladder --plugin-path build/lib/ladder/plugins run @NAME@.toml --db results/@NAME@.db
ladder query results/@NAME@.db "SELECT controller, world, L, alpha_deg, status, steps, ratio FROM runs"
ladder report results/@NAME@.db -o results/@NAME@-report
```

`cmake --install build --prefix <ladder's prefix>` puts the plugin beside the built-in ones, where
`ladder` finds it with no flags. Files: `src/@NAME@.cc` (the plugin), `test/@NAME@_test.cc` (a
GoogleTest that loads the built library through the C ABI, as ladder does), `@NAME@.toml` (a
config that runs it), `results/` (for the results DBs; ignored by git). The SDK is documented in
ladder's docs/plugin-authoring.md and docs/plugin-guide.md.
)";

// What differs between the three kinds of scaffold, one row per kind.
struct KindScaffold {
  ladder_kind kind;
  const char* class_suffix;
  const char* kind_code;
  const char* description;
  const char* source;
  const char* test;
};

const KindScaffold kScaffolds[] = {
    {LADDER_KIND_CONTROLLER, "Controller", "LADDER_KIND_CONTROLLER",
     "drives each robot straight to its goal (replace with yours)", kControllerSource,
     kControllerTest},
    {LADDER_KIND_WORLD, "World", "LADDER_KIND_WORLD",
     "kinematic robots holding a ladder (replace with your physics)", kWorldSource, kWorldTest},
    {LADDER_KIND_SOLVER, "Solver", "LADDER_KIND_SOLVER",
     "a straight-line lower bound of the time (replace with yours)", kSolverSource, kSolverTest},
};

const KindScaffold& ScaffoldOf(ladder_kind kind) {
  for (const KindScaffold& row : kScaffolds) {
    if (row.kind == kind) return row;
  }
  throw std::logic_error("new-plugin: no scaffold for plugin kind " +
                         std::to_string(static_cast<int>(kind)));
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    throw InputError("cannot write '" + path.string() + "'; check that the folder is writable");
  }
}

}  // namespace

int RunNewPluginCommand(const GlobalOptions& global, const NewPluginOptions& options) {
  const std::optional<ladder_kind> kind = KindFromName(options.kind);
  if (!kind) {
    throw InputError("unknown plugin kind '" + options.kind +
                     "'; write controller, world or solver");
  }
  if (!IsIdentifier(options.name)) {
    throw InputError("plugin name '" + options.name +
                     "' is not an identifier; use letters, digits and '_', not starting with a "
                     "digit (e.g. my_controller)");
  }
  const PluginRegistry registry = [&] {
    PluginRegistry r;
    r.Scan(PluginRegistry::SearchPath(global.plugin_dirs));
    return r;
  }();
  if (const PluginInfo* clash = registry.Find(*kind, options.name)) {
    throw InputError("a " + options.kind + " plugin named '" + options.name + "' already exists (" +
                     clash->path + "); choose another name");
  }
  const fs::path dir = options.out_dir.empty() ? fs::path(options.name) : fs::path(options.out_dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    throw InputError("'" + dir.string() +
                     "' already exists and is not an empty folder; choose another -o DIR, nothing "
                     "was written");
  }

  const std::string prefix = InstalledPrefix();
  const KindScaffold& scaffold = ScaffoldOf(*kind);
  const std::map<std::string, std::string> values = {
      {"NAME", options.name},
      {"CLASS", CamelCase(options.name) + scaffold.class_suffix},
      {"KIND", options.kind},
      {"KIND_CODE", scaffold.kind_code},
      {"ABI_MAJOR", std::to_string(LADDER_ABI_MAJOR)},
      {"DESCRIPTION", scaffold.description},
      {"PREFIX", prefix.empty() ? "<ladder's install prefix>" : prefix},
      {"WORLD", *kind == LADDER_KIND_WORLD ? options.name : "ideal_spring"},
      {"CONTROLLER", *kind == LADDER_KIND_CONTROLLER ? options.name : "alg2"},
      {"SOLVER", *kind == LADDER_KIND_SOLVER ? options.name : "chen_optimal"}};
  const std::map<std::string, std::string> files = {
      {"CMakeLists.txt", kCMakeLists},
      {"src/" + options.name + ".cc", scaffold.source},
      {"test/" + options.name + "_test.cc", std::string(kTestHead) + scaffold.test},
      {options.name + ".toml", kConfig},
      {"README.md", kReadme},
      {"results/.gitignore", "# results DBs and reports of this project's runs\n*\n!.gitignore\n"}};
  for (const auto& [file, text] : files) WriteFile(dir / file, Substitute(text, values));
  std::cout << "wrote the " << options.kind << " plugin project '" << options.name << "' to "
            << dir.string() << "/ (CMakeLists.txt, src/" << options.name << ".cc, test/"
            << options.name << "_test.cc, " << options.name << ".toml, README.md, results/)\n"
            << "build it: cmake -S " << dir.string() << " -B " << (dir / "build").string()
            << (prefix.empty() ? std::string() : " -DCMAKE_PREFIX_PATH=" + prefix)
            << " && cmake --build " << (dir / "build").string() << "\n";
  return 0;
}

}  // namespace ladder
