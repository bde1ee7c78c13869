// The registry of the engine's test-fixture plugins (engine/test/CMakeLists.txt builds them into
// LADDER_FIXTURE_ROOT/plugins, which tests/fuzz/CMakeLists.txt passes to the config targets).
#ifndef LADDER_TESTS_FUZZ_FIXTURE_REGISTRY_H_
#define LADDER_TESTS_FUZZ_FIXTURE_REGISTRY_H_

#include <string>

#include "fuzz_support.h"
#include "plugin_registry.h"

#ifndef LADDER_FIXTURE_ROOT
#error "LADDER_FIXTURE_ROOT (the folder of the test-fixture plugins) must be defined"
#endif

namespace ladder::fuzz {

/// Scanned once. Fails (aborts) if the fixtures the targets rely on are missing, so that a
/// missing folder cannot make every input a harmless "unknown plugin".
inline const PluginRegistry& FixtureRegistry() {
  static const PluginRegistry* const registry = [] {
    auto* r = new PluginRegistry;  // never freed: used until the process exits
    r->Scan({std::string(LADDER_FIXTURE_ROOT) + "/plugins"});
    FUZZ_CHECK_MSG(r->Find(LADDER_KIND_WORLD, "kinematic") != nullptr &&
                       r->Find(LADDER_KIND_CONTROLLER, "go_to_goal") != nullptr &&
                       r->Find(LADDER_KIND_CONTROLLER, "text_param") != nullptr &&
                       r->Find(LADDER_KIND_SOLVER, "lower_bound") != nullptr,
                   "the fixture plugins are not in " LADDER_FIXTURE_ROOT
                   "/plugins; build ladder_test_fixtures");
    return r;
  }();
  return *registry;
}

}  // namespace ladder::fuzz

#endif  // LADDER_TESTS_FUZZ_FIXTURE_REGISTRY_H_
