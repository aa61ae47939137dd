// Helpers shared by the tests that run whole simulations.
#pragma once
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/deck/deck.hpp"
#include "src/diagnostics/compare.hpp"
#include "src/driver/run.hpp"

namespace ignis::test {

// A directory of this test process's own (ctest runs each test as a process, several at
// once: two tests of one suite set up the same fixture side by side).
inline std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ignis_" + name + "_" + std::to_string(::getpid()));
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

// One dataset of a snapshot, as doubles (integer datasets are converted by HDF5); an
// N x 3 dataset comes back flattened row by row. Throws if the file or dataset is missing.
inline std::vector<double> read_dataset(const std::string& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d < 0) {
    H5Fclose(f);
    throw std::runtime_error(file + ": no dataset " + name);
  }
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(static_cast<std::size_t>(n));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

}  // namespace ignis::testing
