// A binary archive that one visiting function both writes and reads: `a & x` saves x into
// the archive when saving and overwrites x from it when loading, so a type's state is
// listed once (its `archive(A&)` member, or a free `archive(A&, T&)` beside the archive
// functions of src/io/particle_archive.hpp) and saving and loading cannot disagree.
// Numbers are stored as their bytes: a checkpoint restores the state bit for bit, on the
// machine (and build) that wrote it. An archive on a file streams through a small buffer
// (arrays go straight between the file and their storage): a checkpoint of a run that fills
// the memory needs no second copy of its state.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace ignis::io {

class Archive {
 public:
  static Archive saving() { return Archive(false, {}); }
  static Archive loading(std::string bytes) { return Archive(true, std::move(bytes)); }
  // Streamed to or from an open file descriptor (its owner closes it); `path` names it in
  // errors, which throw OutputError (run_directory.hpp).
  static Archive saving_to(int fd, std::string path);
  static Archive loading_from(int fd, std::uint64_t size, std::string path);

  bool is_loading() const { return loading_; }
  const std::string& bytes() const { return buffer_; }  // an in-memory archive's
  bool at_end() const { return remaining() == 0; }
  void finish();  // a streamed save: the buffer to the file

  void raw(void* data, std::size_t n);

  // A count just read, of items of at least `bytes_each` bytes: one the rest of the archive
  // cannot hold is a corrupt file, refused before anything is allocated for it.
  void check_count(std::uint64_t n, std::size_t bytes_each) const {
    if (loading_ && bytes_each > 0 && n > remaining() / bytes_each)
      throw std::runtime_error("checkpoint: the file is corrupt (a count beyond its end)");
  }

  template <class T>
  Archive& operator&(T& x) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&x, sizeof(T));
    } else if constexpr (requires { x.archive(*this); }) {
      x.archive(*this);
    } else {
      archive(*this, x);  // a free function found by argument-dependent lookup
    }
    return *this;
  }

 private:
  Archive(bool loading, std::string bytes)
      : loading_(loading), buffer_(std::move(bytes)), size_(buffer_.size()) {}
  std::uint64_t remaining() const { return loading_ ? size_ - consumed_ : 0; }
  void write_out(const char* data, std::size_t n);
  void read_in(char* data, std::size_t n);

  bool loading_;
  std::string buffer_;
  std::size_t at_ = 0;          // loading: the next byte of buffer_
  std::uint64_t size_ = 0;      // loading: the archive's bytes; consumed_ of them read
  std::uint64_t consumed_ = 0;
  std::uint64_t file_read_ = 0;  // a streamed load: the bytes read from the file
  int fd_ = -1;
  std::string path_;
};

// Fixed-size Eigen matrices (positions, tensors) are plain arrays of their scalars.
template <class S, int R, int C, int O, int MR, int MC>
  requires(R > 0 && C > 0)
void archive(Archive& a, Eigen::Matrix<S, R, C, O, MR, MC>& m) {
  a.raw(m.data(), sizeof(S) * R * C);
}

inline void archive(Archive& a, std::string& s) {
  std::uint64_t n = s.size();
  a & n;
  a.check_count(n, 1);
  if (a.is_loading()) s.resize(n);
  a.raw(s.data(), n);
}

template <class T>
void archive(Archive& a, std::vector<T>& v) {
  std::uint64_t n = v.size();
  a & n;
  a.check_count(n, std::is_arithmetic_v<T> ? sizeof(T) : 1);
  if (a.is_loading()) v.resize(n);
  if constexpr (std::is_arithmetic_v<T>) {
    a.raw(v.data(), sizeof(T) * n);
  } else {
    for (auto& x : v) a & x;
  }
}

template <class T, class U>
void archive(Archive& a, std::pair<T, U>& p) {
  a & p.first & p.second;
}

}  // namespace ignis::io
