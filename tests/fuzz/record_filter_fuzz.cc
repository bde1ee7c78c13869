// libFuzzer target for the [run] record filter grammar (engine/src/record_filter.h): the input is
// the text of a record setting ("none", "all" or a filter), read by ladder::RecordFilter::Parse and
// evaluated against fixed resolved configs of points (in the shape of
// ExperimentConfig::ResolvedJson: a family instance with the text_param controller, an instance
// of explicit points with go_to_goal, an empty object and null). Properties:
//   - Parse returns a filter or throws ladder::InputError with a non-empty message; never another
//     exception, a crash, a hang or a sanitizer report;
//   - Matches never throws, and gives the same answer when asked twice;
//   - Keys() are dotted keys of identifiers, without repeats;
//   - for a filter expression f (not "none" or "all"), "!(f)" parses too (unless it is past the
//     length or nesting limit, refused with InputError), gives the opposite answer on every point
//     and reads the same keys; "(f)" gives the same answer as f.
// The same function replays the checked-in corpus as a plain test (replay_main.cc).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "record_filter.h"
#include "text.h"

namespace ladder::fuzz {
namespace {

using nlohmann::ordered_json;

const std::vector<ordered_json>& Points() {
  static const std::vector<ordered_json> points = {
      ordered_json::parse(R"({
        "world": {"plugin": "kinematic"},
        "controller": {"plugin": "text_param", "gain": 0.5, "route": "direct",
                       "label": "Ümlaut: 127.0.0.1:7400 \"quoted\" back\\slash"},
        "solver": {"plugin": "lower_bound"},
        "instance": {"ladder_length": 100.0, "robot_radius": 10.0, "max_speed": 1.0, "L": 400.0,
                     "alpha_deg": 45.0},
        "run": {"tolerance": 0.5, "max_steps": 100000, "dt": 1.0, "record": "none"}})"),
      ordered_json::parse(R"({
        "world": {"plugin": "kinematic"},
        "controller": {"plugin": "go_to_goal", "gain": 0.30000000000000004, "count": 5,
                       "flag": false},
        "instance": {"ladder_length": 1e-300, "robot_radius": -0.0, "max_speed": 1.7976931348623157e308,
                     "a_start": [0.0, 0.0], "b_start": [100.0, 0.0], "a_goal": [0.0, 5e-324],
                     "b_goal": [100.0, 100.0]},
        "run": {"tolerance": 0.5, "max_steps": 1000000000000, "dt": 0.01,
                "record": "instance.L == 200"}})"),
      ordered_json::object(),
      ordered_json(),
  };
  return points;
}

std::vector<bool> Answers(const RecordFilter& filter, const char* what) {
  std::vector<bool> answers;
  for (const ordered_json& point : Points()) {
    bool first = false, second = false;
    FUZZ_NO_THROW(what, first = filter.Matches(point));
    FUZZ_NO_THROW(what, second = filter.Matches(point));
    FUZZ_CHECK_MSG(first == second, "Matches gave two answers for the same point");
    answers.push_back(first);
  }
  return answers;
}

void CheckKeys(const std::vector<std::string>& keys) {
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::vector<std::string> parts = Split(keys[i], '.');
    FUZZ_CHECK_MSG(parts.size() >= 2, keys[i]);
    for (const std::string& part : parts) FUZZ_CHECK_MSG(IsIdentifier(part), keys[i]);
    for (size_t j = 0; j < i; ++j) FUZZ_CHECK_MSG(keys[i] != keys[j], "repeated key " + keys[i]);
  }
}

}  // namespace
}  // namespace ladder::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder;
  using namespace ladder::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  RecordFilter filter;
  if (!FUZZ_ONLY_INPUT_ERROR("RecordFilter::Parse", filter = RecordFilter::Parse(text)).ok) {
    return 0;
  }
  const std::vector<bool> answers = Answers(filter, "Matches");
  const std::vector<std::string> keys = filter.Keys();
  CheckKeys(keys);
  const std::string_view trimmed = Trim(text);
  if (trimmed == "none" || trimmed == "all") {
    FUZZ_CHECK(keys.empty());
    FUZZ_CHECK(filter.records_nothing() == (trimmed == "none"));
    for (const bool answer : answers) FUZZ_CHECK(answer == (trimmed == "all"));
    return 0;
  }
  FUZZ_CHECK(!filter.records_nothing());

  RecordFilter negated;
  const Outcome parsed = FUZZ_ONLY_INPUT_ERROR("RecordFilter::Parse of !(f)",
                                               negated = RecordFilter::Parse("!(" + text + ")"));
  if (!parsed.ok) {
    // Only the limits can refuse the negation of a filter that parses.
    FUZZ_CHECK_MSG(parsed.message.find("characters long") != std::string::npos ||
                       parsed.message.find("nests deeper than") != std::string::npos,
                   parsed.message);
  } else {
    const std::vector<bool> opposite = Answers(negated, "Matches of !(f)");
    for (size_t i = 0; i < answers.size(); ++i) {
      FUZZ_CHECK_MSG(opposite[i] == !answers[i],
                     "!(f) does not give the opposite of f on point " + std::to_string(i));
    }
    FUZZ_CHECK(negated.Keys() == keys);
  }
  RecordFilter grouped;
  if (FUZZ_ONLY_INPUT_ERROR("RecordFilter::Parse of (f)",
                            grouped = RecordFilter::Parse("(" + text + ")"))
          .ok) {
    FUZZ_CHECK(Answers(grouped, "Matches of (f)") == answers);
    FUZZ_CHECK(grouped.Keys() == keys);
  }
  return 0;
}
