// Reading scenes from TOML with toml++: structure, --set overrides, types, then the checks of
// scene.cpp. Every error names where the value came from (toml++ keeps source positions).

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <type_traits>

#include "solver/scene/scene.hpp"
#include "solver/scene/scene_fields.hpp"
#include "solver/scene/toml_unreadable_character.hpp"

namespace grt {

using namespace scene_fields;

namespace {

std::string where(const toml::source_region& source, std::string_view source_name) {
  const std::string path = source.path ? *source.path : std::string(source_name);
  return path + ":" + std::to_string(source.begin.line) + ":" + std::to_string(source.begin.column);
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::vector<std::string_view> sections() {
  std::vector<std::string_view> list;
  for (const auto& key : scene_keys()) {
    const auto section = split_key(key).first;
    if (list.empty() || list.back() != section) list.push_back(section);
  }
  return list;
}

std::vector<std::string_view> names_in(std::string_view section) {
  std::vector<std::string_view> list;
  for (const auto& key : scene_keys())
    if (split_key(key).first == section) list.push_back(split_key(key).second);
  return list;
}

bool is_key(std::string_view key) {
  const auto& keys = scene_keys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// "allowed: a, b, c (did you mean b?)" for a misspelt `name` among `allowed`.
std::string allowed_names(std::string_view name, const std::vector<std::string_view>& allowed) {
  std::string out = "allowed:";
  std::string_view closest;
  std::size_t closest_distance = 3;  // suggest only near misses
  for (const auto candidate : allowed) {
    out += (candidate == allowed.front() ? " " : ", ") + std::string(candidate);
    const std::size_t distance = edit_distance(name, candidate);
    if (distance < closest_distance) closest = candidate, closest_distance = distance;
  }
  if (!closest.empty()) out += " (did you mean " + std::string(closest) + "?)";
  return out;
}

[[noreturn]] void reject_unknown_key(const std::string& at, std::string_view key) {
  const auto [section, name] = split_key(key);
  const auto known = sections();
  if (std::find(known.begin(), known.end(), section) == known.end())
    throw SceneError(at, std::string(key),
                     "unknown table [" + std::string(section) + "]; " + allowed_names(section, known));
  throw SceneError(at, std::string(key),
                   "unknown key; in [" + std::string(section) + "] " + allowed_names(name, names_in(section)));
}

toml::table parse_document(std::string_view text, std::string_view source_name) {
  if (const auto unreadable = character_toml_cannot_read(text))
    throw SceneError(
        std::string(source_name) + ":" + std::to_string(unreadable->line) + ":" + std::to_string(unreadable->column),
        "", "not valid TOML: " + unreadable->problem);
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& error) {
    throw SceneError(where(error.source(), source_name), "", "not valid TOML: " + std::string(error.description()));
  }
}

/// Every top-level entry must be a known section holding a table of known keys; records
/// where each key was given.
Origins check_structure(const toml::table& root, std::string_view source_name) {
  Origins origins{{}, std::string(source_name) + " (not set)"};
  const auto known = sections();
  for (const auto& [section, node] : root) {
    const std::string at = where(section.source(), source_name);
    if (std::find(known.begin(), known.end(), section.str()) == known.end()) reject_unknown_key(at, section.str());
    const auto* table = node.as_table();
    if (!table) throw SceneError(at, std::string(section.str()), "is " + type_name(node) + "; allowed: a table");
    for (const auto& [name, value] : *table) {
      const std::string key = std::string(section.str()) + "." + std::string(name.str());
      if (!is_key(key)) reject_unknown_key(where(name.source(), source_name), key);
      origins.of_key[key] = where(value.source(), source_name);
    }
  }
  return origins;
}

template <class T>
struct Reader;

/// A number field takes a float or an integer.
template <>
struct Reader<double> {
  static constexpr bool takes_string = false;
  static bool read(const toml::node& node, double& out) {
    if (const auto* v = node.as_floating_point()) return out = v->get(), true;
    if (const auto* v = node.as_integer()) return out = double(v->get()), true;
    return false;
  }
  static std::string expected() { return "a number"; }
};

/// An integer field also takes a float with an integral value, so that `count = 1e5` works.
template <>
struct Reader<std::int64_t> {
  static constexpr bool takes_string = false;
  static bool read(const toml::node& node, std::int64_t& out) {
    if (const auto* v = node.as_integer()) return out = v->get(), true;
    const auto* v = node.as_floating_point();
    const bool integral = v && std::floor(v->get()) == v->get() && std::fabs(v->get()) < 9.2e18;
    if (integral) out = std::int64_t(v->get());
    return integral;
  }
  static std::string expected() { return "an integer"; }
};

/// The seed: a TOML integer (signed 64-bit) that is not negative.
template <>
struct Reader<std::uint64_t> {
  static constexpr bool takes_string = false;
  static bool read(const toml::node& node, std::uint64_t& out) {
    std::int64_t value = 0;
    if (!Reader<std::int64_t>::read(node, value)) return false;
    if (value < 0) return false;
    return out = std::uint64_t(value), true;
  }
  static std::string expected() { return "an integer >= 0"; }
};

template <>
struct Reader<bool> {
  static constexpr bool takes_string = false;
  static bool read(const toml::node& node, bool& out) {
    if (const auto* v = node.as_boolean()) return out = v->get(), true;
    return false;
  }
  static std::string expected() { return "true or false"; }
};

template <class Enum>
struct EnumReader {
  static constexpr bool takes_string = true;
  static bool read(const toml::node& node, Enum& out) {
    const auto* v = node.as_string();
    if (!v) return false;
    for (const auto& [value, name] : EnumNames<Enum>::values)
      if (name == v->get()) return out = value, true;
    return false;
  }
  static std::string expected() { return "one of the strings " + quoted_names<Enum>(); }
};
template <>
struct Reader<SolidFractionConversion> : EnumReader<SolidFractionConversion> {};
template <>
struct Reader<TimeStepMode> : EnumReader<TimeStepMode> {};
template <>
struct Reader<StepLimit> : EnumReader<StepLimit> {};
template <>
struct Reader<ContactScheme> : EnumReader<ContactScheme> {};
template <>
struct Reader<FrictionLaw> : EnumReader<FrictionLaw> {};
template <>
struct Reader<PressureMethod> : EnumReader<PressureMethod> {};

template <class T>
struct Reader<std::optional<T>> {
  static constexpr bool takes_string = Reader<T>::takes_string;
  static bool read(const toml::node& node, std::optional<T>& out) {
    T value{};
    if (!Reader<T>::read(node, value)) return false;
    return out = value, true;
  }
  static std::string expected() { return Reader<T>::expected(); }
};

/// The text of a value for messages: strings quoted, numbers as written, arrays and tables value by
/// value. Not toml++'s printing of arrays and tables: it estimates their width from log10 of each
/// number cast to size_t, undefined behaviour for a number below 1 in magnitude (found by fuzzing).
std::string shown(const toml::node& node) {
  if (const auto* v = node.as_string()) return "\"" + v->get() + "\"";
  if (const auto* array = node.as_array()) {
    std::string text = "[";
    for (const toml::node& element : *array) text += (text.size() > 1 ? ", " : "") + shown(element);
    return text + "]";
  }
  if (const auto* table = node.as_table()) {
    std::string text = "{";
    for (const auto& [name, value] : *table)
      text += (text.size() > 1 ? ", " : " ") + std::string(name.str()) + " = " + shown(value);
    return text + " }";
  }
  std::ostringstream text;
  node.visit([&](const auto& value) {
    if constexpr (toml::is_value<decltype(value)>) text << value;
  });
  return text.str();
}

Scene read_scene(const toml::table& root, const Origins& origins) {
  Scene scene;
  for_each_field([&](const Field& field, auto get) {
    using T = std::decay_t<decltype(get(scene))>;
    const toml::node* node = root.at_path(field.key).node();
    if (!node) {
      if (field.need == Need::required)
        throw SceneError(origins.unset, std::string(field.key), "is required; allowed: " + Reader<T>::expected());
      return;
    }
    if (Reader<T>::read(*node, get(scene))) return;
    const bool unknown_choice = Reader<T>::takes_string && node->is_string();
    throw SceneError(origins.where(field.key), std::string(field.key),
                     shown(*node) + (unknown_choice ? " is not a choice" : " is " + type_name(*node)) +
                         "; allowed: " + Reader<T>::expected());
  });
  return scene;
}

/// What a key takes, for an override's value.
struct Expected {
  bool takes_string = false;
  std::string description;
};
Expected expected_of(std::string_view key) {
  Expected result;
  for_each_field([&](const Field& field, auto get) {
    using T = std::decay_t<decltype(get(std::declval<Scene&>()))>;
    if (field.key == key) result = {Reader<T>::takes_string, Reader<T>::expected()};
  });
  return result;
}

std::string trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return std::string(text.substr(first, text.find_last_not_of(" \t") - first + 1));
}

/// The value of an override as a TOML node; a bare word for a key that takes a string is that string.
toml::table parse_override_value(const std::string& key, const std::string& value, const std::string& at) {
  const Expected expected = expected_of(key);
  std::string problem;
  const std::string text = "value = " + value;
  if (const auto unreadable = character_toml_cannot_read(text)) {
    problem = "'" + value + "' is not a TOML value (" + unreadable->problem + ")";
  } else {
    try {
      toml::table parsed = toml::parse(text, at);
      if (parsed.size() == 1) return parsed;
      problem = "'" + value + "' is not a single TOML value";
    } catch (const toml::parse_error& error) {
      problem = "'" + value + "' is not a TOML value (" + std::string(error.description()) + ")";
    }
  }
  if (!expected.takes_string) throw SceneError(at, key, problem + "; allowed: " + expected.description);
  toml::table bare;
  bare.insert("value", value);
  return bare;
}

/// The two ways to say how many grains: giving one replaces the other.
std::string_view alternative_of(std::string_view key) {
  if (key == "grains.count") return "grains.filling_height_m";
  if (key == "grains.filling_height_m") return "grains.count";
  return {};
}

void apply_override(toml::table& root, Origins& origins, const std::string& text) {
  const std::string at = "--set " + text;
  const auto equals = text.find('=');
  const std::string key = trimmed(std::string_view(text).substr(0, equals));
  const std::string value = equals == std::string::npos ? "" : trimmed(std::string_view(text).substr(equals + 1));
  if (key.empty() || value.empty()) throw SceneError(at, key, "expected key=value, e.g. --set gas.viscosity_Pa_s=2e-5");
  if (!is_key(key)) reject_unknown_key(at, key);

  const auto [section, name] = split_key(key);
  toml::table parsed = parse_override_value(key, value, at);
  if (!root.contains(section)) root.insert(section, toml::table{});
  auto& table = *root.get_as<toml::table>(section);
  table.insert_or_assign(name, *parsed.get("value"));
  origins.of_key[key] = at;

  if (const auto other = alternative_of(key); !other.empty()) {
    table.erase(split_key(other).second);
    origins.of_key.erase(std::string(other));
  }
}

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !file) throw SceneError(path, "", "cannot read the scene file");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

Scene parse_scene(std::string_view toml_text, std::string_view source_name, const std::vector<std::string>& overrides) {
  toml::table root = parse_document(toml_text, source_name);
  Origins origins = check_structure(root, source_name);
  for (const auto& override_text : overrides) apply_override(root, origins, override_text);
  const Scene scene = read_scene(root, origins);
  validate(scene, origins);
  return scene;
}

Scene parse_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scene(read_file(path), path, overrides);
}

}  // namespace grt
