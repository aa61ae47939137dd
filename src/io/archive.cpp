#include "src/io/archive.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "src/io/run_directory.hpp"

namespace ignis::io {
namespace {
constexpr std::size_t kChunk = std::size_t{8} << 20;  // the buffer of a streamed archive
}

Archive Archive::saving_to(int fd, std::string path) {
  Archive a(false, {});
  a.fd_ = fd;
  a.path_ = std::move(path);
  return a;
}

Archive Archive::loading_from(int fd, std::uint64_t size, std::string path) {
  Archive a(true, {});
  a.fd_ = fd;
  a.size_ = size;
  a.path_ = std::move(path);
  return a;
}

void Archive::write_out(const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd_, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) throw OutputError("cannot write " + path_ + ": " + std::strerror(errno));
    data += k;
    n -= static_cast<std::size_t>(k);
  }
}

void Archive::read_in(char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::read(fd_, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) throw OutputError("cannot read " + path_ + ": " + std::strerror(errno));
    if (k == 0) throw std::runtime_error("checkpoint: " + path_ + " ends early");
    file_read_ += static_cast<std::uint64_t>(k);
    data += k;
    n -= static_cast<std::size_t>(k);
  }
}

void Archive::finish() {
  if (fd_ < 0 || loading_) return;
  write_out(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void Archive::raw(void* data, std::size_t n) {
  char* bytes = static_cast<char*>(data);
  if (!loading_) {
    if (fd_ >= 0 && buffer_.size() + n > kChunk) {
      finish();
      if (n > kChunk) return write_out(bytes, n);  // a large array: no copy
    }
    buffer_.append(bytes, n);
    return;
  }
  if (n > remaining()) throw std::runtime_error("checkpoint: the file ends early");
  consumed_ += n;
  if (fd_ < 0) {
    std::memcpy(bytes, buffer_.data() + at_, n);
    at_ += n;
    return;
  }
  const std::size_t buffered = std::min(n, buffer_.size() - at_);
  std::memcpy(bytes, buffer_.data() + at_, buffered);
  at_ += buffered;
  bytes += buffered;
  n -= buffered;
  if (n == 0) return;
  if (n > kChunk) return read_in(bytes, n);  // a large array: straight into its storage
  buffer_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, size_ - file_read_)));
  read_in(buffer_.data(), buffer_.size());
  std::memcpy(bytes, buffer_.data(), n);
  at_ = n;
}

}  // namespace ignis::io
