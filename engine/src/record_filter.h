// The [run] record setting (docs/user-guide.md, "Recording trajectories"): which runs of a sweep
// keep full trajectories. "none", "all", or a filter over the point's resolved config, e.g.
//   instance.L == 200 && instance.alpha_deg in [1, 45]
// The grammar is documented in docs/user-guide.md ("Recording trajectories").
#ifndef LADDER_ENGINE_RECORD_FILTER_H_
#define LADDER_ENGINE_RECORD_FILTER_H_

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace ladder {

class RecordFilter {
 public:
  /// Parses "none", "all" or a filter expression. @throws InputError saying what is wrong, at
  /// which column of `text`, and what was expected.
  static RecordFilter Parse(const std::string& text);

  /// Whether the run whose resolved config is `resolved` (ExperimentConfig::ResolvedJson())
  /// keeps its trajectory.
  bool Matches(const nlohmann::ordered_json& resolved) const;
  /// The same, for a resolved config given table by table: `table(name)` is what `resolved[name]`
  /// would be ("instance" for instance.L), or null for a table it does not have.
  bool Matches(
      const std::function<const nlohmann::ordered_json*(std::string_view table)>& table) const;

  bool records_nothing() const;
  /// The dotted keys the filter reads, in order of first appearance, without repeats.
  std::vector<std::string> Keys() const;

  struct Node;  // the parsed expression (defined in the .cc)

 private:
  std::shared_ptr<const Node> root_;  // null: "none"
  bool all_ = false;
};

}  // namespace ladder

#endif  // LADDER_ENGINE_RECORD_FILTER_H_
