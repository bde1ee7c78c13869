#include "record_filter.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>
#include <utility>
#include <variant>

#include "error.h"
#include "text.h"

// Grammar (whitespace is free between tokens; at most 4096 characters, and at most 64 levels of
// nested '(' and '!'):
//   filter     := or
//   or         := and ( "||" and )*
//   and        := unary ( "&&" unary )*
//   unary      := "!" unary | "(" or ")" | comparison
//   comparison := key op value | key "in" list | key "not" "in" list
//   list       := "[" value ( "," value )* "]"
//   op         := "==" | "!=" | "<" | "<=" | ">" | ">="
//   key        := identifier ( "." identifier )+
//   value      := number | string | "true" | "false"
// A number is [+-]digits[.digits][(e|E)[+-]digits] and must be finite; a string is in double
// quotes, with \" and \\ as its only escapes. "none" and "all" are special only as the whole text.
//
// Semantics of a filter, evaluated against a run's resolved config:
//  - A key is a dotted path (instance.L, controller.s) walked through the JSON objects.
//  - A comparison whose key is absent from the config (or leads through a non-object) is false,
//    whatever its operator: `instance.L != 200` and `instance.L not in [200]` are false too when
//    there is no instance.L. Consequently `!(instance.L == 200)` is true when it is absent.
//  - A comparison whose value has another type than the literal (a number key against a string
//    literal, a bool key against a number, an object against anything) is false as well.
//  - Numbers (JSON integers and floats; a bool is not a number) compare as doubles, with equality
//    up to a tolerance |a - b| <= 1e-9 * max(1, |a|, |b|), so that swept values computed as
//    from + i * step match the decimals a user writes. The ordering operators use the same
//    tolerant equality, so that exactly one of a < b, a == b, a > b holds: a <= b is
//    "a < b or a == b", and a < b is "a below b and not a == b".
//  - Strings compare exactly, with ==, !=, in and not in only: an ordering operator with a string
//    or bool literal is refused when the filter is parsed.
//  - `k in [v1, ..., vn]` is true when k equals one of the values. `k not in [...]` is true when
//    k is present, the list holds at least one value of k's type, and k equals none of them.

namespace ladder {

struct RecordFilter::Node {
  enum class Kind { kOr, kAnd, kNot, kCompare };
  enum class Op { kEq, kNe, kLt, kLe, kGt, kGe, kIn, kNotIn };
  using Literal = std::variant<double, std::string, bool>;

  Kind kind = Kind::kCompare;
  std::vector<std::shared_ptr<const Node>> children;  // kOr, kAnd: two or more; kNot: one
  std::string key;                                    // kCompare: "instance.L"
  std::vector<std::string> path;                      // kCompare: {"instance", "L"}
  Op op = Op::kEq;                                    // kCompare
  std::vector<Literal> values;                        // kCompare: one, or the list of in / not in
};

namespace {

using Node = RecordFilter::Node;
using NodePtr = std::shared_ptr<const Node>;

constexpr size_t kMaxLength = 4096;
constexpr int kMaxDepth = 64;
constexpr const char* kKeyHint = "keys are dotted config keys such as instance.L or controller.s";

enum class TokenKind {
  kEnd,
  kKey,        // instance.L
  kWord,       // an identifier without a dot: in, not, true, false, or a mistake
  kNumber,     // 2.5
  kString,     // "alg1"
  kCompare,    // == != < <= > >=
  kNot,        // !
  kAnd,        // &&
  kOr,         // ||
  kOpen,       // (
  kClose,      // )
  kOpenList,   // [
  kCloseList,  // ]
  kComma,
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  size_t begin = 0;  // offset into the text
  size_t end = 0;
  std::string text;  // the source slice, or for kString the unescaped contents
  double number = 0.0;
};

bool IsIdentStart(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}
bool IsIdentChar(char c) {
  return IsIdentStart(c) || IsDigit(c);
}
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

bool ApproxEqual(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

// A recursive-descent parser of one filter text: reads its tokens one at a time and builds its
// tree, or throws an InputError naming the column of the first problem.
class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  NodePtr ParseFilter() {
    Advance();
    NodePtr root = ParseOr(0);
    if (token_.kind == TokenKind::kClose) {
      Fail(token_.begin, "found an unmatched ')'", "remove it or add the '(' it closes");
    }
    if (token_.kind != TokenKind::kEnd) {
      Fail(token_.begin, "found " + Describe(token_) + " after a complete comparison",
           "expected '&&', '||' or the end of the filter");
    }
    return root;
  }

  [[noreturn]] void Fail(size_t offset, const std::string& problem, const std::string& advice) {
    throw InputError("[run] record: " + problem + " at column " + std::to_string(Column(offset)) +
                     " of \"" + Shown() + "\"; " + advice);
  }

 private:
  // 1-based column of a byte offset, counting UTF-8 characters.
  size_t Column(size_t offset) const {
    size_t column = 1;
    for (size_t i = 0; i < offset && i < text_.size(); ++i) {
      if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
    }
    return column;
  }

  // The text as quoted in messages: control characters (a newline, a tab) become spaces, so that
  // the message stays on one line and the column still points at the right character.
  std::string Shown() const {
    std::string shown = text_.size() > kMaxLength ? text_.substr(0, 60) + "..." : text_;
    for (char& c : shown) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    }
    return shown;
  }

  std::string Slice(const Token& t) const { return text_.substr(t.begin, t.end - t.begin); }

  std::string Describe(const Token& t) const {
    switch (t.kind) {
      case TokenKind::kEnd:
        return "the end of the text";
      case TokenKind::kString:
        return "the string " + Slice(t);
      case TokenKind::kNumber:
        return "the number " + Slice(t);
      case TokenKind::kKey:
        return "the key '" + Slice(t) + "'";
      default:
        return "'" + Slice(t) + "'";
    }
  }

  bool IsWord(const char* word) const {
    return token_.kind == TokenKind::kWord && token_.text == word;
  }

  // Reads the token at pos_ into token_.
  void Advance() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) ++pos_;
    Token t;
    t.begin = pos_;
    if (pos_ >= text_.size()) {
      t.kind = TokenKind::kEnd;
      t.begin = t.end = text_.size();
      token_ = std::move(t);
      return;
    }
    const char c = text_[pos_];
    const char next = pos_ + 1 < text_.size() ? text_[pos_ + 1] : '\0';
    if (IsIdentStart(c)) {
      LexKey(t);
    } else if (IsDigit(c) || ((c == '-' || c == '+') && (IsDigit(next) || next == '.'))) {
      LexNumber(t);
    } else if ((c == '-' || c == '+') && IsIdentStart(next)) {
      size_t end = pos_ + 1;
      while (end < text_.size() && IsIdentChar(text_[end])) ++end;
      const std::string word = text_.substr(pos_ + 1, end - pos_ - 1);
      if (word == "inf" || word == "nan") {
        Fail(pos_, "found the non-finite number '" + text_.substr(pos_, end - pos_) + "'",
             "numbers must be finite, e.g. instance.L < 1e6");
      }
      Fail(pos_, "found an unexpected '" + std::string(1, c) + "'",
           "a number is written e.g. -1, 2.5 or 1e-3");
    } else if (c == '"') {
      LexString(t);
    } else {
      LexPunctuation(t, c, next);
    }
    t.end = pos_;
    if (t.kind != TokenKind::kString) t.text = text_.substr(t.begin, t.end - t.begin);
    token_ = std::move(t);
  }

  void LexKey(Token& t) {
    t.kind = TokenKind::kWord;
    while (true) {
      while (pos_ < text_.size() && IsIdentChar(text_[pos_])) ++pos_;
      if (pos_ >= text_.size() || text_[pos_] != '.') break;
      ++pos_;
      t.kind = TokenKind::kKey;
      if (pos_ >= text_.size() || !IsIdentStart(text_[pos_])) {
        Fail(pos_,
             "the key '" + text_.substr(t.begin, pos_ - t.begin) + "' needs a name after its '.'",
             std::string(kKeyHint) + ", each part a name like L or alpha_deg");
      }
    }
  }

  void LexNumber(Token& t) {
    t.kind = TokenKind::kNumber;
    size_t p = pos_;
    if (text_[p] == '-' || text_[p] == '+') ++p;
    const size_t digits = p;
    while (p < text_.size() && IsDigit(text_[p])) ++p;
    bool ok = p > digits;
    if (p < text_.size() && text_[p] == '.') {
      ++p;
      const size_t fraction = p;
      while (p < text_.size() && IsDigit(text_[p])) ++p;
      ok = ok && p > fraction;
    }
    if (p < text_.size() && (text_[p] == 'e' || text_[p] == 'E')) {
      ++p;
      if (p < text_.size() && (text_[p] == '-' || text_[p] == '+')) ++p;
      const size_t exponent = p;
      while (p < text_.size() && IsDigit(text_[p])) ++p;
      ok = ok && p > exponent;
    }
    // Glued letters, digits or dots ("1abc", "1.2.3") make the whole run one malformed number.
    while (p < text_.size() && (IsIdentChar(text_[p]) || text_[p] == '.')) {
      ++p;
      ok = false;
    }
    const std::string written = text_.substr(pos_, p - pos_);
    if (!ok) {
      Fail(pos_, "found the malformed number '" + written + "'",
           "a number is written e.g. -1, 2.5 or 1e-3");
    }
    const char* first = written.data() + (written[0] == '+' ? 1 : 0);
    const auto result = std::from_chars(first, written.data() + written.size(), t.number);
    if (result.ec != std::errc() || !std::isfinite(t.number)) {
      Fail(pos_, "the number '" + written + "' is out of the range of a double",
           "numbers must be finite, e.g. instance.L < 1e6");
    }
    pos_ = p;
  }

  void LexString(Token& t) {
    t.kind = TokenKind::kString;
    size_t p = pos_ + 1;
    while (true) {
      if (p >= text_.size()) {
        Fail(t.begin, "found a string with no closing '\"'",
             "write strings in double quotes, e.g. world.plugin == \"ideal_spring\"");
      }
      const char c = text_[p];
      if (c == '"') break;
      if (c == '\\') {
        const char e = p + 1 < text_.size() ? text_[p + 1] : '\0';
        if (e != '"' && e != '\\') {
          Fail(p,
               "found the unknown escape '\\" + (e == '\0' ? std::string() : std::string(1, e)) +
                   "' in a string",
               "only \\\" and \\\\ may be escaped");
        }
        t.text += e;
        p += 2;
      } else {
        t.text += c;
        ++p;
      }
    }
    pos_ = p + 1;
  }

  void LexPunctuation(Token& t, char c, char next) {
    size_t length = 1;
    switch (c) {
      case '=':
        if (next != '=') {
          Fail(pos_, "found a single '='", "compare with '==', e.g. instance.L == 200");
        }
        t.kind = TokenKind::kCompare;
        length = 2;
        break;
      case '!':
        t.kind = next == '=' ? TokenKind::kCompare : TokenKind::kNot;
        length = next == '=' ? 2 : 1;
        break;
      case '<':
      case '>':
        t.kind = TokenKind::kCompare;
        length = next == '=' ? 2 : 1;
        break;
      case '&':
        if (next != '&') Fail(pos_, "found a single '&'", "write '&&' for \"and\"");
        t.kind = TokenKind::kAnd;
        length = 2;
        break;
      case '|':
        if (next != '|') Fail(pos_, "found a single '|'", "write '||' for \"or\"");
        t.kind = TokenKind::kOr;
        length = 2;
        break;
      case '(':
        t.kind = TokenKind::kOpen;
        break;
      case ')':
        t.kind = TokenKind::kClose;
        break;
      case '[':
        t.kind = TokenKind::kOpenList;
        break;
      case ']':
        t.kind = TokenKind::kCloseList;
        break;
      case ',':
        t.kind = TokenKind::kComma;
        break;
      default: {
        // Show a whole UTF-8 character, or the byte's code if it is not printable.
        std::string shown;
        const auto byte = static_cast<unsigned char>(c);
        if (byte >= 0x80) {
          size_t end = pos_ + 1;
          while (end < text_.size() && (static_cast<unsigned char>(text_[end]) & 0xC0) == 0x80) {
            ++end;
          }
          shown = "'" + text_.substr(pos_, end - pos_) + "'";
        } else if (byte < 0x20 || byte == 0x7f) {
          static const char* kHex = "0123456789abcdef";
          shown = std::string("the control character 0x") + kHex[byte >> 4] + kHex[byte & 0xf];
        } else {
          shown = "'" + std::string(1, c) + "'";
        }
        Fail(pos_, "found the unexpected character " + shown,
             "a filter is made of dotted keys, the operators == != < <= > >= in and not in, "
             "values, && || ! and parentheses");
      }
    }
    pos_ += length;
  }

  void Enter(int depth, const Token& at) {
    if (depth > kMaxDepth) {
      Fail(at.begin,
           "the filter nests deeper than " + std::to_string(kMaxDepth) + " levels of '(' and '!'",
           "simplify it");
    }
  }

  NodePtr ParseOr(int depth) {
    std::vector<NodePtr> terms{ParseAnd(depth)};
    while (token_.kind == TokenKind::kOr) {
      Advance();
      terms.push_back(ParseAnd(depth));
    }
    return Combine(Node::Kind::kOr, std::move(terms));
  }

  NodePtr ParseAnd(int depth) {
    std::vector<NodePtr> terms{ParseUnary(depth)};
    while (token_.kind == TokenKind::kAnd) {
      Advance();
      terms.push_back(ParseUnary(depth));
    }
    return Combine(Node::Kind::kAnd, std::move(terms));
  }

  static NodePtr Combine(Node::Kind kind, std::vector<NodePtr> terms) {
    if (terms.size() == 1) return std::move(terms[0]);
    auto node = std::make_shared<Node>();
    node->kind = kind;
    node->children = std::move(terms);
    return node;
  }

  NodePtr ParseUnary(int depth) {
    if (token_.kind == TokenKind::kNot) {
      Enter(depth + 1, token_);
      Advance();
      auto node = std::make_shared<Node>();
      node->kind = Node::Kind::kNot;
      node->children.push_back(ParseUnary(depth + 1));
      return node;
    }
    if (token_.kind == TokenKind::kOpen) {
      const Token open = token_;
      Enter(depth + 1, open);
      Advance();
      NodePtr inner = ParseOr(depth + 1);
      if (token_.kind != TokenKind::kClose) {
        Fail(token_.begin,
             "expected ')' to close the '(' at column " + std::to_string(Column(open.begin)) +
                 " but found " + Describe(token_),
             "add the missing ')'");
      }
      Advance();
      return inner;
    }
    return ParseComparison();
  }

  NodePtr ParseComparison() {
    if (token_.kind != TokenKind::kKey) {
      if (token_.kind == TokenKind::kWord && (IsWord("none") || IsWord("all"))) {
        Fail(token_.begin, "found '" + token_.text + "' inside a filter",
             "none and all can only be the whole setting; a filter is made of comparisons "
             "such as instance.L == 200");
      }
      if (token_.kind == TokenKind::kWord) {
        Fail(token_.begin, "expected a dotted key but found '" + token_.text + "'",
             std::string(kKeyHint));
      }
      Fail(token_.begin, "expected a comparison but found " + Describe(token_),
           "a comparison is written key op value, e.g. instance.L == 200");
    }
    auto node = std::make_shared<Node>();
    node->key = token_.text;
    node->path = Split(node->key, '.');
    Advance();
    std::string op_text = token_.text;
    if (token_.kind == TokenKind::kCompare) {
      static const std::pair<const char*, Node::Op> kOps[] = {
          {"==", Node::Op::kEq}, {"!=", Node::Op::kNe}, {"<", Node::Op::kLt},
          {"<=", Node::Op::kLe}, {">", Node::Op::kGt},  {">=", Node::Op::kGe}};
      for (const auto& [text, op] : kOps) {
        if (op_text == text) node->op = op;
      }
      Advance();
      const Token at = token_;
      node->values.push_back(ParseValue(*node, op_text, op_text, false));
      if (node->op != Node::Op::kEq && node->op != Node::Op::kNe &&
          !std::holds_alternative<double>(node->values[0])) {
        const bool is_bool = std::holds_alternative<bool>(node->values[0]);
        Fail(at.begin, "'" + op_text + "' needs a number but found " + Describe(at),
             is_bool ? "booleans only compare with == and !=, e.g. "
                       "world.normalize_by_length == true"
                     : "strings only compare with ==, !=, in and not in, e.g. "
                       "world.plugin == \"ideal_spring\"");
      }
      return node;
    }
    if (IsWord("not")) {
      Advance();
      if (!IsWord("in")) {
        Fail(token_.begin, "expected 'in' after 'not' but found " + Describe(token_),
             "write e.g. " + node->key + " not in [1, 2]");
      }
      node->op = Node::Op::kNotIn;
      op_text = "not in";
    } else if (IsWord("in")) {
      node->op = Node::Op::kIn;
    } else {
      Fail(token_.begin,
           "expected an operator after the key '" + node->key + "' but found " + Describe(token_),
           "use one of == != < <= > >= in, not in, e.g. " + node->key + " == 200");
    }
    Advance();
    if (token_.kind != TokenKind::kOpenList) {
      Fail(token_.begin, "expected '[' after '" + op_text + "' but found " + Describe(token_),
           "write e.g. " + node->key + " " + op_text + " [100, 200]");
    }
    Advance();
    if (token_.kind == TokenKind::kCloseList) {
      Fail(token_.begin, "the list after '" + op_text + "' is empty",
           "give at least one value, e.g. " + node->key + " " + op_text + " [100, 200]");
    }
    std::string after = op_text + " [";
    while (true) {
      node->values.push_back(ParseValue(*node, after, op_text, true));
      if (token_.kind == TokenKind::kCloseList) break;
      if (token_.kind != TokenKind::kComma) {
        Fail(
            token_.begin,
            "expected ',' or ']' in the list after '" + op_text + "' but found " + Describe(token_),
            "write e.g. " + node->key + " " + op_text + " [100, 200]");
      }
      Advance();
      after = ",";
    }
    Advance();
    return node;
  }

  // Reads a value, the current token, of `node`'s comparison with operator `op_text` (in a list
  // if `in_list`); `after` is the text just before it, for messages.
  Node::Literal ParseValue(const Node& node, const std::string& after, const std::string& op_text,
                           bool in_list) {
    const Token t = token_;
    const std::string example = "write e.g. " + node.key + " " + op_text +
                                (in_list ? " [200, 400]" : " 200") +
                                "; a value is a number, a \"string\", true or false";
    switch (t.kind) {
      case TokenKind::kNumber:
        Advance();
        return t.number;
      case TokenKind::kString:
        Advance();
        return t.text;
      case TokenKind::kWord:
        if (t.text == "true" || t.text == "false") {
          Advance();
          return t.text == "true";
        }
        if (t.text == "inf" || t.text == "nan") {
          Fail(t.begin, "found the non-finite number '" + t.text + "'",
               "numbers must be finite, e.g. instance.L < 1e6");
        }
        Fail(t.begin, "expected a value after '" + after + "' but found '" + t.text + "'",
             "strings are written in double quotes, e.g. " + node.key + " " + op_text +
                 (in_list ? " [\"" + t.text + "\"]" : " \"" + t.text + "\""));
      case TokenKind::kKey:
        Fail(t.begin, "expected a value after '" + after + "' but found " + Describe(t),
             "a comparison has a key on its left and a value on its right; comparing two keys "
             "is not supported");
      default:
        Fail(t.begin, "expected a value after '" + after + "' but found " + Describe(t), example);
    }
  }

  const std::string& text_;
  size_t pos_ = 0;
  Token token_;
};

// The resolved config a filter reads, table by table.
using Tables = std::function<const nlohmann::ordered_json*(std::string_view)>;

// The value at `path` (at least two names: a table and a key in it), or null.
const nlohmann::ordered_json* Lookup(const Tables& tables, const std::vector<std::string>& path) {
  if (path.empty()) return nullptr;
  const nlohmann::ordered_json* node = tables(path.front());
  for (size_t i = 1; i < path.size() && node != nullptr; ++i) {
    if (!node->is_object()) return nullptr;
    const auto it = node->find(path[i]);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

// 1 if `value` has the type of `literal` and equals it, 0 if it has its type but differs, -1 if
// the types differ (so that callers can tell a type mismatch from an inequality).
int EqualTo(const nlohmann::ordered_json& value, const Node::Literal& literal) {
  if (const double* n = std::get_if<double>(&literal)) {
    if (!value.is_number()) return -1;
    return ApproxEqual(value.get<double>(), *n) ? 1 : 0;
  }
  if (const std::string* s = std::get_if<std::string>(&literal)) {
    if (!value.is_string()) return -1;
    return value.get_ref<const std::string&>() == *s ? 1 : 0;
  }
  if (!value.is_boolean()) return -1;
  return value.get<bool>() == std::get<bool>(literal) ? 1 : 0;
}

bool Compare(const Node& node, const Tables& resolved) {
  const nlohmann::ordered_json* value = Lookup(resolved, node.path);
  if (value == nullptr) return false;  // an absent key makes every comparison false
  switch (node.op) {
    case Node::Op::kEq:
      return EqualTo(*value, node.values[0]) == 1;
    case Node::Op::kNe:
      return EqualTo(*value, node.values[0]) == 0;
    case Node::Op::kIn:
      return std::any_of(node.values.begin(), node.values.end(),
                         [&](const Node::Literal& v) { return EqualTo(*value, v) == 1; });
    case Node::Op::kNotIn: {
      bool comparable = false;
      for (const Node::Literal& v : node.values) {
        const int equal = EqualTo(*value, v);
        if (equal == 1) return false;
        comparable = comparable || equal == 0;
      }
      return comparable;
    }
    default:
      break;
  }
  // Ordering: the parser only lets numbers through.
  if (!value->is_number()) return false;
  const double a = value->get<double>();
  const double b = std::get<double>(node.values[0]);
  const bool equal = ApproxEqual(a, b);
  switch (node.op) {
    case Node::Op::kLt:
      return a < b && !equal;
    case Node::Op::kLe:
      return a < b || equal;
    case Node::Op::kGt:
      return a > b && !equal;
    default:  // kGe
      return a > b || equal;
  }
}

bool Evaluate(const Node& node, const Tables& resolved) {
  switch (node.kind) {
    case Node::Kind::kOr:
      for (const NodePtr& child : node.children) {
        if (Evaluate(*child, resolved)) return true;
      }
      return false;
    case Node::Kind::kAnd:
      for (const NodePtr& child : node.children) {
        if (!Evaluate(*child, resolved)) return false;
      }
      return true;
    case Node::Kind::kNot:
      return !Evaluate(*node.children[0], resolved);
    case Node::Kind::kCompare:
      return Compare(node, resolved);
  }
  return false;
}

void CollectKeys(const Node& node, std::vector<std::string>& keys) {
  if (node.kind == Node::Kind::kCompare) {
    if (std::find(keys.begin(), keys.end(), node.key) == keys.end()) keys.push_back(node.key);
    return;
  }
  for (const NodePtr& child : node.children) CollectKeys(*child, keys);
}

}  // namespace

RecordFilter RecordFilter::Parse(const std::string& text) {
  Parser parser(text);
  if (text.size() > kMaxLength) {
    parser.Fail(kMaxLength, "the filter is " + std::to_string(text.size()) + " characters long",
                "write at most " + std::to_string(kMaxLength) + " characters");
  }
  const std::string_view trimmed = Trim(text);
  RecordFilter filter;
  if (trimmed == "none") return filter;
  if (trimmed == "all") {
    filter.all_ = true;
    return filter;
  }
  if (trimmed.empty()) {
    parser.Fail(0, "the setting is empty", "write none, all or a filter such as instance.L == 200");
  }
  filter.root_ = parser.ParseFilter();
  return filter;
}

bool RecordFilter::Matches(const nlohmann::ordered_json& resolved) const {
  return Matches([&](std::string_view table) -> const nlohmann::ordered_json* {
    if (!resolved.is_object()) return nullptr;
    const auto it = resolved.find(table);
    return it == resolved.end() ? nullptr : &*it;
  });
}

bool RecordFilter::Matches(const Tables& tables) const {
  if (all_) return true;
  if (root_ == nullptr) return false;
  return Evaluate(*root_, tables);
}

bool RecordFilter::records_nothing() const {
  return !all_ && root_ == nullptr;
}

std::vector<std::string> RecordFilter::Keys() const {
  std::vector<std::string> keys;
  if (root_ != nullptr) CollectKeys(*root_, keys);
  return keys;
}

}  // namespace ladder
