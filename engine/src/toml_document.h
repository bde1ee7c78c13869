// Parsing TOML text into a document, with parse errors turned into the engine's InputError
// (file:line:column). Internal: only the config and sweep readers use toml++ directly.
#ifndef LADDER_ENGINE_TOML_DOCUMENT_H_
#define LADDER_ENGINE_TOML_DOCUMENT_H_

#include <toml++/toml.h>
#include <string>
#include <string_view>

#include "error.h"

namespace ladder {

/// @throws InputError "source:line:column: malformed TOML: ..." on a syntax error.
inline toml::table ParseTomlDocument(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(source_name + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) +
                     ": malformed TOML: " + std::string(e.description()));
  }
}

}  // namespace ladder

#endif  // LADDER_ENGINE_TOML_DOCUMENT_H_
