#include "solver/scene/toml_unreadable_character.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

namespace grt {
namespace {

/// "U+00B5" for the UTF-8 sequence at text[at], or "byte 0xC3" if there is none.
std::string code_point_at(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t k) { return k < text.size() ? unsigned(static_cast<unsigned char>(text[k])) : 0u; };
  const unsigned lead = byte(at);
  const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : 2;
  unsigned code = lead & (0x7Fu >> length);
  bool valid = lead >= 0xC2 && lead <= 0xF4;
  for (std::size_t k = 1; k < length; ++k) {
    valid = valid && (byte(at + k) & 0xC0u) == 0x80u;
    code = (code << 6) | (byte(at + k) & 0x3Fu);
  }
  char out[16];
  std::snprintf(out, sizeof out, valid ? "U+%04X" : "byte 0x%02X", valid ? code : lead);
  return out;
}

/// A scan of a TOML text as toml++ reads it, character by character: in the structure (keys,
/// values, headers, arrays, inline tables), a comment, or one of the four kinds of strings.
class Scan {
 public:
  explicit Scan(std::string_view text) : text_(text), i_(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0) {}

  std::optional<UnreadableCharacter> run() {
    while (i_ < text_.size()) {
      const Next next = step();
      if (next == Next::stop) return found_;
      if (next == Next::advance) advance(1);
    }
    return std::nullopt;
  }

 private:
  enum class In { structure, comment, basic_string, literal_string, multi_line_basic, multi_line_literal };
  enum class Frame { top, header, array, inline_table };  // what the structure is in
  /// After a step: on to the next character, stay at i_ (the step moved or changed state), or
  /// stop at an unreadable character.
  enum class Next { advance, stay, stop };

  Next step() {
    switch (in_) {
      case In::structure:
        return in_structure();
      case In::comment:
        return in_comment();
      case In::basic_string:
      case In::literal_string:
        return in_string();
      case In::multi_line_basic:
      case In::multi_line_literal:
        return in_multi_line_string();
    }
    return Next::advance;
  }

  Next in_structure() {
    const char c = text_[i_];
    if (!ascii_at(i_)) return refuse("outside a string or a comment, where TOML allows none");
    if (in_token_ && !ends_token(c)) return Next::advance;  // quotes included
    in_token_ = false;
    if (c == '#') {
      in_ = In::comment;
    } else if (c == '"' || c == '\'') {
      return open_string(c);
    } else if (c == '\n') {
      if (frames_.back() == Frame::header) frames_.pop_back();
      if (frames_.back() == Frame::top) key_ = true;
    } else if (c == '=' && key_ && frames_.back() != Frame::header) {
      key_ = false;
    } else if (c == '[' && (!key_ || frames_.back() != Frame::array)) {
      if (key_ && frames_.back() == Frame::top) frames_.push_back(Frame::header);  // [table] or [[array of tables]]
      if (!key_) frames_.push_back(Frame::array);
    } else if (c == '{' && !key_) {
      frames_.push_back(Frame::inline_table), key_ = true;
    } else if ((c == ']' && frames_.back() == Frame::array) || (c == '}' && frames_.back() == Frame::inline_table)) {
      frames_.pop_back(), key_ = false, in_token_ = true;  // the array or table, a value
    } else if (c == ',' && frames_.back() == Frame::inline_table) {
      key_ = true;
    } else if (std::string_view(" \t\r.,]").find(c) == std::string_view::npos) {
      in_token_ = true;
    }
    return Next::advance;
  }

  Next open_string(char quote) {
    const bool multi_line = quotes(quote) >= 3;
    in_ = quote == '"' ? (multi_line ? In::multi_line_basic : In::basic_string)
                       : (multi_line ? In::multi_line_literal : In::literal_string);
    in_token_ = true;  // the string, once closed
    advance(multi_line ? 3 : 1);
    return Next::stay;
  }

  Next in_comment() {
    if (text_[i_] != '\n') return Next::advance;
    in_ = In::structure;  // the line break, there
    return Next::stay;
  }

  Next in_string() {
    const char c = text_[i_];
    if (c == '\n') {  // an unclosed string, which toml++ refuses here
      in_ = In::structure;
      return Next::stay;
    }
    if (c == (in_ == In::basic_string ? '"' : '\'')) in_ = In::structure;
    if (c == '\\' && in_ == In::basic_string) advance(1);  // the escaped character is part of the string
    return Next::advance;
  }

  Next in_multi_line_string() {
    const char quote = in_ == In::multi_line_basic ? '"' : '\'';
    if (text_[i_] == quote && quotes(quote) >= 3) {
      advance(std::min<std::size_t>(quotes(quote), 5));
      in_ = In::structure;
      return Next::stay;
    }
    if (text_[i_] != '\\' || in_ == In::multi_line_literal) return Next::advance;
    return after_backslash();
  }

  /// The character after a backslash in a multi-line basic string, and after a line-ending
  /// backslash the first that is no whitespace: toml++ tests both for being whitespace.
  Next after_backslash() {
    advance(1);
    if (!ascii_at(i_)) return refuse("right after a backslash in a multi-line string, which toml++ 3.3 cannot read");
    if (i_ < text_.size() && !whitespace_at(i_)) return Next::advance;  // an escape: \" or \n, say
    while (i_ < text_.size() && whitespace_at(i_)) advance(1);
    if (!ascii_at(i_))
      return refuse("first after a line-ending backslash in a multi-line string, which toml++ 3.3 cannot read");
    return Next::stay;
  }

  /// toml++'s value terminators; a bare key's end.
  bool ends_token(char c) const {
    if (key_) return !(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
    return std::string_view(" \t\r\n]},#").find(c) != std::string_view::npos;
  }
  bool ascii_at(std::size_t k) const {
    return k >= text_.size() || (static_cast<unsigned char>(text_[k]) & 0x80u) == 0;
  }
  bool whitespace_at(std::size_t k) const {
    return std::string_view(" \t\r\n").find(text_[k]) != std::string_view::npos;
  }
  /// The run of `quote` at i_, of which a closing delimiter takes up to 5.
  std::size_t quotes(char quote) const {
    std::size_t run = 0;
    while (i_ + run < text_.size() && text_[i_ + run] == quote) ++run;
    return run;
  }

  void advance(std::size_t bytes) {
    for (const std::size_t end = std::min(i_ + bytes, text_.size()); i_ < end; ++i_) {
      if (text_[i_] == '\n')
        line_ += 1, column_ = 0;
      else if ((static_cast<unsigned char>(text_[i_]) & 0xC0u) != 0x80u)
        column_ += 1;
    }
  }

  Next refuse(const std::string& where) {
    found_ = UnreadableCharacter{line_, column_ + 1,
                                 "a character outside ASCII (" + code_point_at(text_, i_) + ") " + where};
    return Next::stop;
  }

  std::string_view text_;
  std::size_t i_;                      // the byte scanned; a byte order mark, which toml++ skips, is skipped
  std::size_t line_ = 1, column_ = 0;  // column_: the characters of the line before i_
  In in_ = In::structure;
  std::vector<Frame> frames_{Frame::top};
  bool key_ = true;        // a key comes next, or is being read (else a value)
  bool in_token_ = false;  // a key, a value or a string is being read, or has just ended
  UnreadableCharacter found_;
};

}  // namespace

std::optional<UnreadableCharacter> character_toml_cannot_read(std::string_view text) {
  return Scan(text).run();
}

}  // namespace grt
