// Error types of the engine layer, one per exit code of the CLI contract.
#ifndef LADDER_ENGINE_ERROR_H_
#define LADDER_ENGINE_ERROR_H_

#include <stdexcept>
#include <string>

namespace ladder {

/// Process exit codes (docs/user-guide.md, exit codes).
enum class ExitCode : int { kOk = 0, kRuntimeFailure = 1, kBadInput = 2, kInterrupted = 130 };

/// Base of every error the engine reports to a user: one sentence saying what is wrong, where,
/// and how to fix it, plus the exit code it maps to.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad usage or bad input (config, flag, instance, plugin library): exit code 2.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kBadInput, message) {}
};

/// The input was fine but doing the work failed: exit code 1.
class RuntimeFailure : public Error {
 public:
  explicit RuntimeFailure(const std::string& message) : Error(ExitCode::kRuntimeFailure, message) {}
};

}  // namespace ladder

#endif  // LADDER_ENGINE_ERROR_H_
