// Output that survives faults: atomic and checked writes, one run per directory, signals,
// checkpoint and restart, and the estimate of what a run needs.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "src/deck/config.hpp"
#include "src/driver/estimate.hpp"
#include "src/driver/interrupt.hpp"
#include "src/io/particle_archive.hpp"
#include "src/io/run_directory.hpp"
#include "src/scene/make_scene.hpp"
#include "tests/test_support.hpp"

using namespace ignis;
namespace fs = std::filesystem;

namespace {

bool same_bytes(const std::string& a, const std::string& b) {
  return fs::exists(a) && fs::exists(b) && test::read_file(a) == test::read_file(b);
}

// Every file of run a (but the log and the summary's wall times) is in run b, byte for byte.
void expect_same_run(const std::string& a, const std::string& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), a).string();
    if (rel == "log.txt" || rel == "summary.json") continue;
    EXPECT_TRUE(same_bytes(e.path().string(), b + "/" + rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 5u);
}

}  // namespace

TEST(Output, AtomicWriteNamesTheFileAndLeavesNothingHalfWritten) {
  const std::string dir = test::fresh_dir("atomic");
  fs::create_directories(dir);
  io::write_file_atomically(dir + "/a.txt", "one");
  EXPECT_EQ(test::read_file(dir + "/a.txt"), "one");
  // /dev/full fails every write with ENOSPC, as a full disk does.
  try {
    io::StreamFile f("/dev/full", "header\n");
    FAIL() << "no error writing to /dev/full";
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::write_file_atomically(dir + "/missing/b.txt", "x"), io::OutputError);
  EXPECT_FALSE(fs::exists(dir + "/missing/b.txt.tmp"));
}

TEST(Output, StreamFileResumesAtTheCheckpointedSize) {
  const std::string dir = test::fresh_dir("stream");
  fs::create_directories(dir);
  {
    io::StreamFile f(dir + "/g.csv", "t\n");
    f.append("1\n");
    f.flush();
    f.append("2\n");
    f.flush();
  }
  io::StreamFile g = io::StreamFile::resume(dir + "/g.csv", 4);
  g.append("3\n");
  g.flush();
  EXPECT_EQ(test::read_file(dir + "/g.csv"), "t\n1\n3\n");
}

TEST(Output, ADirectoryHoldsOneRun) {
  const std::string dir = test::fresh_dir("one_run");
  const std::vector<std::string> sets = {"resolution.d_over_dx=5", "time.end_us=0.01"};
  ASSERT_EQ(test::run_deck(test::kInertDeck, sets, dir).exit_code, 0);
  fs::create_directories(dir + "/snapshots");
  std::ofstream(dir + "/snapshots/0099.h5") << "stale";
  EXPECT_THROW(test::run_deck(test::kInertDeck, sets, dir), io::DirectoryRefusal);
  RunOptions overwrite;
  overwrite.overwrite = true;
  const auto out = run_simulation(deck::Deck::parse(test::kInertDeck, "test deck", sets), dir, nullptr,
                                  overwrite);
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir + "/snapshots/0099.h5"));  // cleared first
  // A directory of other files is never cleared.
  const std::string other = test::fresh_dir("not_a_run");
  fs::create_directories(other);
  std::ofstream(other + "/thesis.tex") << "precious";
  EXPECT_THROW(run_simulation(deck::Deck::parse(test::kInertDeck, "test deck", sets), other, nullptr,
                              overwrite),
               io::DirectoryRefusal);
  EXPECT_TRUE(fs::exists(other + "/thesis.tex"));
}

// A signal ends the run after the step it arrived in: a checkpoint, the last snapshot and a
// summary that says "interrupted"; the restart then continues to the same bytes as a run that
// was never stopped. 2D and reactive, so that the re-sort along the curve (every 100 steps),
// the ghosts, the rest region and the burn's history all cross the checkpoint.
// Runs the inert deck with `sets` whole, then stopped by a signal after its first step and
// restarted; the two leave the same bytes. Returns the two directories.
std::pair<std::string, std::string> interrupt_and_restart(const std::vector<std::string>& sets, const std::string& name) {
  const std::string whole = test::fresh_dir(name + "_whole"), cut = test::fresh_dir(name + "_cut");
  const auto deck = deck::Deck::parse(test::kInertDeck, "test deck", sets);
  const auto ref = run_simulation(deck, whole, nullptr);
  EXPECT_EQ(ref.exit_code, 0) << ref.exit;
  EXPECT_GT(ref.steps, 120);  // the continued part re-sorts at least once

  request_stop(SIGTERM);
  const auto stopped = run_simulation(deck, cut, nullptr);
  clear_stop();
  EXPECT_EQ(stopped.exit_code, 2);
  EXPECT_EQ(stopped.exit, "interrupted");
  EXPECT_EQ(stopped.steps, 1);
  EXPECT_NE(test::read_file(cut + "/summary.json").find("\"exit\": \"interrupted\""), std::string::npos);
  EXPECT_TRUE(fs::exists(cut + "/checkpoint.bin"));

  RunOptions restart;
  restart.restart = true;
  const auto continued = run_simulation(deck, cut, nullptr, restart);
  EXPECT_EQ(continued.exit_code, 0) << continued.exit;
  EXPECT_EQ(continued.steps, ref.steps);
  expect_same_run(whole, cut);
  EXPECT_FALSE(fs::exists(cut + "/checkpoint.bin"));  // a complete run needs none
  return {whole, cut};
}

TEST(Output, InterruptedRunRestartsToTheSameBytes) {
  interrupt_and_restart({"scene.kind=\"flyer_2d\"", "flyer.width_um=200", "pellet.width_mm=0.3", "pellet.length_mm=0.15",
                         "resolution.d_over_dx=5", "time.end_us=0.1", "reaction.enabled=true",
                         "output.snapshot_interval_us=0.01", "threads=2", "gauges.positions_mm=[0.02, 0.1]"},
                        "restart");
}

// The moving domain's state crosses the checkpoint too: the reserve, the boundaries, the
// front's history (domain.csv) and the ledger, which ends the same.
TEST(Output, InterruptedRunWithOpenBoundariesRestartsToTheSameBytes) {
  const auto [whole, cut] = interrupt_and_restart(
      {"scene.kind=\"flyer_2d\"", "flyer.width_um=200", "pellet.width_mm=0.6", "pellet.length_mm=0.3",
       "resolution.d_over_dx=5", "time.end_us=0.08", "reaction.enabled=true", "resolution.mode=standard",
       "output.snapshot_interval_us=0.01", "gauges.positions_mm=[0.02, 0.1]", "domain.inflow=tracked",
       "domain.outflow=behind_front", "domain.outflow_distance_um=100"},
      "restart_domain");
  auto ledger = [](const std::string& dir) {
    const std::string s = test::read_file(dir + "/summary.json");
    const auto at = s.find("\"open_domain\"");
    return at == std::string::npos ? std::string() : s.substr(at, s.find("\"exit\"") - at);
  };
  ASSERT_FALSE(ledger(whole).empty());
  EXPECT_EQ(ledger(cut), ledger(whole));
  EXPECT_EQ(ledger(whole).find("\"cuts\": 0,"), std::string::npos);  // material left
  EXPECT_NE(ledger(whole).find("\"cuts\": "), std::string::npos);
}

TEST(Output, RestartRefusesAnotherDeck) {
  const std::string dir = test::fresh_dir("restart_other_deck");
  const std::vector<std::string> sets = {"resolution.d_over_dx=5", "time.end_us=0.02"};
  request_stop(SIGINT);
  test::run_deck(test::kInertDeck, sets, dir);
  clear_stop();
  RunOptions restart;
  restart.restart = true;
  auto other = sets;
  other.push_back("flyer.velocity_km_s=2.3");
  try {
    run_simulation(deck::Deck::parse(test::kInertDeck, "test deck", other), dir, nullptr, restart);
    FAIL() << "no error";
  } catch (const deck::DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_km_s"), std::string::npos) << e.what();
  }
}

TEST(Output, ArchiveRestoresTheParticleSetBitForBitAndRefusesACorruptOne) {
  RunConfig cfg = make_config(deck::Deck::parse(test::kInertDeck, "test deck", {"resolution.d_over_dx=5"}));
  auto scene = make_scene<1>(cfg);
  auto& p = scene.particles;
  p.v[3][0] = 0.1 + 1e-17;
  io::Archive out = io::Archive::saving();
  out & p;
  sph::ParticleSet<1> q;
  io::Archive in = io::Archive::loading(out.bytes());
  in & q;
  EXPECT_TRUE(in.at_end());
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.v[3][0], p.v[3][0]);
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.x0, p.x0);
  // A count larger than the rest of the file: refused, nothing allocated for it.
  std::string bad = out.bytes();
  bad[0] = '\xff';
  bad[7] = '\x7f';
  io::Archive corrupt = io::Archive::loading(bad);
  sph::ParticleSet<1> r;
  EXPECT_THROW(corrupt & r, std::runtime_error);
}

// The count without building equals the scene built, for each kind of scene.
TEST(Output, EstimateCountsTheParticlesOfEveryScene) {
  const std::vector<std::vector<std::string>> decks = {
      {"resolution.d_over_dx=7"},
      {"scene.kind=\"flyer_2d\"", "flyer.width_um=200", "pellet.width_mm=0.35", "resolution.d_over_dx=4"},
      {"scene.kind=\"flyer_2d\"", "flyer.width_um=200", "pellet.width_mm=0.35", "resolution.d_over_dx=4",
       "domain.symmetry=\"half\""},
      {"scene.kind=\"flyer_3d\"", "flyer.width_um=100", "pellet.width_mm=0.15", "pellet.length_mm=0.1",
       "resolution.d_over_dx=3", "domain.symmetry=\"quarter\"", "gauges.positions_mm=[0.02]"},
      {"scene.kind=\"sod_2d\"", "gas.dx=0.02"},
      {"scene.kind=\"sod_3d\"", "gas.dx=0.05", "gas.right_spacing_ratio=2"},
      {"scene.kind=\"sedov_3d\"", "gas.dx=0.05"},
      {"scene.kind=\"sedov_3d\"", "gas.dx=0.05", "gas.domain=\"box\""}};
  for (const auto& sets : decks) {
    const bool gas = sets[0].find("flyer") == std::string::npos && sets[0].find("scene") != std::string::npos;
    const RunConfig cfg = make_config(deck::Deck::parse(gas ? "" : test::kInertDeck, "test deck", sets));
    std::size_t built = 0;
    switch (cfg.scene.dimension) {
      case 1: built = make_scene<1>(cfg).particles.n_real; break;
      case 2: built = make_scene<2>(cfg).particles.n_real; break;
      default: built = make_scene<3>(cfg).particles.n_real; break;
    }
    EXPECT_EQ(scene_particles(cfg), static_cast<double>(built)) << sets[0];
  }
}

// A resolution that needs more memory than any machine has is refused before anything is
// allocated, with the figure and the key to change; the estimate itself takes no time.
TEST(Output, RunNeedingMoreMemoryThanTheMachineHasIsRefused) {
  const auto deck = deck::Deck::parse(test::kInertDeck, "test deck",
                                      {"scene.kind=\"flyer_3d\"", "flyer.width_um=1000", "pellet.width_mm=2",
                                       "resolution.d_over_dx=2000"});
  const RunEstimate e = estimate_run(make_config(deck));
  EXPECT_GT(e.memory_bytes, 1e15);
  const std::string dir = test::fresh_dir("too_big");
  try {
    run_simulation(deck, dir, nullptr);
    FAIL() << "not refused";
  } catch (const ResourceRefusal& r) {
    EXPECT_NE(std::string(r.what()).find("resolution.d_over_dx"), std::string::npos) << r.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

// A streamed archive crosses its buffer both ways: small items around arrays larger than
// the buffer (written and read straight), and many small ones that fill it.
TEST(Output, StreamedArchiveRoundTripsAcrossItsBuffer) {
  const std::string dir = test::fresh_dir("streamed_archive");
  fs::create_directories(dir);
  const std::string path = dir + "/a.bin";
  std::vector<double> big(3'000'000);
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = 1.0 / static_cast<double>(k + 1);
  std::vector<std::vector<std::uint32_t>> many(200'000, std::vector<std::uint32_t>{1, 2, 3});
  std::string tail = "end";
  int head = 7;
  {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    io::Archive a = io::Archive::saving_to(fd, path);
    a & head & big & many & tail;
    a.finish();
    ::close(fd);
  }
  std::vector<double> big2;
  std::vector<std::vector<std::uint32_t>> many2;
  std::string tail2;
  int head2 = 0;
  const int fd = ::open(path.c_str(), O_RDONLY);
  io::Archive b = io::Archive::loading_from(fd, fs::file_size(path), path);
  b & head2 & big2 & many2 & tail2;
  EXPECT_TRUE(b.at_end());
  ::close(fd);
  EXPECT_EQ(head2, head);
  EXPECT_EQ(big2, big);
  EXPECT_EQ(many2, many);
  EXPECT_EQ(tail2, tail);
}
