#include "src/io/run_directory.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ignis::io {
namespace {

std::string reason() { return std::strerror(errno); }

// Writes all of n bytes, retrying short writes and interrupted calls.
bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot create " + tmp + ": " + reason());
  std::string failure;
  if (!write_all(fd, content.data(), content.size())) failure = "cannot write " + tmp + ": " + reason();
  else if (::fsync(fd) != 0) failure = "cannot write " + tmp + " (sync): " + reason();
  if (::close(fd) != 0 && failure.empty()) failure = "cannot write " + tmp + " (close): " + reason();
  if (failure.empty() && std::rename(tmp.c_str(), path.c_str()) != 0)
    failure = "cannot rename " + tmp + " to " + path + ": " + reason();
  if (!failure.empty()) {
    ::unlink(tmp.c_str());
    throw OutputError(failure);
  }
}

std::string existing_parent(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path q = fs::absolute(path, ec);
  while (!q.empty() && q != q.parent_path() && !fs::exists(q, ec)) q = q.parent_path();
  return q.empty() ? "." : q.string();
}

std::uint64_t free_space(const std::string& path) {
  struct statvfs s{};
  if (::statvfs(existing_parent(path).c_str(), &s) != 0) return UINT64_MAX;  // unknown
  return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
}

StreamFile::StreamFile(const std::string& path, const std::string& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot create " + path + ": " + reason());
  append(header);
  flush();
}

StreamFile StreamFile::resume(const std::string& path, std::uint64_t size) {
  StreamFile f;
  f.path_ = path;
  f.fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (f.fd_ < 0) throw OutputError("cannot reopen " + path + ": " + reason());
  const off_t end = ::lseek(f.fd_, 0, SEEK_END);
  if (end < 0 || static_cast<std::uint64_t>(end) < size)
    throw OutputError(path + " is shorter than the checkpoint recorded (" + std::to_string(end) +
                      " < " + std::to_string(size) + " bytes): it does not belong to this run");
  if (::ftruncate(f.fd_, static_cast<off_t>(size)) != 0 ||
      ::lseek(f.fd_, static_cast<off_t>(size), SEEK_SET) < 0)
    throw OutputError("cannot cut " + path + " back to the checkpoint: " + reason());
  f.size_ = size;
  return f;
}

StreamFile::StreamFile(StreamFile&& o) noexcept
    : path_(std::move(o.path_)), buffer_(std::move(o.buffer_)), fd_(o.fd_), size_(o.size_) {
  o.fd_ = -1;
}

StreamFile& StreamFile::operator=(StreamFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    buffer_ = std::move(o.buffer_);
    fd_ = o.fd_;
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

StreamFile::~StreamFile() {
  if (fd_ >= 0) ::close(fd_);
}

void StreamFile::append(const std::string& text) { buffer_ += text; }

void StreamFile::flush() {
  if (buffer_.empty() || fd_ < 0) return;
  if (!write_all(fd_, buffer_.data(), buffer_.size())) {
    const std::string why = reason();
    // Cut back the part of this append that made it, so the file ends on a whole line.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
    buffer_.clear();
    throw OutputError("cannot write " + path_ + ": " + why);
  }
  size_ += buffer_.size();
  buffer_.clear();
}

bool holds_a_run(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  return fs::exists(fs::path(path) / "log.txt", ec) || fs::exists(fs::path(path) / "summary.json", ec);
}

RunDirectory::RunDirectory(std::string path, DirectoryUse use) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path_, ec);
  if (exists && !fs::is_directory(path_, ec))
    throw DirectoryRefusal("the run directory " + path_ + " exists and is not a directory");
  const bool empty = !exists || fs::is_empty(path_, ec);
  if (use == DirectoryUse::resume) {
    if (!holds_a_run(path_)) throw DirectoryRefusal("--restart " + path_ + ": no run there");
    log_ = StreamFile::resume(file("log.txt"), fs::file_size(file("log.txt"), ec));
    return;
  }
  if (!empty) {
    if (use == DirectoryUse::fresh)
      throw DirectoryRefusal(
          "the run directory " + path_ + (holds_a_run(path_) ? " holds another run" : " is not empty") +
          ": give another --out, or --overwrite to clear it first");
    if (!holds_a_run(path_))
      throw DirectoryRefusal("--overwrite: " + path_ +
                        " is not a run directory (no log.txt or summary.json); ignis will not "
                        "clear it");
    for (const auto& entry : fs::directory_iterator(path_)) {
      fs::remove_all(entry.path(), ec);
      if (ec) throw OutputError("--overwrite: cannot remove " + entry.path().string() + ": " + ec.message());
    }
  }
  fs::create_directories(path_, ec);
  if (ec) throw OutputError("cannot create the run directory " + path_ + ": " + ec.message());
  log_ = StreamFile(file("log.txt"), "");
}

RunDirectory RunDirectory::inert(std::string path) {
  RunDirectory d;
  d.path_ = std::move(path);
  d.writes_ = false;
  return d;
}

void RunDirectory::log(const std::string& line) {
  if (!writes_) return;
  log_.append(line + "\n");
  log_.flush();
}

void RunDirectory::log_quietly(const std::string& line) noexcept {
  try {
    log(line);
  } catch (...) {
  }
}

void RunDirectory::write(const std::string& name, const std::string& content) const {
  if (!writes_) return;
  write_file_atomically(file(name), content);
}

void RunDirectory::remove(const std::string& name) const {
  if (!writes_) return;
  std::error_code ec;
  std::filesystem::remove(file(name), ec);
}

}  // namespace ignis::io
