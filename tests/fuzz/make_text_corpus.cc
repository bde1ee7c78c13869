// Writes the seed inputs of the text fuzz targets (README.md here) into
// CORPUS/{config_loader,set_parser,sweep_grammar,record_filter}:
//   - the shipped configs (SOURCE/configs/**/*.toml) as they are, and, for config_loader, the same
//     with their plugins replaced by the engine's test fixtures so that they load;
//   - the ```toml blocks of SOURCE/docs/*.md, the --set and --param arguments of the commands
//     shown there, and the record filters of both;
//   - valid inputs written here, and edge cases: deep nesting, huge and tiny numbers, unicode,
//     invalid UTF-8, NUL bytes, unterminated strings, every error the grammars name;
//   - the regression inputs of the bugs the fuzzers found (named regress-*).
// Deterministic, so a re-run rewrites the same files; files it does not name (added by
// scripts/fuzz --merge) are left alone.
//   ninja -C build/release text_corpus_gen
//   build/release/bin/text_corpus_gen . tests/fuzz/corpus
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

class Writer {
 public:
  Writer(const fs::path& root, const std::string& target) : dir_(root / target) {
    fs::create_directories(dir_);
  }
  void Write(const std::string& name, const std::string& bytes) {
    if (!written_.insert({name, bytes}).second) {
      std::fprintf(stderr, "two seeds are named %s\n", name.c_str());
      ok = false;
    }
    std::ofstream out(dir_ / name, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", (dir_ / name).string().c_str());
      ok = false;
    }
  }
  size_t count() const { return written_.size(); }
  bool ok = true;

 private:
  fs::path dir_;
  std::map<std::string, std::string> written_;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// `s` with spaces appended up to `size` bytes.
std::string Padded(std::string s, size_t size) {
  s.resize(std::max(s.size(), size), ' ');
  return s;
}

// The shipped configs, by a name made of their path under configs/ ("paper-fig09-alg1-s").
std::vector<std::pair<std::string, std::string>> ShippedConfigs(const fs::path& source) {
  std::vector<std::pair<std::string, std::string>> configs;
  const fs::path dir = source / "configs";
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() != ".toml") continue;
    std::string name = fs::relative(e.path(), dir).replace_extension().string();
    std::replace(name.begin(), name.end(), '/', '-');
    configs.emplace_back(name, ReadFile(e.path()));
  }
  std::sort(configs.begin(), configs.end());
  return configs;
}

// A shipped config with its plugins replaced by the fixtures (kinematic world, go_to_goal
// controller, lower_bound solver) and the parameters of [world], [controller] and [solver]
// dropped, so that ParseConfig against the fixture registry gets past the plugin sections.
std::string WithFixturePlugins(const std::string& text) {
  static const std::pair<std::regex, std::string> kRenames[] = {
      {std::regex(R"re("(ideal_spring|spring_damper|hardware)")re"), "\"kinematic\""},
      {std::regex(R"re("(alg1|alg2|alg3)")re"), "\"go_to_goal\""},
      {std::regex(R"re("chen_optimal")re"), "\"lower_bound\""},
  };
  static const std::regex kSection(R"(^\s*\[([A-Za-z_.]+)\]\s*(#.*)?$)");
  static const std::regex kKey(R"(^\s*([A-Za-z_]+)\s*=)");
  std::string out, section;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    std::smatch m;
    if (std::regex_match(line, m, kSection)) section = m[1];
    const bool plugin_section =
        section == "world" || section == "controller" || section == "solver";
    if (plugin_section && std::regex_search(line, m, kKey) && m[1] != "plugin") continue;
    for (const auto& [from, to] : kRenames) line = std::regex_replace(line, from, to);
    out += line + "\n";
  }
  return out;
}

// The ```toml blocks of the docs, by a name made of the file and the block's number.
std::vector<std::pair<std::string, std::string>> DocTomlBlocks(const fs::path& source) {
  std::vector<std::pair<std::string, std::string>> blocks;
  std::vector<fs::path> docs;
  for (const auto& e : fs::directory_iterator(source / "docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path());
  }
  std::sort(docs.begin(), docs.end());
  for (const fs::path& doc : docs) {
    const std::string text = ReadFile(doc);
    size_t at = 0;
    int n = 0;
    while ((at = text.find("```toml\n", at)) != std::string::npos) {
      const size_t body = at + 8;
      const size_t end = text.find("```", body);
      if (end == std::string::npos) break;
      blocks.emplace_back(doc.stem().string() + "-" + std::to_string(++n),
                          text.substr(body, end - body));
      at = end + 3;
    }
  }
  return blocks;
}

// The --set (or --param) arguments of every `$ ladder ...` command line of the docs that has
// some, one list per line.
std::vector<std::vector<std::string>> DocArguments(const fs::path& source,
                                                   const std::string& flag) {
  std::vector<std::vector<std::string>> commands;
  const std::regex argument(flag + R"( (?:'([^']*)'|([^ '`]+)))");
  std::vector<fs::path> docs = {source / "README.md"};
  for (const auto& e : fs::directory_iterator(source / "docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path());
  }
  std::sort(docs.begin(), docs.end());
  for (const fs::path& doc : docs) {
    const std::string text = ReadFile(doc);
    size_t begin = 0;
    while (begin < text.size()) {
      size_t end = text.find('\n', begin);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(begin, end - begin);
      begin = end + 1;
      if (line.find("ladder ") == std::string::npos) continue;
      std::vector<std::string> args;
      for (std::sregex_iterator it(line.begin(), line.end(), argument), stop; it != stop; ++it) {
        args.push_back((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
      }
      if (!args.empty() && std::find(commands.begin(), commands.end(), args) == commands.end()) {
        commands.push_back(args);
      }
    }
  }
  return commands;
}

std::string Lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// The record filters written in the shipped configs (record = "..." or '...' or '''...''').
std::vector<std::string> ConfigFilters(const std::vector<std::pair<std::string, std::string>>& cs) {
  std::vector<std::string> filters;
  const std::regex record(R"re(record\s*=\s*(?:'''(.*?)'''|'([^']*)'|"((?:[^"\\]|\\.)*)"))re");
  for (const auto& [name, text] : cs) {
    for (std::sregex_iterator it(text.begin(), text.end(), record), stop; it != stop; ++it) {
      for (int g = 1; g <= 3; ++g) {
        if ((*it)[g].matched) filters.push_back((*it)[g].str());
      }
    }
  }
  return filters;
}

// --- The fixtures' config, valid, in pieces that the seeds recombine. ---------------------------

const std::string kWorld = "[world]\nplugin = \"kinematic\"\n";
const std::string kController = "[controller]\nplugin = \"go_to_goal\"\ngain = 0.5\n";
const std::string kFamily = "[instance]\nL = 400\nalpha_deg = 45\n";
const std::string kValid = "name = \"t\"\n" + kWorld + kController + kFamily;

void ConfigLoaderSeeds(Writer& w, const std::vector<std::pair<std::string, std::string>>& configs,
                       const std::vector<std::pair<std::string, std::string>>& doc_blocks) {
  for (const auto& [name, text] : configs) {
    w.Write("config-" + name + ".toml", text);
    w.Write("config-" + name + "-fixtures.toml", WithFixturePlugins(text));
  }
  for (const auto& [name, text] : doc_blocks) {
    w.Write("doc-" + name + ".toml", text);
    w.Write("doc-" + name + "-fixtures.toml", WithFixturePlugins(text));
  }

  // Valid configs of the fixtures, covering every section and key.
  w.Write("valid-family.toml", kValid);
  w.Write("valid-everything.toml",
          "name = \"everything\"\ndescription = \"all the keys\"\n" + kWorld +
              "[controller]\nplugin = \"go_to_goal\"\ngain = 1\ncount = 100\nflag = true\n"
              "[solver]\nplugin = \"lower_bound\"\n"
              "[instance]\nladder_length = 50.5\nrobot_radius = 0\nmax_speed = 2\n"
              "L = 0\nalpha_deg = 180\n"
              "[run]\ntolerance = 1e-3\nmax_steps = 1000000000000\ndt = 0.01\n"
              "record = 'instance.L == 0 || controller.flag == true'\nmax_points = 1\n");
  w.Write("valid-points.toml",
          kWorld + kController +
              "[instance]\nladder_length = 100\na_start = [0, 0]\nb_start = [100.0, 0]\n"
              "a_goal = [0, 100]\nb_goal = [100, 100]\n");
  w.Write("valid-text-param.toml",
          kWorld + kFamily +
              "[controller]\nplugin = \"text_param\"\nroute = \"stay\"\n"
              "label = \"Ümlaut: 127.0.0.1:7400 \\u00e9\\U0001F600 \\\"q\\\" \\\\\"\n");
  w.Write("valid-dotted-keys.toml",
          "world.plugin = \"kinematic\"\ncontroller = { plugin = \"go_to_goal\", count = 5.0 }\n"
          "instance.L = 1e3\ninstance.\"alpha_deg\" = 90\nrun.record = \"all\"\n");
  w.Write("valid-sweep.toml",
          kValid +
              "[sweep]\n\"instance.L\" = { from = 200, to = 1600, step = 200 }\n"
              "controller = [{ plugin = \"go_to_goal\", gain = 0.1 }]\n");
  w.Write("valid-crlf.toml",
          "[world]\r\nplugin = \"kinematic\"\r\n[controller]\r\n"
          "plugin = \"go_to_goal\"\r\n[instance]\r\nL = 4\r\nalpha_deg = 4\r\n");
  w.Write("valid-bom.toml", "\xEF\xBB\xBF" + kValid);
  w.Write("valid-comments.toml", "# a comment\n" + kWorld + "# ünïcode comment ☃\n" + kController +
                                     kFamily + "[run] # trailing\nrecord = \"none\" # r\n");

  // TOML syntax errors.
  w.Write("empty.toml", "");
  w.Write("only-comment.toml", "# nothing\n");
  w.Write("nul-in-key.toml", kWorld + "[controller]\nplu\0gin = \"go_to_goal\"\n"s + kFamily);
  w.Write("nul-in-string.toml", kWorld + "[controller]\nplugin = \"go_to\0_goal\"\n"s + kFamily);
  w.Write("nul-escape-in-string.toml", "name = \"a\\u0000b\"\n" + kWorld + kController + kFamily);
  w.Write("unterminated-string.toml", kWorld + "[controller]\nplugin = \"go_to_goal\n" + kFamily);
  w.Write("unterminated-multiline.toml", "name = '''abc\n" + kWorld);
  w.Write("unterminated-header.toml", "[world\nplugin = \"kinematic\"\n");
  w.Write("unterminated-array.toml", kValid + "[run]\nrecord = [1, 2\n");
  w.Write("unterminated-inline-table.toml", "world = { plugin = \"kinematic\"\n");
  w.Write("duplicate-key.toml", kValid + "name = \"u\"\n");
  w.Write("duplicate-table.toml", kValid + "[world]\nplugin = \"kinematic\"\n");
  w.Write("array-of-tables.toml", "[[world]]\nplugin = \"kinematic\"\n" + kController + kFamily);
  w.Write("invalid-utf8.toml", kValid + "description = \"\xff\xfe\xc3\"\n");
  w.Write("invalid-utf8-key.toml", kValid + "[run]\n\xc3\x28 = 1\n");
  w.Write("surrogate-escape.toml", kValid + "description = \"\\uD800\"\n");
  w.Write("overlong-utf8.toml", kValid + "description = \"\xc0\xaf\"\n");
  w.Write("deep-arrays.toml",
          kValid + "description = " + Repeat("[", 300) + Repeat("]", 300) + "\n");
  w.Write("deep-inline-tables.toml",
          kValid + "[run]\nrecord = " + Repeat("{a = ", 300) + "1" + Repeat("}", 300) + "\n");
  w.Write("deep-dotted-key.toml", kValid + Repeat("a.", 500) + "b = 1\n");
  w.Write("long-key.toml", kValid + std::string(3000, 'k') + " = 1\n");
  w.Write("date-values.toml",
          kWorld + kController + "[instance]\nL = 1979-05-27T07:32:00Z\nalpha_deg = 07:32:00\n");

  // Values the readers refuse, and the numbers at the edges.
  w.Write("int-max.toml",
          kWorld + kController + "[instance]\nL = 9223372036854775807\nalpha_deg = 1\n");
  w.Write("int-overflow.toml",
          kWorld + kController + "[instance]\nL = 9223372036854775808\nalpha_deg = 1\n");
  w.Write("int-min.toml",
          kWorld + kController + "[instance]\nL = -9223372036854775808\nalpha_deg = 1\n");
  w.Write(
      "int-hex-oct-bin.toml",
      kWorld + kController + "[instance]\nL = 0xFFFF\nalpha_deg = 0o17\nladder_length = 0b101\n");
  w.Write("float-huge.toml",
          kWorld + kController + "[instance]\nL = 1.7976931348623157e308\nalpha_deg = 1\n");
  w.Write("float-overflow.toml", kWorld + kController + "[instance]\nL = 1e309\nalpha_deg = 1\n");
  w.Write("float-denormal.toml",
          kWorld + kController + "[instance]\nL = 5e-324\nalpha_deg = -0.0\n");
  w.Write("float-nan-inf.toml", kWorld + kController + "[instance]\nL = nan\nalpha_deg = -inf\n");
  w.Write("float-gain-nan.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ngain = +nan\n");
  w.Write("param-int-as-float.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ncount = 7.0\n");
  w.Write("param-int-fraction.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ncount = 7.5\n");
  w.Write("param-int-huge-float.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ncount = 1e300\n");
  w.Write(
      "param-int-huge.toml",
      kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ncount = 9223372036854775807\n");
  w.Write(
      "param-double-huge-int.toml",
      kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ngain = -9223372036854775807\n");
  w.Write("param-bool-as-int.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\nflag = 1\n");
  w.Write("param-out-of-range.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ngain = 2\n");
  w.Write("param-unknown.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\nspeed = 2\n");
  w.Write("param-string-number.toml",
          kWorld + kFamily + "[controller]\nplugin = \"text_param\"\nroute = 7400\n");
  w.Write("param-string-array.toml",
          kWorld + kFamily + "[controller]\nplugin = \"text_param\"\nlabel = [\"a\"]\n");
  w.Write("plugin-wrong-kind.toml", "[world]\nplugin = \"go_to_goal\"\n" + kController + kFamily);
  w.Write("plugin-unknown.toml", kWorld + "[controller]\nplugin = \"alg2\"\n" + kFamily);
  w.Write("plugin-not-string.toml", kWorld + "[controller]\nplugin = 3\n" + kFamily);
  w.Write("plugin-missing.toml", kWorld + "[controller]\ngain = 0.5\n" + kFamily);
  w.Write("plugin-refused-library.toml",
          kWorld + "[controller]\nplugin = \"same_name\"\n" + kFamily);
  w.Write("section-not-table.toml", "world = \"kinematic\"\n" + kController + kFamily);
  w.Write("section-missing.toml", kWorld + kFamily);
  w.Write("unknown-top-level-key.toml", kValid + "colour = \"red\"\n");
  w.Write("instance-mixed.toml",
          kWorld + kController + "[instance]\nL = 4\nalpha_deg = 4\na_start = [0, 0]\n");
  w.Write("instance-half-family.toml", kWorld + kController + "[instance]\nL = 4\n");
  w.Write("instance-points-missing.toml", kWorld + kController + "[instance]\na_start = [0, 0]\n");
  w.Write(
      "instance-point-shapes.toml",
      kWorld + kController +
          "[instance]\na_start = [0]\nb_start = [0, 0, 0]\na_goal = ['x', 1]\nb_goal = {x = 1}\n");
  w.Write("instance-empty.toml", kWorld + kController + "[instance]\n");
  w.Write("instance-none.toml", kWorld + kController);
  w.Write("instance-bad-lengths.toml",
          kWorld + kController +
              "[instance]\nladder_length = 0\nrobot_radius = -1\nmax_speed = -0.0\nL = -1\n"
              "alpha_deg = 181\n");
  w.Write("instance-coincident.toml",
          kWorld + kController +
              "[instance]\na_start = [1, 1]\nb_start = [1, 1]\na_goal = [0, 0]\nb_goal = [0, 0]\n");
  w.Write("run-bad-values.toml", kValid + "[run]\ntolerance = 0\ndt = -1\nmax_steps = -1\n");
  w.Write("run-max-steps-float.toml", kValid + "[run]\nmax_steps = 1e3\n");
  w.Write("run-max-steps-huge.toml", kValid + "[run]\nmax_steps = 1000000000001\n");
  w.Write("run-max-points-zero.toml", kValid + "[run]\nmax_points = 0\n");
  w.Write("run-record-empty.toml", kValid + "[run]\nrecord = \"\"\n");
  w.Write("run-record-bad-filter.toml", kValid + "[run]\nrecord = \"instance.L = 200\"\n");
  w.Write("run-record-deep.toml",
          kValid + "[run]\nrecord = '" + Repeat("(", 70) + "a.b == 1" + Repeat(")", 70) + "'\n");
  w.Write("run-unknown-key.toml", kValid + "[run]\nthreads = 4\n");
  w.Write("sweep-not-table.toml", kValid + "sweep = [1, 2]\n");

  // Regressions. An integer beyond 2^53 where a number is read escaped as
  // std::bad_optional_access (toml++'s value<double>() gives none for it).
  w.Write("regress-integer-beyond-2p53-instance.toml",
          kWorld + kController + "[instance]\nL = 9007199254740993\nalpha_deg = 1\n");
  w.Write("regress-integer-beyond-2p53-double-param.toml",
          kWorld + kFamily + "[controller]\nplugin = \"go_to_goal\"\ngain = -9007199254740993\n");
  // toml++ 3.3.0 reaches __builtin_unreachable for a non-ASCII character where whitespace may be
  // (toml_ubsan_ignorelist.txt): the input scripts/fuzz found, and shorter ones.
  w.Write(
      "regress-toml-non-ascii-after-string.toml",
      kWorld + kFamily +
          "[controller]\nplugin = \"text_param\"\nroute = \"= \"\xC3\x9Cmlaut: 127.0.0.1:7400\n");
  w.Write("regress-toml-non-ascii-line-start.toml", kValid + "\xC3\x9C = 1\n");
  w.Write("regress-toml-non-ascii-after-number.toml",
          kWorld + kController + "[instance]\nL = 400\nalpha_deg = 45\xC2\xB0\n");
  w.Write("regress-toml-non-ascii-after-line-ending-backslash.toml",
          "description = \"\"\"\\\n\xC2\xA7\"\"\"\n" + kValid);
}

// --- set_parser ----------------------------------------------------------------------------

void SetParserSeeds(Writer& w, const fs::path& source) {
  int n = 0;
  for (const std::vector<std::string>& args : DocArguments(source, "--set")) {
    w.Write("doc-set-" + std::to_string(++n) + ".txt", Lines(args));
  }
  n = 0;
  for (const std::vector<std::string>& args : DocArguments(source, "--param")) {
    w.Write("doc-param-" + std::to_string(++n) + ".txt", Lines(args));
  }
  const std::pair<const char*, std::string> seeds[] = {
      {"valid-params", "controller.gain=0.75\ncontroller.count=7\ncontroller.flag=true\n"},
      {"valid-bare-params", "gain=0.25\ncount=0\nflag=false\n"},
      {"valid-instance", "instance.L=1e3\ninstance.alpha_deg=90.0\ninstance.ladder_length=50\n"},
      {"valid-run",
       "run.tolerance=0.1\nrun.max_steps=10\nrun.dt=0.5\nrun.max_points=3\n"
       "run.record=controller.plugin == \"go_to_goal\" && !(instance.L < 1)\n"},
      {"valid-text-param",
       "controller.plugin=text_param\ncontroller.label=10.0.0.2:7400\n"
       "controller.route=\"stay\"\nlabel=Ümlaut ☃\n"},
      {"valid-solver", "solver.plugin=lower_bound\n"},
      {"valid-whole-section",
       "world={plugin = \"kinematic\"}\ncontroller={ plugin = \"go_to_goal\", "
       "count = 3 }\n"},
      {"valid-name", "name=renamed\ndescription=\"free text\"\n"},
      {"valid-spaces", "  controller.gain  =  0.5  \n"},
      {"valid-last-wins", "controller.gain=0.1\ncontroller.gain=0.2\n"},
      {"valid-plugin-switch", "plugin=text_param\nroute=direct\n"},
      {"valid-multiline-value",
       "run.record=instance.L == 400\0controller.label='''a\nb'''\0"
       "controller.plugin=text_param"s},
      {"instance-mixed", "instance.a_start=[0, 0]\n"},
      {"instance-points",
       "instance={ladder_length = 100, a_start = [0, 0], b_start = [100, 0], "
       "a_goal = [0, 100], b_goal = [100, 100]}\n"},
      {"no-equals", "controller.gain\n"},
      {"empty", ""},
      {"empty-line-between", "controller.gain=0.5\n\ncontroller.count=1\n"},
      {"empty-value", "controller.gain=\n"},
      {"empty-key", "=1\n"},
      {"empty-key-part", "controller..gain=1\n.gain=1\ngain.=1\n"},
      {"sweep-refused", "sweep.x=1\n"},
      {"not-a-table", "controller.gain.x=1\nname.x=1\n"},
      {"new-section", "colour.red=1\n"},
      {"unknown-param", "controller.speed=2\nspeed=2\n"},
      {"wrong-types", "controller.count=2.5\ncontroller.flag=1\ncontroller.gain=\"0.5\"\n"},
      {"unterminated-values",
       "controller.gain=[1,\ncontroller.gain='abc\ncontroller.gain=\"abc\n"
       "controller.gain={a = \n"},
      {"value-with-toml-after", "controller.gain=1\nx = 2\0controller.count=1 # comment"s},
      {"value-table-header", "controller.gain=1\n[t]\0"s},
      {"huge-integers", "instance.L=9223372036854775807\ncontroller.count=9223372036854775808\n"},
      {"huge-integer-double", "instance.L=9007199254740993\n"},
      {"huge-integer-param", "controller.gain=-9007199254740993\n"},
      {"huge-floats", "instance.L=1e308\ninstance.alpha_deg=1e309\ncontroller.gain=5e-324\n"},
      {"non-finite", "instance.L=inf\ninstance.alpha_deg=nan\ncontroller.gain=-inf\n"},
      {"dates", "instance.L=1979-05-27\ncontroller.gain=07:32:00\n"},
      {"unicode-key", "contrôleur.gain=1\ncontroller.☃=1\n"},
      {"invalid-utf8-label", "controller.plugin=text_param\ncontroller.label=\xff\xfe\n"},
      {"invalid-utf8-name", "name=\xc3\x28\n"},
      {"invalid-utf8-record", "run.record=controller.plugin == \"\xff\"\n"},
      {"invalid-utf8-key", "controller.\xff=1\n"},
      {"nul-separated", "controller.gain=0.5\0controller.count=1\0"s},
      {"deep-array-value", "controller.gain=" + Repeat("[", 300) + Repeat("]", 300) + "\n"},
      {"deep-key", Repeat("a.", 500) + "b=1\n"},
      {"record-bad", "run.record=instance.L = 200\n"},
      {"record-empty-string", "run.record=\"\"\n"},
      {"world-replaced-by-value", "world=3\n"},
      {"plugin-unknown", "controller.plugin=alg2\nplugin=nope\n"},
      {"plugin-wrong-kind", "world.plugin=go_to_goal\nplugin=kinematic\n"},
      {"plugin-number", "controller.plugin=3\n"},
      // Regressions: a bare --set value that is not UTF-8 reached the resolved config, whose
      // dump() then threw nlohmann's type_error (the first input is the one scripts/fuzz found);
      // an integer beyond 2^53 for a number escaped as std::bad_optional_access.
      {"regress-invalid-utf8-record", "run.record=controller.plugin == \"\xff\"\n"},
      {"regress-invalid-utf8-label", "controller.plugin=text_param\ncontroller.label=a\xc3\x28\n"},
      {"regress-invalid-utf8-param", "plugin=text_param\nroute=\xed\xa0\x80\n"},
      {"regress-integer-beyond-2p53", "instance.L=9007199254740993\n"},
  };
  for (const auto& [name, text] : seeds) w.Write(std::string(name) + ".txt", text);
}

// --- sweep_grammar -------------------------------------------------------------------------

void SweepGrammarSeeds(Writer& w, const std::vector<std::pair<std::string, std::string>>& configs,
                       const std::vector<std::pair<std::string, std::string>>& doc_blocks) {
  for (const auto& [name, text] : configs) w.Write("config-" + name + ".toml", text);
  for (const auto& [name, text] : doc_blocks) w.Write("doc-" + name + ".toml", text);
  const std::pair<const char*, std::string> seeds[] = {
      {"no-sweep", kValid},
      {"list", "[sweep]\n\"controller.gain\" = [0.0, 0.5, 1]\n"},
      {"lists-three-axes",
       "[sweep]\nb = [1, 2]\n\"a.x\" = [true, false]\n\"c.d.e\" = [\"x\", \"y\", \"z\"]\n"},
      {"range-up", "[sweep]\n\"instance.L\" = { from = 200, to = 1600, step = 200 }\n"},
      {"range-down", "[sweep]\n\"instance.L\" = { from = 10, to = 0, step = -2 }\n"},
      {"range-tenths", "[sweep]\n\"controller.gain\" = { from = 0, to = 1, step = 0.1 }\n"},
      {"range-one-value", "[sweep]\n\"x.y\" = { from = 3, to = 3, step = 1 }\n"},
      {"range-table-syntax", "[sweep.\"instance.L\"]\nfrom = 1\nto = 5\nstep = 2\n"},
      {"list-of-tables",
       "[sweep]\ncontroller = [{ plugin = \"go_to_goal\", gain = 0.1 }, { plugin = \"text_param\", "
       "label = \"a b\" }]\n"},
      {"nested-arrays", "[sweep]\n\"instance.a_start\" = [[0, 0], [1.5, -2], [[]]]\n"},
      {"strings-escapes",
       "[sweep]\n\"controller.label\" = [\"q\\\"uote\", \"back\\\\slash\", \"new\\nline\", "
       "\"tab\\t\", \"ü☃\\U0001F600\", 'lit\\eral', \"\"]\n"},
      {"strings-control-chars",
       "[sweep]\n\"controller.label\" = [\"cr\\r\", \"bell\\u0007\", \"del\\u007f\", "
       "\"nul\\u0000\", "
       "\"esc\\e\", \"ff\\f\", \"bs\\b\"]\n"},
      {"table-odd-keys",
       "[sweep]\ncontroller = [{ \"a b\" = 1, \"\" = 2, \"q\\\"\" = 3, \"ü\" = 4, \"cr\\r\" = 5 "
       "}]\n"},
      {"key-odd", "[sweep]\n\"a=b\" = [1, 2]\n\"; x\" = [1]\n\"ü.☃\" = [1]\n\"\" = [1]\n"},
      {"key-empty-part", "[sweep]\n\"a..b\" = [1]\n"},
      {"key-trailing-dot", "[sweep]\n\"a.\" = [1]\n"},
      {"numbers-same-canonical", "[sweep]\n\"x.y\" = [200, 200.0]\n"},
      {"numbers-zero-signs", "[sweep]\n\"x.y\" = [0, -0.0, 0.0, +0]\n"},
      {"numbers-nan-inf", "[sweep]\n\"x.y\" = [nan, -nan, inf, -inf]\n"},
      {"numbers-huge",
       "[sweep]\n\"x.y\" = [9223372036854775807, -9223372036854775808, "
       "1.7976931348623157e308, 5e-324, 1e16, 1e21]\n"},
      {"numbers-big-fixed-floats",
       "[sweep]\n\"x.y\" = [12345678901234567000.0, 1.2e19, 9.3e18, "
       "123456789012345680000.0]\n"},
      {"range-rounding-duplicates",
       "[sweep]\n\"x.y\" = { from = 1e17, to = 1.0000000000000002e17, "
       "step = 1 }\n"},
      {"range-huge-count", "[sweep]\n\"x.y\" = { from = 0, to = 1e9, step = 1 }\n"},
      {"range-billion-plus", "[sweep]\n\"x.y\" = { from = 0, to = 1e9, step = 0.5 }\n"},
      {"range-overflowing-span",
       "[sweep]\n\"x.y\" = { from = -1e308, to = 1e308, step = 1e300 }\n"},
      {"range-near-max",
       "[sweep]\n\"x.y\" = { from = 1.7e308, to = 1.7976931348623157e308, step = "
       "1e307 }\n"},
      {"range-tiny-step", "[sweep]\n\"x.y\" = { from = 0, to = 1e-300, step = 5e-324 }\n"},
      {"range-step-zero", "[sweep]\n\"x.y\" = { from = 0, to = 1, step = 0 }\n"},
      {"range-step-negative-zero", "[sweep]\n\"x.y\" = { from = 0, to = 1, step = -0.0 }\n"},
      {"range-wrong-sign", "[sweep]\n\"x.y\" = { from = 0, to = 1, step = -1 }\n"},
      {"range-missing-step", "[sweep]\n\"x.y\" = { from = 0, to = 1 }\n"},
      {"range-string", "[sweep]\n\"x.y\" = { from = \"0\", to = 1, step = 1 }\n"},
      {"range-non-finite", "[sweep]\n\"x.y\" = { from = 0, to = inf, step = 1 }\n"},
      {"range-unknown-key", "[sweep]\n\"x.y\" = { from = 0, to = 1, step = 1, by = 2 }\n"},
      {"range-huge-int",
       "[sweep]\n\"x.y\" = { from = 9007199254740993, to = 9007199254740995, step = "
       "1 }\n"},
      {"empty-list", "[sweep]\n\"x.y\" = []\n"},
      {"empty-sweep", "[sweep]\n"},
      {"single-value", "[sweep]\n\"x.y\" = 3\n"},
      {"dates", "[sweep]\n\"x.y\" = [1979-05-27, 07:32:00]\n"},
      {"sweep-not-table", "sweep = 3\n"},
      {"max-points-small", "[run]\nmax_points = 3\n[sweep]\n\"a.b\" = [1, 2]\n\"c.d\" = [1, 2]\n"},
      {"max-points-exact", "[run]\nmax_points = 4\n[sweep]\n\"a.b\" = [1, 2]\n\"c.d\" = [1, 2]\n"},
      {"max-points-zero", "[run]\nmax_points = 0\n[sweep]\n\"a.b\" = [1]\n"},
      {"max-points-float", "[run]\nmax_points = 2.0\n[sweep]\n\"a.b\" = [1]\n"},
      {"too-many-points",
       "[sweep]\n\"a.b\" = { from = 1, to = 100, step = 1 }\n\"c.d\" = { from = 1, to = "
       "101, step = 1 }\n"},
      {"many-small-axes", "[sweep]\n" +
                              [] {
                                std::string s;
                                for (int i = 0; i < 20; ++i)
                                  s += "\"k" + std::to_string(i) + ".x\" = [1, 2]\n";
                                return s;
                              }()},
      {"deep-list-value", "[sweep]\n\"x.y\" = [" + Repeat("[", 250) + Repeat("]", 250) + "]\n"},
      {"deep-table-value",
       "[sweep]\nx = [" + Repeat("{a = ", 250) + "1" + Repeat("}", 250) + "]\n"},
      {"long-list", "[sweep]\n\"x.y\" = [" +
                        [] {
                          std::string s;
                          for (int i = 0; i < 600; ++i) s += std::to_string(i) + ",";
                          return s;
                        }() +
                        "]\n"},
      {"nul-in-text", "[sweep]\n\"x.y\" = [1,\0 2]\n"s},
      {"unterminated-string", "[sweep]\n\"x.y\" = [\"abc]\n"},
      {"unterminated-table", "[sweep\n\"x.y\" = [1]\n"},
      {"invalid-utf8", "[sweep]\n\"x.y\" = [\"\xff\"]\n"},
      {"dotted-unquoted", "[sweep]\nx.y = [1, 2]\n"},
      // Regressions: a string with a control character other than \n and \t, and a float of 2^63
      // or more (the input scripts/fuzz found, shortened), had canonical values that are not
      // TOML, which --set took for bare strings; a range of a billion values was made before the
      // limit was checked (out of memory); an integer beyond 2^53 in a range escaped as
      // std::bad_optional_access.
      {"regress-control-char-in-string",
       "[sweep]\n\"controller.label\" = [\"a\\rb\", \"c\\u0001\"]\n"},
      {"regress-control-char-in-table-key", "[sweep]\ncontroller = [{ \"cr\\r\" = 5 }]\n"},
      {"regress-float-beyond-int64",
       "[sweep]\nworld = [{ plugin = \"spring_damper\", damping = 92233720368547758070.01 }]\n"},
      {"regress-range-over-the-limit", "[sweep]\n\"x.y\" = { from = 0, to = 1e9, step = 1 }\n"},
      {"regress-range-integer-beyond-2p53",
       "[sweep]\n\"x.y\" = { from = 9007199254740993, to = 9007199254740999, step = 2 }\n"},
  };
  for (const auto& [name, text] : seeds) w.Write(std::string(name) + ".toml", text);
}

// --- record_filter -------------------------------------------------------------------------

void RecordFilterSeeds(Writer& w, const std::vector<std::pair<std::string, std::string>>& configs,
                       const fs::path& source) {
  int n = 0;
  for (const std::string& f : ConfigFilters(configs)) {
    w.Write("config-" + std::to_string(++n) + ".txt", f);
  }
  n = 0;
  for (const std::vector<std::string>& args : DocArguments(source, "--set")) {
    for (const std::string& a : args) {
      if (a.rfind("run.record=", 0) == 0)
        w.Write("doc-" + std::to_string(++n) + ".txt", a.substr(11));
    }
  }
  const std::pair<const char*, std::string> seeds[] = {
      {"none", "none"},
      {"all", "  all \n"},
      {"none-inside", "none && instance.L == 1"},
      {"all-inside", "instance.L == 1 || all"},
      {"empty", ""},
      {"spaces", " \t\r\n"},
      {"every-op",
       "instance.L == 400 && instance.L != 1 && instance.L < 401 && instance.L <= 400 "
       "&& instance.L > 399 && instance.L >= 400"},
      {"in-not-in",
       "controller.plugin in [\"text_param\", \"x\"] || controller.count not in [1, 2, "
       "\"a\", true]"},
      {"strings", "controller.label == \"Ümlaut: 127.0.0.1:7400 \\\"quoted\\\" back\\\\slash\""},
      {"bools", "controller.flag == false && controller.flag != true"},
      {"nested",
       "!(instance.L == 400 || !(controller.gain < 0.5)) && (world.plugin == "
       "\"kinematic\")"},
      {"missing-keys", "controller.c == 0.5 || !(controller.c != 0.5) || instance.x.y in [1]"},
      {"through-non-object",
       "instance.L.x == 1 || run.record.x == \"a\" || instance.a_start.x == 0"},
      {"type-mismatch",
       "instance.L == \"400\" || controller.label == 1 || controller.flag == 0 || "
       "instance.a_start == 0"},
      {"numbers",
       "run.tolerance == 5e-1 && run.max_steps == 1e5 && instance.L == +400. "
       "&& instance.L == 400.0 && controller.gain == .5"},
      {"numbers-edges",
       "instance.max_speed == 1.7976931348623157e308 || instance.a_goal == 5e-324 "
       "|| instance.robot_radius == -0 || run.max_steps == 1e12"},
      {"number-overflow", "instance.L < 1e309"},
      {"number-underflow", "instance.L > 1e-400"},
      {"number-malformed", "instance.L == 1e || instance.L == 1.2.3 || instance.L == 1abc"},
      {"number-sign-only", "instance.L == - || instance.L == +"},
      {"number-non-finite", "instance.L < inf || instance.L > -nan"},
      {"number-long", "instance.L == " + std::string(500, '9') + "." + std::string(500, '0')},
      {"string-unterminated", "controller.plugin == \"go_to_goal"},
      {"string-bad-escape", "controller.plugin == \"a\\n\""},
      {"string-escape-at-end", "controller.plugin == \"a\\"},
      {"string-nul", "controller.plugin == \"a\0b\""s},
      {"string-unicode", "controller.label in [\"☃\", \"\\\\\", \"\xf0\x9f\x98\x80\"]"},
      {"string-invalid-utf8", "controller.label == \"\xff\xfe\""},
      {"single-equals", "instance.L = 200"},
      {"single-and", "instance.L == 200 & instance.L == 1"},
      {"single-or", "instance.L == 200 | instance.L == 1"},
      {"ordering-string", "controller.plugin < \"alg2\""},
      {"ordering-bool", "controller.flag >= true"},
      {"undotted-key", "L == 200"},
      {"key-trailing-dot", "instance. == 1"},
      {"key-digit-part", "instance.1 == 1"},
      {"key-vs-key", "instance.L == instance.alpha_deg"},
      {"bare-word-value", "controller.plugin == alg1"},
      {"not-without-in", "instance.L not [1]"},
      {"in-without-list", "instance.L in 1"},
      {"list-empty", "instance.L in []"},
      {"list-unterminated", "instance.alpha_deg in [1, 45"},
      {"list-trailing-comma", "instance.alpha_deg in [1, 45,]"},
      {"unmatched-open", "(instance.L == 1"},
      {"unmatched-close", "instance.L == 1)"},
      {"dangling-and", "instance.L == 1 &&"},
      {"dangling-not", "!"},
      {"after-complete", "instance.L == 1 instance.L == 2"},
      {"control-char", "instance.L == 1 \x01"},
      {"unicode-outside-string", "instance.L ≥ 1"},
      {"nul-outside-string", "instance.L == 1\0"s},
      {"deep-64", Repeat("(", 63) + "!instance.L == 1" + Repeat(")", 63)},
      {"deep-65", Repeat("!", 65) + "instance.L == 1"},
      {"deep-parens-200", Repeat("(", 200) + "instance.L == 1" + Repeat(")", 200)},
      {"long-4096", Padded("instance.L == 1" + Repeat(" || instance.L == 1", 214), 4096)},
      {"long-4097", Padded("instance.L == 1" + Repeat(" || instance.L == 1", 214), 4097)},
      {"many-ors", Repeat("instance.L == 1 || ", 150) + "instance.L == 400"},
      {"many-keys",
       [] {
         std::string s = "a0.x == 1";
         for (int i = 1; i < 100; ++i) s += " && a" + std::to_string(i) + ".x == 1";
         return s;
       }()},
  };
  for (const auto& [name, text] : seeds) w.Write(std::string(name) + ".txt", text);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const fs::path source = argv[1], corpus = argv[2];
  const auto configs = ShippedConfigs(source);
  const auto doc_blocks = DocTomlBlocks(source);
  Writer config_loader(corpus, "config_loader"), set_parser(corpus, "set_parser"),
      sweep_grammar(corpus, "sweep_grammar"), record_filter(corpus, "record_filter");
  ConfigLoaderSeeds(config_loader, configs, doc_blocks);
  SetParserSeeds(set_parser, source);
  SweepGrammarSeeds(sweep_grammar, configs, doc_blocks);
  RecordFilterSeeds(record_filter, configs, source);
  bool ok = true;
  for (const Writer* w : {&config_loader, &set_parser, &sweep_grammar, &record_filter}) {
    ok = ok && w->ok;
  }
  std::printf(
      "wrote %zu config_loader, %zu set_parser, %zu sweep_grammar, %zu record_filter inputs "
      "into %s\n",
      config_loader.count(), set_parser.count(), sweep_grammar.count(), record_filter.count(),
      corpus.string().c_str());
  return ok ? 0 : 1;
}
