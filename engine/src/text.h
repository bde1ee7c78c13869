// Small text helpers shared by the engine's messages and outputs.
#ifndef LADDER_ENGINE_TEXT_H_
#define LADDER_ENGINE_TEXT_H_

#include <string>
#include <string_view>
#include <vector>

namespace ladder {

/// [A-Za-z_][A-Za-z0-9_]*
bool IsIdentifier(std::string_view text);
/// Shortest text that reads back as the same double ("3", "0.5", "1e-06", "inf", "nan").
std::string FormatNumber(double value);
std::vector<std::string> Split(std::string_view text, char separator);
std::string Join(const std::vector<std::string>& parts, std::string_view separator);
/// The text with every control character (NUL, newline, ... and DEL) written as a TOML escape
/// \u00XX, for messages that quote what the user wrote.
std::string Printable(std::string_view text);
/// Text with surrounding whitespace removed.
std::string_view Trim(std::string_view text);
/// Whether `text` is UTF-8: no stray continuation byte, no truncated, overlong or surrogate
/// sequence, nothing above U+10FFFF. `shown` gets the text with every byte of a bad sequence
/// written as \xNN, for messages.
bool IsUtf8(std::string_view text, std::string* shown);
/// `text` itself if it is UTF-8, else with every byte of a bad sequence written as \xNN: text
/// from outside (a plugin's description) that must go into JSON, which only holds UTF-8.
std::string EscapeInvalidUtf8(std::string_view text);

}  // namespace ladder

#endif  // LADDER_ENGINE_TEXT_H_
