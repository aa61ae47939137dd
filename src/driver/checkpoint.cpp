#include "src/driver/checkpoint.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "src/deck/deck.hpp"
#include "src/io/run_directory.hpp"

namespace ignis {
namespace {

// 3: the particle set gained the stretch of the spacing rule (ParticleSet::stretch); 6: the
// step keeps the curve it sorts along (StepWorkspace::curve, an adaptive run's forest's).
constexpr const char* kMagic = "ignis checkpoint 6\n";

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
                      const std::function<void(io::Archive&)>& state) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw io::OutputError("cannot create " + tmp + ": " + std::strerror(errno));
  try {
    io::Archive a = io::Archive::saving_to(fd, tmp);
    std::string magic = kMagic, deck = deck_echo;
    a & magic & dimension & deck;
    state(a);
    a.finish();
    if (::fsync(fd) != 0) throw io::OutputError("cannot write " + tmp + " (sync): " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw io::OutputError("cannot write " + path + ": " + why);
  }
}

void read_checkpoint(const std::string& path, int dimension, const std::string& deck_echo,
                     const std::function<void(io::Archive&)>& state) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw io::OutputError("--restart: cannot read " + path + " (" + std::strerror(errno) +
                          "; a run killed before its first checkpoint has none)");
  struct stat st{};
  ::fstat(fd, &st);
  try {
    io::Archive a = io::Archive::loading_from(fd, static_cast<std::uint64_t>(st.st_size), path);
    std::string magic, deck;
    int dim = 0;
    try {
      a & magic;
    } catch (const std::runtime_error&) {
    }
    if (magic != kMagic && magic.starts_with("ignis checkpoint "))
      throw io::OutputError("--restart: " + path + " is of another ignis version (format " +
                            magic.substr(17, magic.size() - 18) + ", this build reads " +
                            std::string(kMagic).substr(17, 1) + "): continue it with the build that wrote it");
    if (magic != kMagic) throw io::OutputError("--restart: " + path + " is not an ignis checkpoint");
    a & dim & deck;
    if (dim != dimension)
      throw deck::DeckError(fmt::format("--restart: the checkpoint is of a {}D run, the deck's is {}D",
                                        dim, dimension));
    if (deck != deck_echo)
      throw deck::DeckError("--restart: the deck differs from the one the run was started with: " +
                            first_difference(deck, deck_echo));
    state(a);
    if (!a.at_end()) throw std::runtime_error("checkpoint: " + path + " has more than the run's state");
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

}  // namespace ignis
