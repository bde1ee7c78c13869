// Parsing TOML text into a document, with parse errors turned into the engine's InputError
// (file:line:column), and the one format of a place in a TOML file. Internal: only the config,
// sweep and report spec readers use toml++ directly.
#ifndef LADDER_ENGINE_TOML_DOCUMENT_H_
#define LADDER_ENGINE_TOML_DOCUMENT_H_

#include <toml++/toml.h>
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "error.h"

namespace ladder {

/// "source:line:column" of a place in a TOML document, or "source" alone when toml++ knows no
/// place (a value set by --set or a sweep point). The one format of every message about a place
/// in a TOML file: configs, sweeps and report specs.
inline std::string TomlLocation(const std::string& source, const toml::source_position& at) {
  if (at.line == 0) return source;
  return source + ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
}

/// The place of a message about a whole file, or a value that is in no file: `source` alone.
inline std::string TomlLocation(const std::string& source) {
  return source;
}

/// How many documents ParseTomlDocument has parsed (ConfigDocument::TextParses reports it).
inline std::atomic<uint64_t>& TomlDocumentParses() {
  static std::atomic<uint64_t> count{0};
  return count;
}

/// @throws InputError "source:line:column: malformed TOML: ..." on a syntax error.
inline toml::table ParseTomlDocument(const std::string& text, const std::string& source_name) {
  TomlDocumentParses().fetch_add(1, std::memory_order_relaxed);
  try {
    return toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(TomlLocation(source_name, e.source().begin) +
                     ": malformed TOML: " + std::string(e.description()));
  }
}

/// The value of a number node (node.is_number()) as a double. An integer beyond 2^53 is rounded to
/// the nearest double, as the same number written as a float would be; toml++'s value<double>()
/// gives no value for those, so it is not used on integers.
inline double NumberValue(const toml::node& node) {
  if (const toml::value<int64_t>* i = node.as_integer()) return static_cast<double>(i->get());
  return node.as_floating_point()->get();
}

/// [run] max_points of a config document, or `absent` when it has none (nor a [run] table), checked
/// against its declaration in EngineKeys() by the code that checks every engine key and plugin
/// parameter (config.cc): SweepPlan::Parse reads it before any config is resolved.
/// @throws InputError "source:line:column: run.max_points = ... is out of range; ..." and the like.
/// With `overrides` (the --set arguments), the last one of run.max_points wins over the file.
uint64_t ConfigMaxPoints(const toml::table& root, const std::string& source_name, uint64_t absent,
                         const std::vector<std::string>& overrides = {});

}  // namespace ladder

#endif  // LADDER_ENGINE_TOML_DOCUMENT_H_
