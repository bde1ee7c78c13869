// The [sweep] section of a config: a cartesian product of values for dotted config keys
// (docs/user-guide.md, "Configs"). A SweepPlan turns it into an indexable list of points; each
// point is a list of "key=value" overrides applied to the base config exactly like --set.
#ifndef LADDER_ENGINE_SWEEP_H_
#define LADDER_ENGINE_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "config.h"

namespace ladder {

/// One swept key and its values, each as canonical TOML text ("200", "\"alg1\"",
/// "{c = 0.5, plugin = \"alg2\"}").
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// The points of a sweep, in a deterministic order: axes sorted by key, the last axis varying
/// fastest. A config without [sweep] has exactly one point with no overrides.
class SweepPlan {
 public:
  /// Default limit on the number of points ([run] max_points overrides it).
  static constexpr uint64_t kDefaultMaxPoints = static_cast<uint64_t>(ladder::kDefaultMaxPoints);

  /// Reads [sweep] from a config's text. Values are a list, a range {from, to, step} (inclusive,
  /// computed as from + i * step so that no error accumulates), or a list of tables (a whole
  /// section per value, e.g. several [controller] tables). @throws InputError for an empty list,
  /// an empty range, a zero or wrong-signed step, a value that is not a number in a range, or
  /// more points than `max_points`, or than the text's [run] max_points (checked against its
  /// declaration in EngineKeys(), by the code that checks it in a resolved config).
  /// `overrides` are the --set arguments: a run.max_points among them wins over the text's.
  /// `sweeps` are --sweep arguments, KEY=VALUES with VALUES a range FROM:TO:STEP (inclusive, as
  /// {from, to, step}) or a list A,B,... of TOML values or bare words (text); each adds the axis
  /// of its key, or replaces the text's axis of that key. The points are those of the same axes
  /// written in [sweep].
  static SweepPlan Parse(const std::string& text, const std::string& source_name,
                         uint64_t max_points = kDefaultMaxPoints,
                         const std::vector<std::string>& overrides = {},
                         const std::vector<std::string>& sweeps = {});

  uint64_t size() const { return size_; }
  const std::vector<SweepAxis>& axes() const { return axes_; }

  /// The overrides of point `index` (< size()), one "key=value" per axis, in axis order.
  std::vector<std::string> Overrides(uint64_t index) const;
  /// Canonical text of point `index`: "key=value" per axis joined by "; ", unique within the
  /// plan ("" for a config without [sweep]).
  std::string PointKey(uint64_t index) const;

 private:
  std::vector<SweepAxis> axes_;
  uint64_t size_ = 1;
};

/// What ValidateSweep checked.
struct SweepCheck {
  uint64_t checked = 0;      ///< points checked (a point may be checked twice, counted once)
  bool every_point = false;  ///< all the plan's points were checked
};

/// Checks that every point of the plan makes a valid config (all points when there are at most
/// `exhaustive_limit`, otherwise the first point and every value of every axis with the other axes
/// at their first value), and that no run [run] record selects may record more steps than
/// run.max_recorded_steps. Each point is read from `document`, parsed once.
/// @throws InputError naming the point and what is wrong with it.
SweepCheck ValidateSweep(const SweepPlan& plan, const ConfigDocument& document,
                         const PluginRegistry& registry, uint64_t exhaustive_limit = 100'000);
/// The same, parsing `text` (with its --set `overrides`) once.
SweepCheck ValidateSweep(const SweepPlan& plan, const std::string& text,
                         const std::string& source_name, const std::vector<std::string>& overrides,
                         const PluginRegistry& registry, uint64_t exhaustive_limit = 100'000);

}  // namespace ladder

#endif  // LADDER_ENGINE_SWEEP_H_
