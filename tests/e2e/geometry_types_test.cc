// One geometry type in C++ code (docs/design.md, "Geometry: one type"): every point and vector is a
// ladder::Vec2. The C ABI's ladder_vec2 is converted only by the SDK (ToVec2, ToC in
// ladder/plugin.h) and named only where the C tables are called; the robot link's wire numbers are
// read and written only by its codec; OpenCV's points are made only in reports/src/canvas.cc, at
// the drawing calls. The sources are scanned with their comments and literals blanked, so a
// sentence or a generated file's text naming a type is not a use of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace ladder {
namespace {

namespace fs = std::filesystem;

// `text` with comments, string and character literals (raw strings too) replaced by spaces; line
// breaks are kept, so line numbers stay right. A ' after a number's digit is a digit separator.
std::string CodeOnly(const std::string& text) {
  std::string out = text;
  const size_t n = text.size();
  auto blank = [&](size_t from, size_t to) {
    for (size_t k = from; k < to && k < n; ++k) {
      if (out[k] != '\n') out[k] = ' ';
    }
  };
  // Whether the ' at `i` is inside a number (1'000'000, 0xFF'FF): the token before it starts with
  // a digit.
  auto digit_separator = [&](size_t i) {
    size_t k = i;
    while (k > 0 && (std::isalnum(static_cast<unsigned char>(text[k - 1])) != 0 ||
                     text[k - 1] == '\'' || text[k - 1] == '.')) {
      --k;
    }
    return k < i && std::isdigit(static_cast<unsigned char>(text[k])) != 0;
  };
  size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      size_t end = text.find('\n', i);
      if (end == std::string::npos) end = n;
      blank(i, end);
      i = end;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      size_t end = text.find("*/", i + 2);
      end = end == std::string::npos ? n : end + 2;
      blank(i, end);
      i = end;
    } else if (c == 'R' && i + 1 < n && text[i + 1] == '"' &&
               (i == 0 ||
                (std::isalnum(static_cast<unsigned char>(text[i - 1])) == 0 &&
                 text[i - 1] != '_') ||
                text[i - 1] == '8' || text[i - 1] == 'u' || text[i - 1] == 'U' ||
                text[i - 1] == 'L')) {
      const size_t open = text.find('(', i + 2);
      if (open == std::string::npos) break;
      const std::string close = ")" + text.substr(i + 2, open - (i + 2)) + "\"";
      size_t end = text.find(close, open + 1);
      end = end == std::string::npos ? n : end + close.size();
      blank(i, end);
      i = end;
    } else if (c == '"' || (c == '\'' && !digit_separator(i))) {
      size_t k = i + 1;
      while (k < n && text[k] != c && text[k] != '\n') k += text[k] == '\\' ? 2 : 1;
      blank(i, k + 1);
      i = k + 1;
    } else {
      ++i;
    }
  }
  return out;
}

struct SourceFile {
  std::string path;  // repository path
  std::string code;  // CodeOnly of its text
};

// The C++ sources and headers of the repository (C files may use the C ABI as they like).
const std::vector<SourceFile>& Sources() {
  static const std::vector<SourceFile> files = [] {
    std::vector<SourceFile> out;
    const fs::path root = LADDER_SOURCE_DIR;
    for (const char* top : {"engine", "plugins", "reports", "hw_drivers", "tests"}) {
      for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
        const std::string ext = entry.path().extension().string();
        if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc" && ext != ".in")) continue;
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        out.push_back({fs::relative(entry.path(), root).generic_string(), CodeOnly(text.str())});
      }
    }
    std::sort(out.begin(), out.end(),
              [](const SourceFile& a, const SourceFile& b) { return a.path < b.path; });
    return out;
  }();
  return files;
}

struct Hit {
  std::string path;
  int line = 0;
  std::string text;  // the match
};

std::vector<Hit> Find(const std::regex& pattern, const std::string& under = "") {
  std::vector<Hit> hits;
  for (const SourceFile& f : Sources()) {
    if (f.path.rfind(under, 0) != 0) continue;
    for (auto it = std::sregex_iterator(f.code.begin(), f.code.end(), pattern);
         it != std::sregex_iterator(); ++it) {
      const auto at = f.code.begin() + it->position();
      hits.push_back(
          {f.path, 1 + static_cast<int>(std::count(f.code.begin(), at, '\n')), it->str()});
    }
  }
  return hits;
}

bool Listed(const std::vector<std::string>& list, const std::string& path) {
  return std::find(list.begin(), list.end(), path) != list.end();
}

// Expects every hit of `pattern` (in the files under `under`) to be in an `allowed` file.
void ExpectOnlyIn(const std::regex& pattern, const std::string& what,
                  const std::vector<std::string>& allowed, const std::string& under = "") {
  for (const Hit& h : Find(pattern, under)) {
    if (Listed(allowed, h.path)) continue;
    ADD_FAILURE() << h.path << ":" << h.line << ": '" << h.text << "': " << what
                  << " (docs/design.md, \"Geometry: one type\")";
  }
}

TEST(GeometryTypes, CommentsAndLiteralsAreNotCode) {
  const std::string code = CodeOnly(
      "int a = 1'000; // cv::Point2d\n"
      "/* ladder_vec2\n double x[2]; */ char q = '\"';\n"
      "const char* s = \"cv::Point2f \\\" ladder_vec2\";\n"
      "const char* r = R\"x(ladder_vec2 )\" cv::Point)x\"; Vec2 v;\n");
  EXPECT_EQ(code.find("Point"), std::string::npos) << code;
  EXPECT_EQ(code.find("ladder_vec2"), std::string::npos) << code;
  EXPECT_EQ(code.find("x[2]"), std::string::npos) << code;
  EXPECT_NE(code.find("int a = 1'000;"), std::string::npos) << code;
  EXPECT_NE(code.find("Vec2 v;"), std::string::npos) << code;
  EXPECT_EQ(std::count(code.begin(), code.end(), '\n'), 5);
}

TEST(GeometryTypes, TheSourcesAreFound) {
  EXPECT_GT(Sources().size(), 100u) << "the sources were not found under " << LADDER_SOURCE_DIR;
  // The boundaries the rules below allow are where the types are used, so the rules are not
  // vacuous.
  EXPECT_FALSE(Find(std::regex(R"(\bcv::Point\b)"), "reports/src/canvas.cc").empty());
  EXPECT_FALSE(Find(std::regex(R"(\bladder_vec2\b)"), "engine/include/ladder/plugin.h").empty());
  // The frozen 1.3 SDK the rules below allow is where it was put.
  EXPECT_FALSE(
      Find(std::regex(R"(\bladder_vec2\b)"), "tests/e2e/fixtures/abi_1_3/ladder/plugin.h").empty());
}

// OpenCV's points (and its small vectors) are made in one place: Canvas, at the drawing calls.
TEST(GeometryTypes, OpenCvPointsOnlyAtTheCanvasDrawingCalls) {
  ExpectOnlyIn(std::regex(R"(\bcv::(Point\w*|Vec2[bsiwfd]?)\b)"),
               "an OpenCV point outside the canvas; use ladder::Vec2 and let Canvas convert",
               {"reports/src/canvas.cc"});
}

// The frozen copies of the ABI 1.3 SDK as released (tests/e2e/fixtures/abi_1_3/README.md): the ABI
// and the SDK of that version, so they name ladder_vec2 where today's ABI and SDK do; they are
// never edited, so they cannot follow a rule made after them.
const std::vector<std::string> kFrozenSdk = {"tests/e2e/fixtures/abi_1_3/ladder/plugin_abi.h",
                                             "tests/e2e/fixtures/abi_1_3/ladder/plugin.h"};

// `list` and the frozen SDK.
std::vector<std::string> WithFrozenSdk(std::vector<std::string> list) {
  list.insert(list.end(), kFrozenSdk.begin(), kFrozenSdk.end());
  return list;
}

// The C ABI's vector is named only by the ABI, the SDK's conversions and views (ladder/plugin.h,
// ladder/scene.h), where the engine calls a plugin's C table, the C view of a scene the engine
// hands to plugins (SceneC), and the test harness that calls a table the same way; and by the
// frozen copies of the released 1.3 SDK.
TEST(GeometryTypes, TheCAbiVectorOnlyAtTheAbiBoundary) {
  ExpectOnlyIn(
      std::regex(R"(\bladder_vec2\b)"),
      "the C ABI's ladder_vec2 outside the ABI boundary; use ladder::Vec2 "
      "(ToVec2/ToC convert)",
      WithFrozenSdk({"engine/include/ladder/plugin_abi.h", "engine/include/ladder/plugin.h",
                     "engine/include/ladder/scene.h", "engine/src/simulation.cc",
                     "engine/src/reference.cc", "engine/src/scene_model.h",
                     "engine/src/scene_model.cc", "engine/testing/plugin_harness.h"}));
}

// No arithmetic of its own on the C struct: a function taking a ladder_vec2 is a helper doing what
// Vec2 does; only the ABI's own signatures, the SDK's conversions and adapters may, and the
// engine's callbacks whose C signatures take them: the solver sink and the scene queries. The
// frozen 1.3 SDK is the ABI and the SDK of its version, so it may too.
TEST(GeometryTypes, NoHelpersOnTheCAbiVector) {
  ExpectOnlyIn(std::regex(R"([(,]\s*(const\s+)?ladder_vec2\b)"),
               "a function of ladder_vec2; convert with ToVec2 and use Vec2's own operations",
               WithFrozenSdk({"engine/include/ladder/plugin_abi.h",
                              "engine/include/ladder/plugin.h", "engine/include/ladder/scene.h",
                              "engine/src/reference.cc", "engine/src/simulation.cc"}));
}

// The robot link's numbers on the wire are two doubles a vector; only its codec sees them so.
TEST(GeometryTypes, TheWireVectorsAreVec2OutsideTheCodec) {
  ExpectOnlyIn(
      std::regex(R"(\bdouble\s*[&*]?\s*\w+\s*\[\s*2\s*\]|std::array<\s*double\s*,\s*2\s*>)"),
      "a pair of doubles as a vector in the drivers; use ladder::Vec2",
      {"hw_drivers/src/robot_link.cc"}, "hw_drivers/");
}

}  // namespace
}  // namespace ladder
