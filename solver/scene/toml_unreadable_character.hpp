#pragma once
// The characters of a TOML text that toml++ 3.3 cannot read: its test for non-ASCII whitespace
// is undefined behaviour (unreachable code) for many of them, U+00A1 to U+0499 among them (µ, °,
// ², Greek letters) and two more ranges (found by tests/fuzz, fuzz_scene_toml). It tests every
// character outside strings and comments, where TOML allows no such character, and in a
// multi-line basic string the one right after a backslash and the first after a line-ending
// backslash. So parse_scene refuses such a character before toml++ sees it.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace grt {

/// A character toml++ 3.3 cannot read, where it is (1-based), and why.
struct UnreadableCharacter {
  std::size_t line = 1, column = 1;
  std::string problem;
};

/// The first character of `text` that toml++ 3.3 would test for being whitespace although it is
/// not ASCII, or nothing. A string starts where a key or a value does: a quote within a value
/// (`0'a'`, `1."a"`, `0["a"]`) is read as part of it, to the value's end, as toml++ reads it.
std::optional<UnreadableCharacter> character_toml_cannot_read(std::string_view text);

}  // namespace grt
