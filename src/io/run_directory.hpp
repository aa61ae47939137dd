// The run directory of DESIGN.md: summary.json, gauges.csv, snapshots/, log.txt.
#pragma once
#include <fstream>
#include <string>

namespace ignis::io {

class RunDirectory {
 public:
  explicit RunDirectory(std::string path);  // creates it (and its parents)
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Appends a line to log.txt (flushed: a crash keeps what was logged).
  void log(const std::string& line);
  // Writes a whole file atomically (temporary file, then rename).
  void write(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
  std::ofstream log_;
};

}  // namespace ignis::io
