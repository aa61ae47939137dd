// Helpers shared by the tests that run whole simulations.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/deck/deck.hpp"
#include "src/diagnostics/compare.hpp"
#include "src/driver/run.hpp"

namespace ignis::test {

inline std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ignis_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The inert 1D impact of the report's section 3: 50 um Kapton at 2.2 km/s.
inline const char* kInertDeck = R"(
[flyer]
thickness_um = 50
velocity_km_s = 2.2
[pellet]
length_mm = 0.3
[gauges]
positions_mm = [0.02, 0.1, 0.2]
[output]
snapshot_interval_us = 0.05
)";

inline RunOutcome run_deck(const std::string& text, const std::vector<std::string>& sets,
                           const std::string& dir) {
  return run_simulation(deck::Deck::parse(text, "test deck", sets), dir, nullptr);
}

}  // namespace ignis::testing
