#include "dynamics_client/import/neptune_text.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "dynamics_client/import/import_report.h"

namespace bathyray {
namespace {

struct Token {
  enum Kind { kOpen, kClose, kWord, kEnd } kind = kEnd;
  int line = 0;
  std::string text;
};

std::vector<Token> Lex(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '<') {
      tokens.push_back({Token::kOpen, line, "<"});
      ++i;
    } else if (c == '>') {
      tokens.push_back({Token::kClose, line, ">"});
      ++i;
    } else {
      const size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
             text[i] != '<' && text[i] != '>') {
        ++i;
      }
      tokens.push_back({Token::kWord, line, text.substr(start, i - start)});
    }
  }
  tokens.push_back({Token::kEnd, line, ""});
  return tokens;
}

bool IsNumber(const std::string& word) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0' && std::isfinite(v);
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& file) : t_(std::move(tokens)), file_(file) {}

  std::vector<NeptuneEntry> Statements(bool in_block, int block_line) {
    std::vector<NeptuneEntry> out;
    for (;;) {
      const Token& tok = t_[pos_];
      if (tok.kind == Token::kEnd) {
        if (in_block) {
          Fail(block_line, "the block opened here is not closed: missing '>' before the end "
                           "of the file");
        }
        return out;
      }
      if (tok.kind == Token::kClose) {
        if (!in_block) Fail(tok.line, "stray '>' with no '<' open");
        return out;
      }
      if (tok.kind == Token::kOpen) {
        if (!in_block) Fail(tok.line, "a value '<...>' where a key is expected");
        NeptuneEntry anonymous;
        anonymous.line = tok.line;
        anonymous.values.push_back(Value());
        out.push_back(std::move(anonymous));
        continue;
      }
      out.push_back(Entry());
    }
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    ThrowImportError(file_, line, message);
  }

  // After a '<' at pos_: a block opens when the '<' ends its line (sensor <NAME><,
  // world<); a value group has its content on the line it opens.
  bool OpensBlock() const {
    const Token& next = t_[pos_ + 1];
    return next.kind != Token::kEnd && next.line > t_[pos_].line;
  }

  NeptuneValue Value() {
    const Token& open = t_[pos_++];
    NeptuneValue value;
    value.line = open.line;
    for (;;) {
      const Token& tok = t_[pos_];
      if (tok.kind == Token::kWord && tok.line == open.line) {
        value.words.push_back(tok.text);
        ++pos_;
        continue;
      }
      if (tok.kind == Token::kClose && tok.line == open.line) {
        ++pos_;
        return value;
      }
      Fail(open.line, "missing '>': the value opened here is not closed on its line");
    }
  }

  NeptuneEntry Entry() {
    NeptuneEntry e;
    e.key = t_[pos_].text;
    e.line = t_[pos_].line;
    ++pos_;
    while (t_[pos_].kind == Token::kOpen) {
      if (OpensBlock()) {
        const int line = t_[pos_].line;
        ++pos_;
        e.has_block = true;
        e.block = Statements(true, line);
        e.block_end_line = t_[pos_].line;
        ++pos_;  // the block's '>'
        return e;
      }
      e.values.push_back(Value());
    }
    // Continuation rows of a matrix: numbers after the last value, up to a lone '>'.
    if (!e.values.empty() && t_[pos_].kind == Token::kWord && IsNumber(t_[pos_].text)) {
      const int first_line = t_[pos_].line;
      while (t_[pos_].kind == Token::kWord && IsNumber(t_[pos_].text)) {
        e.values.back().words.push_back(t_[pos_].text);
        ++pos_;
      }
      if (t_[pos_].kind != Token::kClose) {
        Fail(first_line, Quoted(e.key) + ": rows continuing the value from line " +
                             std::to_string(e.values.back().line) +
                             " must end with '>' (missing '>' or a bad number on line " +
                             std::to_string(t_[pos_].line) + ")");
      }
      ++pos_;
    }
    if (e.values.empty()) Fail(e.line, Quoted(e.key) + " has no value: missing '<...>'");
    return e;
  }

  std::vector<Token> t_;
  std::string file_;
  size_t pos_ = 0;
};

}  // namespace

std::vector<NeptuneEntry> ParseNeptuneText(const std::string& text, const std::string& file) {
  Parser parser(Lex(text), file);
  return parser.Statements(false, 0);
}

std::vector<double> NeptuneNumbers(const NeptuneEntry& entry, size_t count,
                                   const std::string& file) {
  std::vector<std::string> words;
  for (const NeptuneValue& v : entry.values) words.insert(words.end(), v.words.begin(), v.words.end());
  if (words.size() != count) {
    ThrowImportError(file, entry.line, entry.key, ": needs ", count, " number",
                     count == 1 ? "" : "s", ", got ", words.size());
  }
  std::vector<double> out;
  out.reserve(count);
  for (const std::string& w : words) {
    if (!IsNumber(w)) {
      ThrowImportError(file, entry.line, entry.key, ": ", Quoted(w), " is not a number");
    }
    out.push_back(std::strtod(w.c_str(), nullptr));
  }
  return out;
}

double NeptuneNumber(const NeptuneEntry& entry, const std::string& file) {
  return NeptuneNumbers(entry, 1, file)[0];
}

std::string NeptuneWord(const NeptuneEntry& entry, const std::string& file) {
  if (entry.values.empty() || entry.values[0].words.size() != 1) {
    ThrowImportError(file, entry.line, entry.key.empty() ? "value" : entry.key,
                     ": needs one word in '<...>'");
  }
  return entry.values[0].words[0];
}

void CheckNeptuneKey(const NeptuneEntry& entry, const std::vector<std::string>& known,
                     const std::string& context, const std::string& file) {
  for (const std::string& k : known) {
    if (entry.key == k) return;
  }
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  ThrowImportError(file, entry.line, "unknown key '", entry.key, "' in ", context,
                   " (known: ", list, ")");
}

}  // namespace bathyray
