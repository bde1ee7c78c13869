// Test support: SVG files read back with a real XML parser (Python's xml.etree), so a test sees
// whether a document is well-formed and what its elements and attributes are after parsing
// (entities decoded), not what a regular expression guesses.
#ifndef LADDER_TESTING_SVG_XML_H_
#define LADDER_TESTING_SVG_XML_H_

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace ladder::testing {

inline constexpr const char* kPython = "/usr/bin/python3";

/// One element of a parsed document, in document order.
struct SvgElement {
  std::string tag;                           ///< local name ("rect", "text", ...)
  std::map<std::string, std::string> attrs;  ///< by local name (xml:space as "space")
  std::string text;                          ///< its character data, entities decoded
  std::string clip;  ///< the clip-path of the nearest enclosing element that has one, or ""
};

struct SvgDocument {
  std::string error;  ///< the parser's message when the file is not well-formed XML, else ""
  std::vector<SvgElement> elements;
  /// The elements named `tag`.
  std::vector<SvgElement> All(const std::string& tag) const {
    std::vector<SvgElement> out;
    for (const SvgElement& e : elements) {
      if (e.tag == tag) out.push_back(e);
    }
    return out;
  }
};

inline bool HavePython() {
  return RunProgram(kPython, {"-c", "import xml.etree.ElementTree"}).exit_code == 0;
}

namespace svg_detail {

// Prints each file as "F" then "X <message>" (not well-formed) or its elements: "E <tag>
// <clip>", "A <name> <value>" lines, "T <text>"; fields separated by tabs, with backslash,
// tab and newline escaped.
inline constexpr const char* kScript = R"py(
import sys, xml.etree.ElementTree as ET
def esc(s):
    return s.replace('\\', '\\\\').replace('\t', '\\t').replace('\n', '\\n')
def local(name):
    return name.split('}')[-1]
def walk(el, clip):
    clip = el.attrib.get('clip-path', clip)
    print('E\t' + esc(local(el.tag)) + '\t' + esc(clip))
    for k, v in el.attrib.items():
        print('A\t' + esc(local(k)) + '\t' + esc(v))
    print('T\t' + esc(el.text or ''))
    for child in el:
        walk(child, clip)
for path in sys.argv[1:]:
    print('F')
    try:
        walk(ET.parse(path).getroot(), '')
    except ET.ParseError as e:
        print('X\t' + esc(str(e)))
)py";

inline std::string Unescape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      const char c = s[++i];
      out += c == 't' ? '\t' : c == 'n' ? '\n' : c;
    } else {
      out += s[i];
    }
  }
  return out;
}

}  // namespace svg_detail

/// Every file of `paths` parsed, in order. A document the parser refuses has `error` set; a file
/// that cannot be read at all is reported like that too.
inline std::vector<SvgDocument> ParseSvgFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> args = {"-c", svg_detail::kScript};
  args.insert(args.end(), paths.begin(), paths.end());
  const CliResult r = RunProgram(kPython, args, "PYTHONIOENCODING=utf-8");
  std::vector<SvgDocument> docs;
  if (r.exit_code != 0) {
    docs.assign(paths.size(), SvgDocument{"python3 failed: " + r.err, {}});
    return docs;
  }
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line == "F") {
      docs.emplace_back();
      continue;
    }
    if (docs.empty() || line.size() < 2) continue;
    const std::string rest = line.substr(2);
    const size_t tab = rest.find('\t');
    const std::string first = svg_detail::Unescape(rest.substr(0, tab));
    const std::string second =
        tab == std::string::npos ? "" : svg_detail::Unescape(rest.substr(tab + 1));
    SvgDocument& doc = docs.back();
    if (line[0] == 'X') {
      doc.error = first.empty() ? "not well-formed" : first;
    } else if (line[0] == 'E') {
      doc.elements.push_back({first, {}, "", second});
    } else if (line[0] == 'A' && !doc.elements.empty()) {
      doc.elements.back().attrs[first] = second;
    } else if (line[0] == 'T' && !doc.elements.empty()) {
      doc.elements.back().text = first;
    }
  }
  docs.resize(paths.size(), SvgDocument{"no output from the parser", {}});
  return docs;
}

/// `svg` written to <dir>/<name> and parsed.
inline SvgDocument ParseSvgText(const std::string& svg, const std::string& dir,
                                const std::string& name) {
  return ParseSvgFiles({WriteTextFile(dir, name, svg)}).front();
}

}  // namespace ladder::testing

#endif  // LADDER_TESTING_SVG_XML_H_
