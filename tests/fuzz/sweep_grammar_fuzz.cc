// libFuzzer target for the [sweep] grammar (engine/src/sweep.h): the input is the text of a config
// file, read by ladder::SweepPlan::Parse with a limit of kMaxPoints points (inputs whose
// [run] max_points raises the limit above that are skipped, to bound the time per input).
// Properties:
//   - Parse returns a plan or throws ladder::InputError with a non-empty message; never another
//     exception, a crash, a hang or a sanitizer report;
//   - without [sweep] the plan is one point with no overrides and the key "";
//   - size() is the product of the axes' value counts and at most the limit; the axes are sorted
//     by key, each key is a dotted key with no empty part, each axis has values, all different;
//   - for sampled points (the first, the last, and some between), Overrides(i) has one
//     "key=value" per axis, in axis order, with the value of the mixed-radix digit of i (the last
//     axis varying fastest); PointKey(i) joins them with "; "; the sampled keys are all different;
//   - every value of a sampled point is TOML text: "v = <value>" parses as a document holding
//     just v, so that --set (which a sweep point is applied as) reads it back as a value and not
//     as a bare string.
// The same function replays the checked-in corpus as a plain test (replay_main.cc).
#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.h"
#include "sweep.h"
#include "text.h"

namespace ladder::fuzz {
namespace {

constexpr uint64_t kMaxPoints = 10000;

// Whether the text's [run] max_points raises the limit above kMaxPoints.
bool RaisesTheLimit(const std::string& text) {
  try {
    const toml::table root = toml::parse(std::string_view(text), std::string_view("fuzz.toml"));
    const std::optional<int64_t> n = root.at_path("run.max_points").value<int64_t>();
    return n && *n > static_cast<int64_t>(kMaxPoints);
  } catch (const std::exception&) {
    return false;  // Parse itself must then refuse the text, and only with InputError
  }
}

// Whether "v = <value>" is a TOML document with the one key v.
bool ReadsBackAsTomlValue(const std::string& value) {
  try {
    const std::string document = "v = " + value;
    const toml::table t = toml::parse(std::string_view(document), std::string_view("value"));
    return t.size() == 1 && t.contains("v");
  } catch (const toml::parse_error&) {
    return false;
  }
}

uint64_t Mix(uint64_t x) {  // splitmix64's finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void CheckPlan(const SweepPlan& plan, uint64_t seed) {
  const std::vector<SweepAxis>& axes = plan.axes();
  if (axes.empty()) {
    FUZZ_CHECK(plan.size() == 1);
    FUZZ_CHECK(plan.Overrides(0).empty());
    FUZZ_CHECK(plan.PointKey(0).empty());
    return;
  }
  uint64_t product = 1;
  for (size_t a = 0; a < axes.size(); ++a) {
    const SweepAxis& axis = axes[a];
    FUZZ_CHECK(!axis.values.empty());
    FUZZ_CHECK_MSG(product <= kMaxPoints / axis.values.size(), "the plan exceeds the limit");
    product *= axis.values.size();
    FUZZ_CHECK(a == 0 || axes[a - 1].key < axis.key);
    for (const std::string& part : Split(axis.key, '.')) FUZZ_CHECK(!part.empty());
    FUZZ_CHECK_MSG(
        std::set<std::string>(axis.values.begin(), axis.values.end()).size() == axis.values.size(),
        "sweep key '" + axis.key + "' has a value twice");
  }
  FUZZ_CHECK(plan.size() == product);
  FUZZ_CHECK(plan.size() <= kMaxPoints);

  std::vector<uint64_t> sample = {0, plan.size() - 1, plan.size() / 2};
  for (int k = 0; k < 5; ++k) sample.push_back(Mix(seed + k) % plan.size());
  std::sort(sample.begin(), sample.end());
  sample.erase(std::unique(sample.begin(), sample.end()), sample.end());
  std::set<std::string> keys;
  for (const uint64_t i : sample) {
    const std::vector<std::string> overrides = plan.Overrides(i);
    FUZZ_CHECK(overrides.size() == axes.size());
    uint64_t rest = i;
    for (size_t a = axes.size(); a-- > 0;) {
      const std::string& value = axes[a].values[rest % axes[a].values.size()];
      rest /= axes[a].values.size();
      FUZZ_CHECK_MSG(overrides[a] == axes[a].key + "=" + value, overrides[a]);
      FUZZ_CHECK_MSG(ReadsBackAsTomlValue(value),
                     "the value " + value + " of sweep key '" + axes[a].key +
                         "' is not TOML text, so --set would take it for a bare string");
    }
    FUZZ_CHECK(rest == 0);
    const std::string key = plan.PointKey(i);
    FUZZ_CHECK(key == Join(overrides, "; "));
    FUZZ_CHECK_MSG(keys.insert(key).second, "two points have the key " + key);
  }
}

}  // namespace
}  // namespace ladder::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder;
  using namespace ladder::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (RaisesTheLimit(text)) return -1;
  SweepPlan plan;
  const Outcome parsed = FUZZ_ONLY_INPUT_ERROR(
      "SweepPlan::Parse", plan = SweepPlan::Parse(text, "fuzz.toml", kMaxPoints));
  if (parsed.ok) {
    uint64_t seed = 0;
    for (size_t i = 0; i < size; ++i) seed = seed * 131 + data[i];
    CheckPlan(plan, seed);
  }
  return 0;
}
