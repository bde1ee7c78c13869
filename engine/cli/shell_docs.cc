#include "shell_docs.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "error.h"

namespace ladder {
namespace {

std::string Join(const std::vector<std::string>& parts, const std::string& separator);

// What a value is, for completing it: a file, a folder, one of some words, or anything.
struct ValueKind {
  bool file = false, folder = false;
  std::vector<std::string> words;
};

// By the value's name in the help (its type_name), the one place the command line says it.
ValueKind KindOf(const std::string& type_name) {
  ValueKind k;
  static const std::vector<std::string> kFiles = {"CONFIG", "DB",     "FILE", "IN.db...",
                                                  "LIB.so", "OUT.db", "PATH"};
  if (std::find(kFiles.begin(), kFiles.end(), type_name) != kFiles.end()) k.file = true;
  if (type_name == "DIR") k.folder = true;
  if (type_name == "FORMAT") k.words = {"table", "csv", "json"};
  if (type_name == "KIND") k.words = {"controller", "world", "solver"};
  if (type_name == "SHELL") k.words = {"bash", "zsh", "fish"};
  return k;
}

struct Opt {
  std::vector<std::string> flags;  // "-q", "--quiet"
  std::string value;               // its value's name; "" for a flag
  std::string constraint;          // what its checks allow ("INT in [0 - 1024]"), or ""
  std::string help;
  bool repeatable = false;
  ValueKind kind;
};

struct Positional {
  std::string name, value, constraint, help;
  bool many = false, required = true;
  ValueKind kind;
};

struct Command {
  std::string name, help;
  std::vector<Opt> options;
  std::vector<Positional> positionals;
};

// CLI11's type name of an option: its value's name, then what its checks allow after a colon
// ("N:INT in [0 - 1024]", "FORMAT:{table,csv,json}"). A check of a set gives the words to complete.
void SplitTypeName(const std::string& type_name, std::string& value, std::string& constraint,
                   ValueKind& kind) {
  const size_t colon = type_name.find(':');
  value = type_name.substr(0, colon);
  constraint = colon == std::string::npos ? "" : type_name.substr(colon + 1);
  kind = KindOf(value);
  if (constraint.size() > 2 && constraint.front() == '{' && constraint.back() == '}') {
    kind.words.clear();
    std::string word;
    for (char c : constraint.substr(1, constraint.size() - 2)) {
      if (c == ',') {
        kind.words.push_back(word);
        word.clear();
      } else {
        word += c;
      }
    }
    kind.words.push_back(word);
    constraint = "one of " + Join(kind.words, ", ");
  }
}

void Read(const CLI::App& app, std::vector<Opt>& options, std::vector<Positional>& positionals) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->nonpositional()) {
      Opt opt;
      for (const std::string& s : o->get_snames()) opt.flags.push_back("-" + s);
      for (const std::string& l : o->get_lnames()) opt.flags.push_back("--" + l);
      if (o->get_type_size_max() > 0) {
        SplitTypeName(o->get_type_name(), opt.value, opt.constraint, opt.kind);
      }
      opt.help = o->get_description();
      opt.repeatable = o->get_items_expected_max() > 1;
      options.push_back(std::move(opt));
    } else {
      Positional p;
      p.name = o->get_name();
      SplitTypeName(o->get_type_name(), p.value, p.constraint, p.kind);
      p.help = o->get_description();
      p.many = o->get_items_expected_max() > 1;
      p.required = o->get_required();
      positionals.push_back(std::move(p));
    }
  }
}

struct Model {
  std::string name, help;
  std::vector<Opt> globals;
  std::vector<Command> commands;
};

Model Describe(const CLI::App& app) {
  Model m;
  m.name = app.get_name();
  m.help = app.get_description();
  std::vector<Positional> none;
  Read(app, m.globals, none);
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    Command c;
    c.name = sub->get_name();
    c.help = sub->get_description();
    Read(*sub, c.options, c.positionals);
    m.commands.push_back(std::move(c));
  }
  return m;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i > 0 ? separator : "") + parts[i];
  return out;
}

// A shell's single-quoted word.
std::string Quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// ----------------------------------------------------------------------------------------------
// bash

// The bash words that complete a value of this kind into COMPREPLY.
std::string BashValue(const ValueKind& k) {
  if (k.file) return "COMPREPLY=($(compgen -f -- \"$cur\"))";
  if (k.folder) return "COMPREPLY=($(compgen -d -- \"$cur\"))";
  if (!k.words.empty())
    return "COMPREPLY=($(compgen -W " + Quoted(Join(k.words, " ")) + " -- \"$cur\"))";
  return "COMPREPLY=()";
}

std::string Bash(const Model& m) {
  std::ostringstream s;
  const std::string fn = "_" + m.name;
  std::vector<std::string> names, global_flags, global_takes;
  for (const Command& c : m.commands) names.push_back(c.name);
  for (const Opt& o : m.globals) {
    for (const std::string& f : o.flags) {
      global_flags.push_back(f);
      if (!o.value.empty()) global_takes.push_back(f);
    }
  }
  s << "# bash completion for " << m.name << ", made by '" << m.name
    << " completion bash' from its own command line.\n"
    << "# Load it with: source <(" << m.name << " completion bash)\n"
    << fn << "() {\n"
    << "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} sub= at=0 i\n"
    << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
    << "    case ${COMP_WORDS[i]} in\n"
    << "      " << Join(names, "|") << ") sub=${COMP_WORDS[i]}; at=$i; break ;;\n"
    << "    esac\n"
    << "  done\n";
  // The value of a global option, wherever it is.
  for (const Opt& o : m.globals) {
    if (o.value.empty()) continue;
    s << "  case $prev in " << Join(o.flags, "|") << ") " << BashValue(o.kind)
      << "; return ;; esac\n";
  }
  s << "  case $sub in\n";
  s << "    '')\n"
    << "      if [[ $cur == -* ]]; then\n"
    << "        COMPREPLY=($(compgen -W " << Quoted(Join(global_flags, " ")) << " -- \"$cur\"))\n"
    << "      else\n"
    << "        COMPREPLY=($(compgen -W " << Quoted(Join(names, " ")) << " -- \"$cur\"))\n"
    << "      fi ;;\n";
  for (const Command& c : m.commands) {
    std::vector<std::string> flags = global_flags, takes = global_takes;
    for (const Opt& o : c.options) {
      for (const std::string& f : o.flags) {
        if (std::find(flags.begin(), flags.end(), f) != flags.end()) continue;
        flags.push_back(f);
        if (!o.value.empty()) takes.push_back(f);
      }
    }
    s << "    " << c.name << ")\n";
    for (const Opt& o : c.options) {
      if (o.value.empty()) continue;
      s << "      case $prev in " << Join(o.flags, "|") << ") " << BashValue(o.kind)
        << "; return ;; esac\n";
    }
    s << "      if [[ $cur == -* ]]; then\n"
      << "        COMPREPLY=($(compgen -W " << Quoted(Join(flags, " ")) << " -- \"$cur\"))\n"
      << "        return\n"
      << "      fi\n";
    if (c.positionals.empty()) {
      s << "      COMPREPLY=() ;;\n";
      continue;
    }
    // Which positional the word is: the words after the command that are neither options nor
    // their values.
    s << "      local takes=" << Quoted(" " + Join(takes, " ") + " ") << " n=0 skip=0\n"
      << "      for ((i = at + 1; i < COMP_CWORD; i++)); do\n"
      << "        if ((skip)); then skip=0; continue; fi\n"
      << "        case ${COMP_WORDS[i]} in\n"
      << "          --*=*) ;;\n"
      << "          -*) [[ $takes == *\" ${COMP_WORDS[i]} \"* ]] && skip=1 ;;\n"
      << "          *) ((n++)) ;;\n"
      << "        esac\n"
      << "      done\n"
      << "      case $n in\n";
    for (size_t k = 0; k < c.positionals.size(); ++k) {
      const bool last = k + 1 == c.positionals.size();
      s << "        " << (last && c.positionals[k].many ? "*" : std::to_string(k)) << ") "
        << BashValue(c.positionals[k].kind) << " ;;\n";
    }
    s << "        *) COMPREPLY=() ;;\n"
      << "      esac ;;\n";
  }
  s << "  esac\n"
    << "}\n"
    << "complete -o filenames -F " << fn << " " << m.name << "\n";
  return s.str();
}

// ----------------------------------------------------------------------------------------------
// zsh

// Text inside [...] of an _arguments spec, within a single-quoted word.
std::string ZshHelp(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '[' || c == ']' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string ZshAction(const ValueKind& k) {
  if (k.file) return "_files";
  if (k.folder) return "_files -/";
  if (!k.words.empty()) return "(" + Join(k.words, " ") + ")";
  return " ";
}

// One _arguments spec of an option, as shell words.
std::string ZshOption(const Opt& o) {
  std::string value = o.value.empty() ? "" : ":" + o.value + ":" + ZshAction(o.kind);
  const std::string help = "[" + ZshHelp(o.help) + "]" + value;
  if (o.flags.size() == 1) return Quoted((o.repeatable ? "*" : "") + o.flags[0] + help);
  // Either name, not both: (-q --quiet){-q,--quiet}'[...]'.
  return Quoted((o.repeatable ? "*" : "(" + Join(o.flags, " ") + ")")) + "{" + Join(o.flags, ",") +
         "}" + Quoted(help);
}

std::string Zsh(const Model& m) {
  std::ostringstream s;
  const std::string fn = "_" + m.name;
  s << "#compdef " << m.name << "\n"
    << "# zsh completion for " << m.name << ", made by '" << m.name
    << " completion zsh' from its own command line.\n"
    << "# Load it with: source <(" << m.name << " completion zsh), after compinit; or save it as "
    << fn << " in a folder of $fpath.\n"
    << fn << "() {\n"
    << "  local curcontext=$curcontext state line ret=1\n"
    << "  local -a globals commands\n"
    << "  globals=(\n";
  for (const Opt& o : m.globals) s << "    " << ZshOption(o) << "\n";
  s << "  )\n"
    << "  commands=(\n";
  for (const Command& c : m.commands) {
    std::string name;
    for (char ch : c.name) name += ch == ':' ? std::string("\\:") : std::string(1, ch);
    s << "    " << Quoted(name + ":" + c.help) << "\n";
  }
  s << "  )\n"
    << "  _arguments -C $globals '1:command:->command' '*::argument:->argument' && ret=0\n"
    << "  case $state in\n"
    << "    command) _describe -t commands '" << m.name << " command' commands && ret=0 ;;\n"
    << "    argument)\n"
    << "      case $words[1] in\n";
  for (const Command& c : m.commands) {
    s << "        " << c.name << ") _arguments $globals";
    for (const Opt& o : c.options) s << " \\\n            " << ZshOption(o);
    for (size_t k = 0; k < c.positionals.size(); ++k) {
      const Positional& p = c.positionals[k];
      const std::string where = p.many ? "*" : std::to_string(k + 1);
      s << " \\\n            " << Quoted(where + ":" + p.value + ":" + ZshAction(p.kind));
    }
    s << " && ret=0 ;;\n";
  }
  s << "      esac ;;\n"
    << "  esac\n"
    << "  return ret\n"
    << "}\n"
    << "if [[ ${zsh_eval_context[-1]} == loadautofunc ]]; then\n"
    << "  " << fn << " \"$@\"\n"
    << "else\n"
    << "  compdef " << fn << " " << m.name << "\n"
    << "fi\n";
  return s.str();
}

// ----------------------------------------------------------------------------------------------
// fish

std::string FishOption(const std::string& name, const std::string& condition, const Opt& o) {
  std::string line = "complete -c " + name;
  if (!condition.empty()) line += " -n " + Quoted(condition);
  for (const std::string& f : o.flags) {
    line += f.rfind("--", 0) == 0 ? " -l " + f.substr(2) : " -s " + f.substr(1);
  }
  if (!o.value.empty()) {
    if (o.kind.file) {
      line += " -r -F";
    } else if (o.kind.folder) {
      line += " -x -a '(__fish_complete_directories)'";
    } else if (!o.kind.words.empty()) {
      line += " -x -a " + Quoted(Join(o.kind.words, " "));
    } else {
      line += " -x";
    }
  }
  return line + " -d " + Quoted(o.help) + "\n";
}

std::string Fish(const Model& m) {
  std::ostringstream s;
  std::vector<std::string> names;
  for (const Command& c : m.commands) names.push_back(c.name);
  s << "# fish completion for " << m.name << ", made by '" << m.name
    << " completion fish' from its own command line.\n"
    << "# Load it with: " << m.name << " completion fish | source; or save it as " << m.name
    << ".fish in ~/.config/fish/completions.\n"
    << "complete -c " << m.name << " -f\n";
  for (const Opt& o : m.globals) s << FishOption(m.name, "", o);
  for (const Command& c : m.commands) {
    s << "complete -c " << m.name << " -n __fish_use_subcommand -a " << c.name << " -d "
      << Quoted(c.help) << "\n";
  }
  for (const Command& c : m.commands) {
    const std::string when = "__fish_seen_subcommand_from " + c.name;
    for (const Opt& o : c.options) s << FishOption(m.name, when, o);
    // Its positionals: files, or the words of the first that has words.
    bool files = false;
    std::vector<std::string> words;
    for (const Positional& p : c.positionals) {
      files = files || p.kind.file || p.kind.folder;
      if (words.empty()) words = p.kind.words;
    }
    if (files) s << "complete -c " << m.name << " -n " << Quoted(when) << " -F\n";
    if (!words.empty()) {
      s << "complete -c " << m.name << " -n " << Quoted(when) << " -x -a "
        << Quoted(Join(words, " ")) << "\n";
    }
  }
  return s.str();
}

// ----------------------------------------------------------------------------------------------
// man

// Text for roff: backslashes and hyphens escaped, and a line never starting with a control
// character.
std::string Roff(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

std::string OptionLine(const Opt& o) {
  std::vector<std::string> names;
  for (const std::string& f : o.flags) names.push_back("\\fB" + Roff(f) + "\\fR");
  std::string line = Join(names, ", ");
  if (!o.value.empty()) line += " \\fI" + Roff(o.value) + "\\fR";
  return line;
}

std::string OptionHelp(const Opt& o) {
  return Roff(o.help + (o.constraint.empty() ? "" : " (" + o.constraint + ")"));
}

std::string Usage(const std::string& program, const Command& c) {
  std::string line = "\\fB" + Roff(program) + " " + Roff(c.name) + "\\fR";
  for (const Positional& p : c.positionals) {
    const std::string v = "\\fI" + Roff(p.value) + "\\fR";
    line += " " + (p.required ? v : "[" + v + "]");
  }
  if (!c.options.empty()) line += " [\\fIoptions\\fR]";
  return line;
}

std::string Man(const Model& m, const std::string& version) {
  std::ostringstream s;
  s << ".\\\" The man page of " << m.name << ", made by '" << m.name
    << " manpage' from its own command line.\n"
    << ".TH "
    << "LADDER"
    << " 1 \"\" \"" << Roff(m.name + " " + version) << "\" \"User Commands\"\n"
    << ".SH NAME\n"
    << Roff(m.name) << " \\- "
    << Roff(m.help.substr(m.help.find(':') == std::string::npos ? 0 : m.help.find(':') + 2)) << "\n"
    << ".SH SYNOPSIS\n"
    << ".B " << Roff(m.name) << "\n[\\fIglobal options\\fR] \\fIcommand\\fR [\\fIoptions\\fR]\n";
  for (const Command& c : m.commands) s << ".br\n" << Usage(m.name, c) << "\n";
  s << ".SH DESCRIPTION\n"
    << Roff(m.name)
    << " runs experiments with omnidirectional robots carrying a payload: sweeps "
       "of configs into an SQLite results DB, the reference solvers, queries, reports and "
       "renders. Results go to standard output; errors and warnings go to standard error, each "
       "as one sentence starting with \\(lq"
    << Roff(m.name)
    << ":\\(rq. The global options may "
       "also come after the command. The user guide (docs/user-guide.md) says more of each.\n"
    << ".SH GLOBAL OPTIONS\n";
  for (const Opt& o : m.globals) s << ".TP\n" << OptionLine(o) << "\n" << OptionHelp(o) << "\n";
  s << ".SH COMMANDS\n";
  for (const Command& c : m.commands) {
    s << ".SS \"" << Roff(m.name) << " " << Roff(c.name) << "\"\n"
      << Usage(m.name, c) << "\n.PP\n"
      << Roff(c.help) << ".\n";
    for (const Positional& p : c.positionals) {
      s << ".TP\n\\fI" << Roff(p.value) << "\\fR\n" << Roff(p.help) << "\n";
    }
    for (const Opt& o : c.options) s << ".TP\n" << OptionLine(o) << "\n" << OptionHelp(o) << "\n";
  }
  s << ".SH EXIT STATUS\n"
    << ".TP\n0\nsuccess\n"
    << ".TP\n1\na runtime failure (a locked or full disk, a plugin that failed)\n"
    << ".TP\n2\nbad usage or bad input (a config, a flag, a DB, a plugin library)\n"
    << ".TP\n130, 143\ninterrupted by SIGINT or SIGTERM; what was finished is stored\n"
    << ".SH ENVIRONMENT\n"
    << ".TP\n.B LADDER_PLUGIN_PATH\nfolders to search for plugins, colon-separated, after "
       "\\fB\\-\\-plugin\\-path\\fR\n"
    << ".TP\n.B LADDER_DB_TIMEOUT_MS\nhow long a writer waits for a results DB locked by "
       "another process (default 5000)\n"
    << ".SH SEE ALSO\n"
    << "The project's docs: README.md, docs/user-guide.md, docs/results-db.md, "
       "docs/plugin-authoring.md. Shell completion: \\fB"
    << Roff(m.name) << " completion bash\\fR (or zsh, fish).\n";
  return s.str();
}

}  // namespace

std::string CompletionScript(const CLI::App& app, const std::string& shell) {
  const Model m = Describe(app);
  if (shell == "bash") return Bash(m);
  if (shell == "zsh") return Zsh(m);
  if (shell == "fish") return Fish(m);
  throw InputError("completion: no completion for the shell '" + shell +
                   "'; give bash, zsh or fish");
}

std::string ManPage(const CLI::App& app, const std::string& version) {
  return Man(Describe(app), version);
}

}  // namespace ladder
