#include "text_limits.hpp"

#include <cctype>
#include <vector>

namespace vipro::scene::detail {

namespace {

bool bare_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }
bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

std::size_t characters(std::string_view s) {
  std::size_t n = 0;
  for (char c : s) n += continuation(c) ? 0 : 1;
  return n;
}

// A lexer just deep enough to see keys, dots and brackets: it skips comments and strings (where
// dots and brackets mean nothing), and counts the dots of each run of key parts. A run is broken by
// anything that cannot be inside a dotted key ('=', ',', a bracket, a line break), so the one dot
// of a float value (x = 1.5) never adds to a key's parts.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  std::optional<TextProblem> scan() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        end_run();
        line_has_content_ = false;
        advance();
      } else if (c == ' ' || c == '\t' || c == '\r') {
        advance();
      } else if (c == '#') {
        while (at_ < text_.size() && text_[at_] != '\n') advance();
      } else if (auto problem = token(c)) {
        return problem;
      } else if (stop_) {
        return std::nullopt;  // an unterminated string: the parser says where
      }
    }
    return std::nullopt;
  }

 private:
  std::optional<TextProblem> token(char c) {
    const bool first_on_line = !line_has_content_;
    line_has_content_ = true;
    if (c == '"' || c == '\'') return key_part(read_string(c), true);
    if (bare_char(c)) {
      const Mark start = mark();
      while (at_ < text_.size() && bare_char(text_[at_])) advance();
      return key_part({start, text_.substr(start.at, at_ - start.at)}, false);
    }
    if (c == '.') {
      if (++dots_ + 1 > max_key_parts)
        return problem(run_start_, "a dotted key or table name of more than " + std::to_string(max_key_parts) +
                                       " parts (a.b.c has 3)");
      advance();
      return std::nullopt;
    }
    end_run();
    if (c == '[' || c == '{') {
      if (c == '[' && depth_ == 0 && first_on_line) header_ = true;
      if (++depth_ > max_nesting + (header_ ? 2 : 0))
        return problem(mark(), "arrays or inline tables nested more than " + std::to_string(max_nesting) + " deep");
      open_.push_back({mark(), 1});
    } else if ((c == ']' || c == '}') && depth_ > 0) {
      if (--depth_ == 0) header_ = false;
      if (!open_.empty()) open_.pop_back();
    } else if (c == ',' && !open_.empty()) {
      if (++open_.back().elements > max_array_elements)
        return problem(open_.back().start, "an array or inline table of more than " + std::to_string(max_array_elements) +
                                               " elements (the bound a scene's list may have)");
      if (++elements_ > max_text_elements)
        return problem(open_.front().start, "more than " + std::to_string(max_text_elements) +
                                   " array elements in the scene's arrays together");
    }
    advance();
    return std::nullopt;
  }

  struct Mark {
    std::size_t at = 0;
    std::int64_t line = 1, column = 1;
  };
  struct Part {
    Mark start;
    std::string_view text;  // the characters of the part (a string's, without its quotes)
  };

  // a bare word or a string: a key part when a '=' or '.' follows it (or ']' in a table header)
  std::optional<TextProblem> key_part(const Part& part, bool quoted) {
    if (stop_) return std::nullopt;
    if (dots_ == 0) run_start_ = part.start;
    std::size_t next = at_;
    while (next < text_.size() && (text_[next] == ' ' || text_[next] == '\t')) ++next;
    const char after = next < text_.size() ? text_[next] : '\0';
    bool key = after == '=' || (after == ']' && header_);
    // "3.14": a number's digits before its dot are no key
    if (after == '.')
      for (char ch : part.text) key = key || quoted || !(std::isdigit(static_cast<unsigned char>(ch)) || ch == '_');
    const std::size_t length = characters(part.text);
    if (key && length > max_key_length)
      return problem(part.start, "a key longer than " + std::to_string(max_key_length) + " characters: '" +
                                     shorten(part.text, 40) + "'");
    return std::nullopt;
  }

  // from the opening quote to past the closing one, with ''' and """ strings over several lines
  Part read_string(char quote) {
    const Mark start = mark();
    const bool triple = text_.substr(at_, 3) == std::string(3, quote);
    for (int k = 0; k < (triple ? 3 : 1); ++k) advance();
    const std::size_t begin = at_;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (quote == '"' && c == '\\') {
        advance();
        if (at_ < text_.size()) advance();
        continue;
      }
      if (!triple && c == '\n') break;
      if (c == quote && (!triple || text_.substr(at_, 3) == std::string(3, quote))) {
        const std::size_t end = at_;
        for (int k = 0; k < (triple ? 3 : 1); ++k) advance();
        // a multi-line string may end in one or two quotes of its own before its closing three
        for (int k = 0; triple && k < 2 && at_ < text_.size() && text_[at_] == quote; ++k) advance();
        return {start, text_.substr(begin, end - begin)};
      }
      advance();
    }
    stop_ = true;
    return {start, {}};
  }

  void end_run() { dots_ = 0; }
  Mark mark() const { return {at_, line_, column_}; }
  static TextProblem problem(const Mark& m, std::string message) { return {m.line, m.column, std::move(message)}; }

  void advance() {
    if (text_[at_] == '\n') {
      ++line_;
      column_ = 1;
    } else if (!continuation(text_[at_])) {
      ++column_;
    }
    ++at_;
  }

  std::string_view text_;
  std::size_t at_ = 0;
  std::int64_t line_ = 1, column_ = 1;
  std::size_t dots_ = 0, depth_ = 0;
  struct Open {
    Mark start;                // the opening bracket or brace
    std::size_t elements = 0;  // so far: 1 + the commas seen at this depth
  };
  std::vector<Open> open_;     // the arrays and inline tables open here, innermost last
  std::size_t elements_ = 0;   // the commas of every array, for the text's bound
  Mark run_start_;
  bool header_ = false, line_has_content_ = false, stop_ = false;
};

}  // namespace

std::optional<TextProblem> check_text_limits(std::string_view text) {
  if (text.size() > max_text_bytes)
    return TextProblem{1, 1, "the text is larger than 64 MiB (" + std::to_string(text.size() >> 20) +
                                 " MiB), which no scene is"};
  return Scanner(text).scan();
}

std::string shorten(std::string_view text, std::size_t keep) {
  if (text.size() <= keep) return std::string(text);
  std::size_t cut = keep;
  while (cut > 0 && continuation(text[cut])) --cut;  // not inside a UTF-8 sequence
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(characters(text)) + " characters)";
}

}  // namespace vipro::scene::detail
