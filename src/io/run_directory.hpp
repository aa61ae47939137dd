// The run directory of DESIGN.md: summary.json, gauges.csv, snapshots/, log.txt, and the
// checkpoint a run continues from. One run per directory; every file is either written
// whole under a temporary name and renamed into place once it is complete and closed
// without error, or streamed (log, gauges) and cut back to its last complete line when an
// append fails. A failed write throws OutputError naming the file and the system's reason.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ignis::io {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A directory a run may not use (another run's, or not a run directory): a usage error.
struct DirectoryRefusal : OutputError {
  using OutputError::OutputError;
};

// Writes `content` to path atomically: path.tmp, written, synced and closed with every call
// checked, then renamed onto path. On failure the temporary file is removed and path is
// left as it was.
void write_file_atomically(const std::string& path, const std::string& content);

// The nearest directory on the way to path that exists (a run directory may not yet).
std::string existing_parent(const std::string& path);

// The free space of the file system that holds path, or would (bytes available to this
// user; the largest number when unknown).
std::uint64_t free_space(const std::string& path);

// A file written as the run goes: appended, flushed to the system on request, and cut back
// to its last complete append when one fails (the disk full), so it never ends mid-line.
class StreamFile {
 public:
  StreamFile() = default;
  // Creates (truncates) the file at path with the given first content.
  StreamFile(const std::string& path, const std::string& header);
  // Reopens a file of a run that continues: its first `size` bytes are kept, the rest cut.
  static StreamFile resume(const std::string& path, std::uint64_t size);
  StreamFile(StreamFile&&) noexcept;
  StreamFile& operator=(StreamFile&&) noexcept;
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;
  ~StreamFile();

  bool is_open() const { return fd_ >= 0; }
  void append(const std::string& text);  // buffered
  void flush();                          // the buffer to the file; throws OutputError
  std::uint64_t size() const { return size_ + buffer_.size(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_, buffer_;
  int fd_ = -1;
  std::uint64_t size_ = 0;  // bytes in the file, all complete
};

enum class DirectoryUse {
  fresh,      // the directory must be new or empty
  overwrite,  // a directory holding another run is cleared first
  resume,     // the directory's own run continues (--restart)
};

class RunDirectory {
 public:
  RunDirectory(std::string path, DirectoryUse use);
  // A distributed run's ranks other than the first: the same paths, and every write,
  // log line and removal left to the first rank (nothing of the disk is touched).
  static RunDirectory inert(std::string path);
  bool writes() const { return writes_; }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Appends a line to log.txt, flushed: a killed run keeps what was logged.
  void log(const std::string& line);
  // Like log, for the lines of a run that is failing already: a failure to log is ignored.
  void log_quietly(const std::string& line) noexcept;
  // Writes a whole file atomically (write_file_atomically).
  void write(const std::string& name, const std::string& content) const;
  void remove(const std::string& name) const;  // a file of the run, if there

 private:
  RunDirectory() = default;
  std::string path_;
  StreamFile log_;
  bool writes_ = true;
};

// Whether a directory holds an ignis run (its log.txt or summary.json).
bool holds_a_run(const std::string& path);

}  // namespace ignis::io
