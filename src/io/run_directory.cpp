#include "src/io/run_directory.hpp"

#include <filesystem>
#include <stdexcept>

namespace ignis::io {

RunDirectory::RunDirectory(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  std::filesystem::create_directories(path_, ec);
  if (ec) throw std::runtime_error("cannot create the run directory " + path_ + ": " + ec.message());
  log_.open(file("log.txt"), std::ios::app);
  if (!log_) throw std::runtime_error("cannot write " + file("log.txt"));
}

void RunDirectory::log(const std::string& line) { log_ << line << std::endl; }

void RunDirectory::write(const std::string& name, const std::string& content) const {
  const std::string tmp = file(name + ".tmp");
  {
    std::ofstream out(tmp);
    out << content;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, file(name));
}

}  // namespace ignis::io
