// Support shared by the libFuzzer targets that call the engine (README.md here): failing a
// property, and calling engine code whose only allowed exceptions are the engine's own errors
// (ladder::InputError, or any ladder::Error).
#ifndef LADDER_TESTS_FUZZ_FUZZ_SUPPORT_H_
#define LADDER_TESTS_FUZZ_FUZZ_SUPPORT_H_

#include <cxxabi.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "error.h"

namespace ladder::fuzz {

/// Prints "<file>:<line>: property failed: <what>" and aborts, which libFuzzer records as a crash
/// (and the corpus replay test as a failure).
[[noreturn]] inline void Fail(const char* file, int line, const std::string& what) {
  const char* slash = std::strrchr(file, '/');
  std::fprintf(stderr, "%s:%d: property failed: %s\n", slash != nullptr ? slash + 1 : file, line,
               what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond)                                          \
  do {                                                            \
    if (!(cond)) ::ladder::fuzz::Fail(__FILE__, __LINE__, #cond); \
  } while (false)

// As FUZZ_CHECK, with more said about the failure (a std::string expression, evaluated only then).
#define FUZZ_CHECK_MSG(cond, message)                                                             \
  do {                                                                                            \
    if (!(cond)) ::ladder::fuzz::Fail(__FILE__, __LINE__, std::string(#cond) + ": " + (message)); \
  } while (false)

/// The readable name of an exception's type ("std::bad_optional_access").
inline std::string TypeName(const std::exception& e) {
  int status = 0;
  char* readable = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  std::string name = status == 0 && readable != nullptr ? readable : typeid(e).name();
  std::free(readable);
  return name;
}

/// The outcome of a call that may throw InputError.
struct Outcome {
  bool ok = false;      ///< it returned
  std::string message;  ///< the InputError's message when it did not
};

/// Runs `f`. Returns {true} if it returns, {false, message} if it throws an InputError with a
/// non-empty message. Any other exception, or an InputError without a message, fails the property
/// (reported at `file`:`line`, saying what `what` threw).
template <class F>
Outcome OnlyInputError(const char* file, int line, const char* what, F&& f) {
  try {
    std::forward<F>(f)();
    return {true, {}};
  } catch (const InputError& e) {
    if (e.what() == nullptr || e.what()[0] == '\0') {
      Fail(file, line, std::string(what) + " threw an InputError with an empty message");
    }
    return {false, e.what()};
  } catch (const std::exception& e) {
    Fail(file, line,
         std::string(what) + " threw " + TypeName(e) + " (not InputError): " + e.what());
  } catch (...) {
    Fail(file, line, std::string(what) + " threw something that is not a std::exception");
  }
}

#define FUZZ_ONLY_INPUT_ERROR(what, ...) \
  ::ladder::fuzz::OnlyInputError(__FILE__, __LINE__, what, [&]() { __VA_ARGS__; })

/// As OnlyInputError, but any error of the engine's own (ladder::Error: InputError or
/// RuntimeFailure) is allowed; `outcome.message` then holds it.
template <class F>
Outcome OnlyEngineError(const char* file, int line, const char* what, F&& f) {
  try {
    std::forward<F>(f)();
    return {true, {}};
  } catch (const Error& e) {
    if (e.what() == nullptr || e.what()[0] == '\0') {
      Fail(file, line, std::string(what) + " threw " + TypeName(e) + " with an empty message");
    }
    return {false, e.what()};
  } catch (const std::exception& e) {
    Fail(file, line,
         std::string(what) + " threw " + TypeName(e) + " (not ladder::Error): " + e.what());
  } catch (...) {
    Fail(file, line, std::string(what) + " threw something that is not a std::exception");
  }
}

#define FUZZ_ONLY_ENGINE_ERROR(what, ...) \
  ::ladder::fuzz::OnlyEngineError(__FILE__, __LINE__, what, [&]() { __VA_ARGS__; })

/// Runs `f`, which must not throw at all (an InputError fails the property too).
template <class F>
void NoThrow(const char* file, int line, const char* what, F&& f) {
  const Outcome outcome = OnlyInputError(file, line, what, std::forward<F>(f));
  if (!outcome.ok) Fail(file, line, std::string(what) + " threw InputError: " + outcome.message);
}

#define FUZZ_NO_THROW(what, ...) \
  ::ladder::fuzz::NoThrow(__FILE__, __LINE__, what, [&]() { __VA_ARGS__; })

/// The input split at every `separator` (so one piece more than there are separators).
inline std::vector<std::string> SplitAt(std::string_view text, char separator) {
  std::vector<std::string> pieces;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(separator, begin);
    if (end == std::string_view::npos) {
      pieces.emplace_back(text.substr(begin));
      return pieces;
    }
    pieces.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
}

}  // namespace ladder::fuzz

#endif  // LADDER_TESTS_FUZZ_FUZZ_SUPPORT_H_
