// libFuzzer target for the config loader (engine/src/config.h): the input is the text of a config
// file, read by ladder::ParseConfig with no --set override against the registry of the engine's
// test-fixture plugins (kinematic world, go_to_goal and text_param controllers, lower_bound solver,
// ...). Properties:
//   - ParseConfig returns a config or throws ladder::InputError with a non-empty message; never
//     another exception, a crash, a hang or a sanitizer report;
//   - a config it returns keeps the text as given and passes CheckConfig (config_checks.h): plugins
//     of the right kinds with one value per parameter, valid [run] settings, resolved settings
//     that serialise, and BuildInstance and RecordFilter::Parse of [run] record that either
//     succeed or throw InputError;
//   - parsing the same text again gives the same config.
// The same function replays the checked-in corpus as a plain test (replay_main.cc).
#include <cstdint>
#include <string>

#include "config.h"
#include "config_checks.h"
#include "fixture_registry.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder;
  using namespace ladder::fuzz;
  const PluginRegistry& registry = FixtureRegistry();
  const std::string text(reinterpret_cast<const char*>(data), size);
  ExperimentConfig config;
  const Outcome parsed =
      FUZZ_ONLY_INPUT_ERROR("ParseConfig", config = ParseConfig(text, "fuzz.toml", {}, registry));
  if (!parsed.ok) return 0;
  FUZZ_CHECK(config.text == text);
  FUZZ_CHECK(config.source_path == "fuzz.toml");
  FUZZ_CHECK(config.overrides.empty());
  CheckConfig(config);

  ExperimentConfig again;
  FUZZ_NO_THROW("ParseConfig of the same text",
                again = ParseConfig(text, "fuzz.toml", {}, registry));
  FUZZ_CHECK(again.ResolvedJson() == config.ResolvedJson());
  FUZZ_CHECK(again.name == config.name && again.has_sweep == config.has_sweep);
  return 0;
}
