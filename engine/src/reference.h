// Calling a solver plugin for the reference (optimal) time of an instance.
#ifndef LADDER_ENGINE_REFERENCE_H_
#define LADDER_ENGINE_REFERENCE_H_

#include <string>
#include <vector>

#include "ladder/plugin.h"
#include "plugin_registry.h"

namespace ladder {

struct ReferenceResult {
  bool ok = false;  ///< false: the solver failed (error) or said "unsolved"
  ladder_solution_status status = LADDER_SOLUTION_UNSOLVED;
  double optimal_time = 0.0;
  double c = 0.0;
  double delta = 0.0;
  std::string message;
};

/// "unsolved", "translation", "theorem1", "theorem2".
const char* SolutionStatusName(int32_t status);

/// Runs the solver once; failures are reported in the result, never thrown (except a solver
/// that cannot be created, which throws RuntimeFailure).
ReferenceResult SolveReference(const PluginInfo& solver, const std::vector<double>& values,
                               const Instance& instance);

}  // namespace ladder

#endif  // LADDER_ENGINE_REFERENCE_H_
