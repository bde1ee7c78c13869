// libFuzzer target for --set and --param overrides (engine/src/config.h): the input is a list of
// override arguments, one per line (or, if the input holds a NUL byte, one per NUL-separated piece,
// so that an argument can span lines as it can on a command line, where it cannot hold a NUL).
// They are applied by ladder::ParseConfig to a fixed valid config (the fixture plugins kinematic
// world and go_to_goal controller, the paper's family, a [run] record filter), and given as
// KEY=VALUE parameter arguments to ladder::ResolvePluginArguments for one plugin of every kind
// (go_to_goal and text_param controllers, kinematic world, lower_bound solver). Properties:
//   - each call returns or throws ladder::InputError with a non-empty message; never another
//     exception, a crash, a hang or a sanitizer report;
//   - a config ParseConfig returns records the overrides in order and passes CheckConfig
//     (config_checks.h), and parsing it again gives the same config;
//   - a plugin choice ResolvePluginArguments returns passes CheckChoice: a plugin of the kind asked
//     for, one value per parameter, params that serialise.
// The same function replays the checked-in corpus as a plain test (replay_main.cc).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "config.h"
#include "config_checks.h"
#include "fixture_registry.h"
#include "fuzz_support.h"

namespace {

constexpr const char* kBase = R"(name = "base"
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
gain = 0.5
[instance]
L = 400
alpha_deg = 45
[run]
tolerance = 0.25
record = "instance.L == 400 && controller.count in [5, 6]"
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder;
  using namespace ladder::fuzz;
  const PluginRegistry& registry = FixtureRegistry();
  const std::string input(reinterpret_cast<const char*>(data), size);
  const char separator = input.find('\0') != std::string::npos ? '\0' : '\n';
  std::vector<std::string> arguments = SplitAt(input, separator);
  // A file that ends with a newline holds no empty last argument.
  if (arguments.size() > 1 && arguments.back().empty()) arguments.pop_back();

  ExperimentConfig config;
  const Outcome parsed = FUZZ_ONLY_INPUT_ERROR(
      "ParseConfig with --set", config = ParseConfig(kBase, "base.toml", arguments, registry));
  if (parsed.ok) {
    FUZZ_CHECK(config.overrides == arguments);
    FUZZ_CHECK(config.text == kBase);
    CheckConfig(config);
    ExperimentConfig again;
    FUZZ_NO_THROW("ParseConfig with the same --set",
                  again = ParseConfig(kBase, "base.toml", arguments, registry));
    FUZZ_CHECK(again.ResolvedJson() == config.ResolvedJson());
  }

  const struct {
    const char* section;
    ladder_kind kind;
    const char* name;
  } plugins[] = {{"controller", LADDER_KIND_CONTROLLER, "go_to_goal"},
                 {"controller", LADDER_KIND_CONTROLLER, "text_param"},
                 {"world", LADDER_KIND_WORLD, "kinematic"},
                 {"solver", LADDER_KIND_SOLVER, "lower_bound"}};
  for (const auto& p : plugins) {
    PluginChoice choice;
    const Outcome resolved = FUZZ_ONLY_INPUT_ERROR(
        "ResolvePluginArguments",
        choice = ResolvePluginArguments(p.section, p.kind, p.name, arguments, registry));
    if (resolved.ok) CheckChoice(choice, p.kind);
  }
  return 0;
}
