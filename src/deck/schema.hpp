// Every deck key ignis knows: its type, default, bounds and meaning. Validation, the echo of
// the deck in summary.json and the README's deck reference all come from this one table.
#pragma once
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ignis::deck {

using Value = std::variant<double, long, bool, std::string, std::vector<double>>;

enum class Type { number, integer, boolean, string, number_list };

struct KeySpec {
  std::string key;                    // dotted, e.g. "flyer.thickness_um"
  Type type = Type::number;
  std::optional<Value> fallback;      // the default; none: required or optional (below)
  bool required = false;              // a missing required key stops the run
  double min = -1e300, max = 1e300;   // for numbers, integers and every list element
  bool min_exclusive = false;
  std::vector<std::string> choices;   // for strings
  std::string doc;                    // one line, with the unit
};

const std::vector<KeySpec>& schema();
const KeySpec* find_key(const std::string& key);

std::string type_name(Type t);
std::string expectation(const KeySpec& spec);  // "a number > 0", "one of static, variable"

// The README's deck reference: a Markdown table, one row per key (`ignis keys` prints it).
std::string reference_table();

}  // namespace ignis::deck
