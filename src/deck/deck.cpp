#include "src/deck/deck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <sstream>
#include <toml.hpp>

namespace ignis::deck {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw DeckError(fmt::format("{}: key '{}': {}", where, key, what));
}

std::string describe(const toml::value& v) {
  std::ostringstream os;
  os << v;
  std::string s = os.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// `text` as one printable line: control characters and other bytes outside printable ASCII
// as \n, \t or \xNN, cut to about `max` characters with "..." where it was cut.
std::string printable(std::string_view text, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c >= 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return out;
}

// The first control character of a --set (tab aside), or npos: TOML would end the value at
// a newline and read what follows as more keys, or drop it, so such a value is refused.
std::size_t control_character(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) return i;
  }
  return std::string::npos;
}

// What toml11 says of a deck that is not TOML, in a few lines whatever the file: the line
// and column of the first error, toml11's reason (its first line), and the text around the
// column (toml11's own message quotes the whole line, megabytes for a file with no newline).
std::string toml_error(const std::string& name, const std::exception& e) {
  std::string reason = e.what();
  reason = reason.substr(0, reason.find('\n'));
  if (reason.rfind("[error] ", 0) == 0) reason = reason.substr(8);
  if (reason.rfind("toml::", 0) == 0 && reason.find(": ") != std::string::npos)
    reason = reason.substr(reason.find(": ") + 2);
  reason = printable(reason, 200);
  const auto* te = dynamic_cast<const toml::exception*>(&e);
  if (!te || te->location().line() == 0)
    return fmt::format("{}: not valid TOML: {}", name, reason);
  const auto& loc = te->location();
  const std::string& line = loc.line_str();
  const std::size_t col = loc.column() > 0 ? loc.column() - 1 : 0;  // 1-origin
  const std::size_t from = col > 60 ? col - 60 : 0;
  const std::string excerpt =
      (from > 0 ? "..." : "") + printable(std::string_view(line).substr(std::min(from, line.size())), 120);
  return fmt::format("{}: not valid TOML at line {}, column {}: {}{}", name, loc.line(),
                     loc.column(), reason, excerpt.empty() ? "" : "\n  near: " + excerpt);
}

bool in_range(const KeySpec& k, double x) {
  if (!std::isfinite(x)) return false;
  if (k.min_exclusive ? !(x > k.min) : !(x >= k.min)) return false;
  return x <= k.max;
}

// Converts one TOML value to the schema's type, or explains what was expected.
Value convert(const KeySpec& k, const toml::value& v, const std::string& where) {
  const std::string expected = fmt::format("expected {}, got {}", expectation(k), describe(v));
  switch (k.type) {
    case Type::number: {
      if (!v.is_floating() && !v.is_integer()) fail(where, k.key, expected);
      const double x = v.is_floating() ? v.as_floating() : static_cast<double>(v.as_integer());
      if (!in_range(k, x)) fail(where, k.key, expected);
      return x;
    }
    case Type::integer: {
      if (!v.is_integer()) fail(where, k.key, expected);
      const long x = static_cast<long>(v.as_integer());
      if (!in_range(k, static_cast<double>(x))) fail(where, k.key, expected);
      return x;
    }
    case Type::boolean:
      if (!v.is_boolean()) fail(where, k.key, expected);
      return v.as_boolean();
    case Type::string: {
      if (!v.is_string()) fail(where, k.key, expected);
      const std::string s = v.as_string().str;
      if (!k.choices.empty() &&
          std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end())
        fail(where, k.key, expected);
      return s;
    }
    case Type::number_list: {
      if (!v.is_array()) fail(where, k.key, expected);
      std::vector<double> xs;
      for (const auto& e : v.as_array()) {
        if (!e.is_floating() && !e.is_integer()) fail(where, k.key, expected);
        const double x = e.is_floating() ? e.as_floating() : static_cast<double>(e.as_integer());
        if (!in_range(k, x)) fail(where, k.key, expected);
        xs.push_back(x);
      }
      if (xs.empty()) fail(where, k.key, expected);
      return xs;
    }
  }
  fail(where, k.key, expected);
}

// Flattens nested tables to dotted keys, so that [flyer] thickness_um = 50 is flyer.thickness_um.
void flatten(const toml::value& table, const std::string& prefix,
             std::vector<std::pair<std::string, toml::value>>& out) {
  for (const auto& [name, v] : table.as_table()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (v.is_table()) flatten(v, key, out);
    else out.emplace_back(key, v);
  }
}

toml::value parse_override_value(const std::string& text) {
  std::istringstream in("value = " + text);
  try {
    return toml::find(toml::parse(in, "--set"), "value");
  } catch (const std::exception&) {
    return toml::value(text);  // a bare word, e.g. --set dissipation.mode=static
  }
}

Deck build(const toml::value& root, const std::string& name,
           const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, toml::value>> entries;
  flatten(root, "", entries);
  std::map<std::string, std::pair<toml::value, std::string>> given;  // key -> (value, where)
  for (auto& [key, v] : entries) given[key] = {v, name};
  for (const auto& o : overrides) {
    if (const auto at = control_character(o); at != std::string::npos)
      throw DeckError(fmt::format(
          "--set '{}': a control character ({}) at character {}; a --set is one line: give "
          "each key its own --set",
          printable(o, 200), printable(o.substr(at, 1), 8), at + 1));
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw DeckError(fmt::format("--set '{}': expected key=value", printable(o, 200)));
    const std::string key = o.substr(0, eq);
    given[key] = {parse_override_value(o.substr(eq + 1)), "--set"};
  }
  std::map<std::string, Value> values;
  for (const auto& [key, vw] : given) {
    const KeySpec* spec = find_key(key);
    if (!spec) fail(vw.second, key, "unknown key (see the deck reference in README.md)");
    values[key] = convert(*spec, vw.first, vw.second);
  }
  for (const auto& spec : schema()) {
    if (values.count(spec.key)) continue;
    if (spec.required)
      fail(name, spec.key, fmt::format("missing; expected {}", expectation(spec)));
    if (spec.fallback) values[spec.key] = *spec.fallback;
  }
  return Deck::from_values(std::move(values), name);
}

}  // namespace

Deck Deck::from_values(std::map<std::string, Value> values, std::string source) {
  Deck d;
  d.values_ = std::move(values);
  d.source_ = std::move(source);
  return d;
}

namespace {
[[noreturn]] void too_large(const std::string& name, std::uintmax_t bytes) {
  throw DeckError(fmt::format("{}: the deck is {} bytes, more than the {} bytes (1 MiB) a deck "
                              "may have: is it the right file?",
                              name, bytes, kMaxDeckBytes));
}
}  // namespace

Deck Deck::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw DeckError(fmt::format("{}: cannot open the deck: a directory", path));
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxDeckBytes) too_large(path, bytes);  // before reading any of it
  std::ifstream in(path);
  if (!in) throw DeckError(fmt::format("{}: cannot open the deck", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, overrides);
}

Deck Deck::parse(const std::string& toml_text, const std::string& name,
                 const std::vector<std::string>& overrides) {
  if (toml_text.size() > kMaxDeckBytes) too_large(name, toml_text.size());
  std::istringstream in(toml_text);
  toml::value root;
  try {
    root = toml::parse(in, name);
  } catch (const std::exception& e) {
    throw DeckError(toml_error(name, e));
  }
  return build(root, name, overrides);
}

namespace {
template <class T>
const T& get(const std::map<std::string, Value>& values, const std::string& key) {
  const auto it = values.find(key);
  if (it == values.end()) throw DeckError(fmt::format("deck: key '{}' is not set", key));
  const T* v = std::get_if<T>(&it->second);
  if (!v) throw DeckError(fmt::format("deck: key '{}' has another type", key));
  return *v;
}
}  // namespace

double Deck::number(const std::string& key) const { return get<double>(values_, key); }
long Deck::integer(const std::string& key) const { return get<long>(values_, key); }
bool Deck::boolean(const std::string& key) const { return get<bool>(values_, key); }
const std::string& Deck::string(const std::string& key) const {
  return get<std::string>(values_, key);
}
const std::vector<double>& Deck::numbers(const std::string& key) const {
  return get<std::vector<double>>(values_, key);
}

}  // namespace ignis::deck
