// `ladder merge OUT.db IN.db...`: the shards of one sweep (run with --shard I/N, possibly on
// several machines) put back together into one experiment equal to a single-machine run: the
// same runs in the same order (point order), with their trajectories.
#ifndef LADDER_ENGINE_RESULTS_MERGE_H_
#define LADDER_ENGINE_RESULTS_MERGE_H_

#include <cstdint>
#include <string>
#include <vector>

namespace ladder {

struct MergeSummary {
  int64_t experiment_id = 0;
  uint64_t runs = 0;
  uint64_t points = 0;  ///< points of the whole sweep
  std::string status;   ///< "done", or "partial" when points are missing or a shard was unfinished
  std::vector<std::string> notes;  ///< why the result is partial, one sentence each
};

/// Merges the newest experiment of each input into a new experiment of `out` (created if
/// missing; an existing DB gets one more experiment, nothing in it changes). All in one
/// transaction. @throws InputError if an input is missing or not a results DB, the inputs hold
/// different configs or shard counts, the same shard twice, overlapping points, plugins with
/// different library hashes, or `out` is one of the inputs.
MergeSummary MergeShards(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace ladder

#endif  // LADDER_ENGINE_RESULTS_MERGE_H_
