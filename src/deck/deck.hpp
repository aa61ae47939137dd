// A validated deck: every key of the schema with its value, from the TOML file, the
// command line's --set overrides, or the default.
#pragma once
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/deck/schema.hpp"

namespace ignis::deck {

// A deck that cannot run: the message names the file, the key and what was expected.
struct DeckError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The largest deck file `load` reads (bytes): a deck is a page of keys, and anything much
// larger is the wrong file (a snapshot, a log), refused before it is read.
inline constexpr std::size_t kMaxDeckBytes = std::size_t{1} << 20;  // 1 MiB

class Deck {
 public:
  // Parses `path`, applies `overrides` ("key=value", TOML syntax for the value; a bare word
  // is taken as a string), validates every key and fills the defaults. A file over
  // kMaxDeckBytes, a deck that is not TOML (the message gives the line, the column and a
  // short excerpt, never the whole file) and an override with a control character (a
  // newline, say) are refused with a DeckError.
  static Deck load(const std::string& path, const std::vector<std::string>& overrides = {});
  // The same from TOML text (for tests and tools); `name` stands for the file in messages.
  static Deck parse(const std::string& toml_text, const std::string& name,
                    const std::vector<std::string>& overrides = {});

  // A deck of already validated values (every schema key present).
  static Deck from_values(std::map<std::string, Value> values, std::string source);

  double number(const std::string& key) const;
  long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;
  bool has(const std::string& key) const { return values_.count(key) != 0; }

  const std::map<std::string, Value>& values() const { return values_; }
  const std::string& source() const { return source_; }

 private:
  std::map<std::string, Value> values_;
  std::string source_;
};

}  // namespace ignis::deck
