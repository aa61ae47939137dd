#include "src/driver/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "src/deck/deck.hpp"
#include "src/io/run_directory.hpp"

namespace ignis {
namespace {

constexpr const char* kMagic = "ignis checkpoint 1\n";

// The first line where two deck echoes differ (they are printed one key per line).
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string l, m;
  while (true) {
    const bool more_x = static_cast<bool>(std::getline(x, l));
    const bool more_y = static_cast<bool>(std::getline(y, m));
    if (!more_x && !more_y) return "";
    if (!more_x || !more_y || l != m)
      return fmt::format("the checkpoint's deck has '{}' where this one has '{}'", more_x ? l : "",
                         more_y ? m : "");
  }
}

}  // namespace

void write_checkpoint(const std::string& path, int dimension, const std::string& deck_echo,
                      const io::Archive& state) {
  io::Archive head = io::Archive::saving();
  std::string magic = kMagic, deck = deck_echo;
  head & magic & dimension & deck;
  io::write_file_atomically(path, head.bytes() + state.bytes());
}

io::Archive read_checkpoint(const std::string& path, int dimension, const std::string& deck_echo) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::OutputError("--restart: cannot read " + path + " (no checkpoint: the run "
                                 "stopped before its first one)");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  io::Archive a = io::Archive::loading(std::move(bytes));
  std::string magic, deck;
  int dim = 0;
  try {
    a & magic;
  } catch (const std::runtime_error&) {
  }
  if (magic != kMagic) throw io::OutputError("--restart: " + path + " is not an ignis checkpoint");
  a & dim & deck;
  if (dim != dimension)
    throw deck::DeckError(fmt::format("--restart: the checkpoint is of a {}D run, the deck's is {}D", dim,
                                      dimension));
  if (deck != deck_echo)
    throw deck::DeckError("--restart: the deck differs from the one the run was started with: " +
                          first_difference(deck, deck_echo));
  return a;
}

}  // namespace ignis
