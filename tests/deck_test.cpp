// Bad decks stop with a message naming the key and the expectation, and `ignis` exits
// non-zero on them.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/deck/config.hpp"
#include "src/deck/deck.hpp"
#include "src/deck/schema.hpp"

using ignis::deck::Deck;
using ignis::deck::DeckError;

namespace {

const char* kGood = R"(
[flyer]
thickness_um = 50
velocity_km_s = 2.2
[resolution]
d_over_dx = 10
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Deck::parse(text, "deck.toml", sets);
  } catch (const DeckError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& s, const std::string& part) {
  EXPECT_NE(s.find(part), std::string::npos) << "message: " << s << "\nexpected: " << part;
}

// A directory of the test's own (ctest runs tests side by side), emptied on the test's first
// call.
std::filesystem::path test_dir() {
  static std::string emptied;
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto dir = std::filesystem::temp_directory_path() / ("ignis_deck_test_" + name);
  if (emptied != name) {
    std::filesystem::remove_all(dir);
    emptied = name;
  }
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// `ignis args...` as a child process (no shell: an argument may hold a newline).
struct Ran {
  int code = -1;  // the exit status, or -1 when the child did not exit (a signal)
  std::string out, err;
};

Ran ignis_cli(const std::vector<std::string>& args) {
  const auto dir = test_dir() / "cli";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{IGNIS_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  Ran r;
  if (posix_spawn(&pid, IGNIS_BINARY, &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    ADD_FAILURE() << "cannot start " << IGNIS_BINARY;
    return r;
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

// kGood, written where the test can give it to `ignis`.
std::string good_deck_file() {
  const auto deck = test_dir() / "good.toml";
  std::ofstream(deck) << kGood;
  return deck.string();
}

}  // namespace

TEST(Deck, GoodDeckFillsDefaults) {
  const Deck d = Deck::parse(kGood, "deck.toml");
  EXPECT_DOUBLE_EQ(d.number("flyer.thickness_um"), 50.0);
  EXPECT_EQ(d.string("dissipation.mode"), "static");
  EXPECT_EQ(d.numbers("gauges.positions_mm").size(), 5u);
  const auto c = ignis::make_config(d);
  EXPECT_DOUBLE_EQ(c.scene.thickness, 0.05);      // um -> mm
  EXPECT_DOUBLE_EQ(c.scene.h_over_dx, 1.5);
  EXPECT_DOUBLE_EQ(c.scene.dx, 0.005);
  EXPECT_DOUBLE_EQ(c.gauge_interval, 0.05e-3);    // ns -> us
}

// resolution.smoothing_length = auto: the spacing rule in Sod's tube in 2D and 3D only, with h
// allowed to grow 3-fold there (Sod's left star gas stretches 2.35-fold along the tube).
TEST(Deck, AutoSmoothingLengthFollowsTheSpacingInMultiDimensionalGasScenes) {
  const auto sod2 = ignis::make_config(Deck::parse("[scene]\nkind = \"sod_2d\"\n", "deck.toml"));
  EXPECT_TRUE(sod2.sph.h_follows_spacing);
  EXPECT_DOUBLE_EQ(sod2.sph.h_max, 3.0 * 1.5 * sod2.gas.dx);
  const auto sod1 = ignis::make_config(Deck::parse("[scene]\nkind = \"sod_1d\"\n", "deck.toml"));
  EXPECT_FALSE(sod1.sph.h_follows_spacing);
  EXPECT_GT(sod1.sph.h_eta, 0.0);  // the density rule
  const auto sedov = ignis::make_config(Deck::parse("[scene]\nkind = \"sedov_3d\"\n", "deck.toml"));
  EXPECT_FALSE(sedov.sph.h_follows_spacing);  // its shell is sharper with the density's h
  EXPECT_GT(sedov.sph.h_eta, 0.0);
  const auto flyer = ignis::make_config(Deck::parse(kGood, "deck.toml", {"scene.kind=flyer_2d", "flyer.width_um=200", "pellet.width_mm=1", "pellet.length_mm=1"}));
  EXPECT_FALSE(flyer.sph.h_follows_spacing);
  const auto chosen = ignis::make_config(
      Deck::parse(kGood, "deck.toml", {"scene.kind=flyer_2d", "flyer.width_um=200", "pellet.width_mm=1", "pellet.length_mm=1",
                                        "resolution.smoothing_length=spacing"}));
  EXPECT_TRUE(chosen.sph.h_follows_spacing);
}

TEST(Deck, OverridesApplyWithTomlOrBareValues) {
  const Deck d = Deck::parse(kGood, "deck.toml",
                             {"flyer.velocity_km_s=3.1", "dissipation.mode=static",
                              "gauges.positions_mm=[0.1, 0.2]"});
  EXPECT_DOUBLE_EQ(d.number("flyer.velocity_km_s"), 3.1);
  EXPECT_EQ(d.string("dissipation.mode"), "static");
  EXPECT_EQ(d.numbers("gauges.positions_mm"), (std::vector<double>{0.1, 0.2}));
}

TEST(Deck, UnknownKeyIsNamed) {
  const auto m = error_of(std::string(kGood) + "[flyer.extra]\nspin = 3\n");
  expect_contains(m, "deck.toml");
  expect_contains(m, "'flyer.extra.spin'");
  expect_contains(m, "unknown key");
}

TEST(Deck, WrongTypeNamesKeyAndExpectation) {
  const auto m = error_of(R"([flyer]
thickness_um = "thick"
velocity_km_s = 2.2
)");
  expect_contains(m, "'flyer.thickness_um'");
  expect_contains(m, "expected a number > 0");
  expect_contains(m, "\"thick\"");
}

TEST(Deck, NegativeThicknessIsRejected) {
  const auto m = error_of(kGood, {"flyer.thickness_um=-5"});
  expect_contains(m, "'flyer.thickness_um'");
  expect_contains(m, "> 0");
  expect_contains(m, "-5");
}

// Required in a flyer scene only (a verification scene has no flyer): checked with the
// configuration.
TEST(Deck, MissingRequiredKeyIsNamed) {
  std::string m;
  try {
    ignis::make_config(Deck::parse("[flyer]\nthickness_um = 50\n", "deck.toml"));
  } catch (const DeckError& e) {
    m = e.what();
  }
  expect_contains(m, "'flyer.velocity_km_s'");
  expect_contains(m, "missing");
}

TEST(Deck, BadChoiceListsTheChoices) {
  const auto m = error_of(kGood, {"dissipation.mode=sometimes"});
  expect_contains(m, "'dissipation.mode'");
  expect_contains(m, "one of static, variable");
}

TEST(Deck, GaugeBeyondThePelletIsRejected) {
  try {
    ignis::make_config(Deck::parse(kGood, "deck.toml", {"gauges.positions_mm=[0.5, 3.0]"}));
    FAIL() << "no error";
  } catch (const DeckError& e) {
    expect_contains(e.what(), "'gauges.positions_mm'");
    expect_contains(e.what(), "pellet.length_mm");
  }
}

// resolution.mode's keys: each refused where the mode has no use for it, the base
// resolution a power of 2 below the finest, zoning only across a width.
TEST(Deck, ResolutionModeKeysAreCheckedAgainstTheMode) {
  auto config_error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      ignis::make_config(Deck::parse(kGood, "deck.toml", sets));
    } catch (const DeckError& e) {
      return e.what();
    }
    return "";
  };
  expect_contains(config_error({"resolution.mode=standard", "resolution.regularise_every=50"}),
                  "key 'resolution.regularise_every': expected no value with resolution.mode = \"standard\"");
  expect_contains(config_error({"resolution.d_over_dx=1.5", "resolution.regularise_every=50"}),
                  "expected no value with resolution.mode = \"auto\" (standard here)");
  expect_contains(config_error({"resolution.mode=uniform", "resolution.base_d_over_dx=5"}),
                  "key 'resolution.base_d_over_dx': expected no value with resolution.mode = \"uniform\"");
  expect_contains(config_error({"resolution.mode=ahead", "resolution.base_d_over_dx=3"}),
                  "key 'resolution.base_d_over_dx': expected resolution.d_over_dx (10) over a power of 2");
  expect_contains(config_error({"resolution.mode=zoned"}), "key 'resolution.mode': expected a 2D or 3D scene");
  expect_contains(config_error({"resolution.mode=ahead", "resolution.burn_low=0.5", "resolution.burn_high=0.4"}),
                  "key 'resolution.burn_high': expected above resolution.burn_low (0.5)");
  expect_contains(config_error({"resolution.mode=uniform", "resolution.lead_factor=2"}),
                  "key 'resolution.lead_factor': expected no value with resolution.mode = \"uniform\" (it applies to grid and ahead)");
  expect_contains(config_error({"resolution.mode=ahead", "resolution.shock_indicator=0"}),
                  "key 'resolution.shock_indicator': expected a number > 0");
  const auto tags = ignis::make_config(
      Deck::parse(kGood, "deck.toml", {"resolution.mode=grid", "resolution.shock_indicator=0.05", "resolution.lead_factor=2"}));
  EXPECT_EQ(tags.shock_indicator, 0.05);
  EXPECT_EQ(tags.lead_factor, 2.0);
  const auto c = ignis::make_config(Deck::parse(kGood, "deck.toml", {"resolution.mode=ahead", "resolution.d_over_dx=80"}));
  EXPECT_EQ(c.shock_indicator, 0.0);  // unset: every disturbed particle seeds the band
  EXPECT_EQ(c.lead_factor, 1.5);
  EXPECT_EQ(c.levels, 3);  // unset: d_over_dx / 8
  EXPECT_EQ(c.regularise_every, 50);
  EXPECT_EQ(config_error({"resolution.mode=ahead", "resolution.base_d_over_dx=5"}), "");
  // auto: ahead in a flyer scene (base d/dx / 8, / 4 or / 2 below 8 and 4), standard across
  // periodic boundaries and in gas scenes.
  using R = ignis::RunConfig::Resolution;
  EXPECT_EQ(ignis::make_config(Deck::parse(kGood, "deck.toml")).resolution, R::ahead);
  EXPECT_EQ(ignis::make_config(Deck::parse(kGood, "deck.toml", {"resolution.d_over_dx=4"})).levels, 2);
  EXPECT_EQ(ignis::make_config(Deck::parse(kGood, "deck.toml", {"scene.kind=flyer_2d", "flyer.width_um=200",
                                                                "pellet.width_mm=0.2", "domain.symmetry=full",
                                                                "domain.transverse=periodic"}))
                .resolution,
            R::standard);
}

TEST(Deck, CommandLineExitsNonZeroOnABadDeck) {
  const auto dir = std::filesystem::temp_directory_path() / "ignis_deck_test";
  std::filesystem::create_directories(dir);
  const auto deck = dir / "bad.toml";
  std::ofstream(deck) << "[flyer]\nthickness_um = -1\nvelocity_km_s = 2\n";
  const std::string cmd = std::string(IGNIS_BINARY) + " info " + deck.string() + " 2> " +
                          (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  EXPECT_NE(status, 0);
  std::ifstream err(dir / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), {});
  expect_contains(text, "'flyer.thickness_um'");
}

// --- Decks that are not TOML, or not decks ---

TEST(Deck, GarbageDeckIsNamedWithLineColumnAndAShortExcerpt) {
  // Half a megabyte of one line: toml11's own message quotes the line whole.
  const std::string garbage = "[flyer]\nthickness_um = 50\n" + std::string(500000, '#') + "\n" +
                              std::string(400000, 'x');
  const auto m = error_of(garbage);
  expect_contains(m, "deck.toml");
  expect_contains(m, "not valid TOML");
  expect_contains(m, "line 4, column");
  EXPECT_LT(m.size(), 600u) << m.substr(0, 2000);
}

TEST(Deck, TomlErrorNamesTheLineOfTheFirstError) {
  const auto m = error_of("[flyer]\nthickness_um = 50\nvelocity_km_s = = 2\n[resolution\n");
  expect_contains(m, "line 3, column");
  expect_contains(m, "near: velocity_km_s = = 2");
}

TEST(Deck, ControlCharactersOfTheDeckAreNotEchoed) {
  const auto m = error_of(std::string("thickness\x01\x02 = 50\n"));
  expect_contains(m, "not valid TOML");
  EXPECT_EQ(m.find('\x01'), std::string::npos) << m;
}

TEST(Deck, DeckOverTheBoundIsRefusedBeforeItIsRead) {
  const auto dir = test_dir();
  const auto deck = dir / "huge.toml";
  std::ofstream(deck) << std::string(4 << 20, 'g');  // 4 MiB
  try {
    Deck::load(deck.string());
    FAIL() << "no error";
  } catch (const DeckError& e) {
    const std::string m = e.what();
    expect_contains(m, deck.string());
    expect_contains(m, std::to_string(4 << 20) + " bytes");
    expect_contains(m, std::to_string(ignis::deck::kMaxDeckBytes));
    EXPECT_LT(m.size(), 400u) << m.substr(0, 2000);
  }
  // The same bound for text given to parse.
  expect_contains(error_of(std::string(ignis::deck::kMaxDeckBytes + 1, ' ')), "more than the");
}

TEST(Deck, DirectoryIsNotADeck) {
  try {
    Deck::load(test_dir().string());
    FAIL() << "no error";
  } catch (const DeckError& e) {
    expect_contains(e.what(), "a directory");
  }
}

// --- --set ---

TEST(Deck, OverrideWithANewlineIsRefused) {
  // TOML would read the line after the newline as another key, or drop it.
  for (const std::string& set : {std::string("flyer.velocity_km_s=2.5\nthreads=4"),
                                 std::string("flyer.velocity_km_s=2.5\n"),
                                 std::string("dissipation.mode=static\r"),
                                 std::string("dissipation.mode=sta\x1btic")}) {
    const auto m = error_of(kGood, {set});
    expect_contains(m, "--set '");
    expect_contains(m, "control character");
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// --- Gauges ---

TEST(Deck, DuplicateGaugePositionsAreRejected) {
  try {
    ignis::make_config(Deck::parse(kGood, "deck.toml", {"gauges.positions_mm=[0.5, 0.2, 0.5]"}));
    FAIL() << "no error";
  } catch (const DeckError& e) {
    expect_contains(e.what(), "'gauges.positions_mm'");
    expect_contains(e.what(), "0.5 twice");
  }
  // Two depths that would name one column of gauges.csv (6 significant digits).
  try {
    ignis::make_config(Deck::parse(kGood, "deck.toml", {"gauges.positions_mm=[0.1, 0.1000001]"}));
    FAIL() << "no error";
  } catch (const DeckError& e) {
    expect_contains(e.what(), "'gauges.positions_mm'");
    expect_contains(e.what(), "P_0.1mm");
  }
  EXPECT_NO_THROW(
      ignis::make_config(Deck::parse(kGood, "deck.toml", {"gauges.positions_mm=[0.1, 0.10001]"})));
}

// --- The command line: usage, --set, exit codes (README: 0 ok, 2 a failed run, 64 an
// invalid deck or usage, 1 anything else) ---

TEST(Cli, UsageErrorsExit64WithCli11sMessage) {
  const auto deck = good_deck_file();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  for (const auto& c : std::vector<Case>{
           {{}, "subcommand"},
           {{"frobnicate"}, "subcommand"},
           {{"info"}, "deck"},
           {{"info", deck, "--bogus"}, "--bogus"},
           {{"sweep", deck, "--jobs", "0"}, "--jobs"},
           {{"compare", "only_one"}, "dirs"},
           {{"info", deck, "--set"}, "--set"}}) {
    const Ran r = ignis_cli(c.args);
    EXPECT_EQ(r.code, 64) << testing::PrintToString(c.args) << "\n" << r.err;
    expect_contains(r.err, c.message);
  }
}

TEST(Cli, HelpExitsZero) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"run", "--help"},
                                                                {"sweep", "-h"}}) {
    const Ran r = ignis_cli(args);
    EXPECT_EQ(r.code, 0) << testing::PrintToString(args) << "\n" << r.err;
    expect_contains(r.out, "Usage");
    EXPECT_EQ(r.err, "");
  }
}

TEST(Cli, EachSetTakesOneValueWhereverItStands) {
  const auto deck = good_deck_file();
  // The deck after a --set is the deck, not a second value of the --set.
  Ran r = ignis_cli({"info", "--set", "resolution.d_over_dx=5", deck});
  EXPECT_EQ(r.code, 0) << r.err;
  // Both --set apply, before or after the deck: the last one is refused by name.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"info", deck, "--set", "resolution.d_over_dx=5", "--set", "flyer.thickness_um=-1"},
           {"info", "--set", "resolution.d_over_dx=5", "--set", "flyer.thickness_um=-1", deck},
           {"info", "--set", "flyer.thickness_um=-1", deck, "--set", "resolution.d_over_dx=5"}}) {
    r = ignis_cli(args);
    EXPECT_EQ(r.code, 64) << testing::PrintToString(args) << "\n" << r.err;
    expect_contains(r.err, "'flyer.thickness_um'");
  }
  // Two values for one --set are a usage error, not a silent second deck.
  r = ignis_cli({"info", "--set", "resolution.d_over_dx=5", "threads=2", deck});
  EXPECT_EQ(r.code, 64) << r.err;
  // sweep's --set too: the deck is read (a bad --set key stops the sweep before any case).
  r = ignis_cli({"sweep", "--set", "flyer.bogus=1", deck, "--vary", "flyer.velocity_km_s=2:3:1",
                 "--out", (test_dir() / "sweep").string()});
  EXPECT_EQ(r.code, 64) << r.err;
  expect_contains(r.err, "'flyer.bogus'");
  expect_contains(r.err, "unknown key");
}

TEST(Cli, SetWithANewlineExits64NamingTheSet) {
  const Ran r = ignis_cli({"info", good_deck_file(), "--set", "flyer.velocity_km_s=2\nthreads=4"});
  EXPECT_EQ(r.code, 64) << r.err;
  expect_contains(r.err, "--set 'flyer.velocity_km_s=2\\nthreads=4'");
  expect_contains(r.err, "control character");
}

TEST(Cli, GarbageAndHugeDecksExit64WithAShortMessage) {
  const auto dir = test_dir();
  const auto garbage = dir / "garbage.toml", huge = dir / "huge.toml";
  std::ofstream(garbage) << std::string(200000, '\xff') << "\n";
  std::ofstream(huge) << std::string(4 << 20, 'g');
  for (const auto& deck : {garbage, huge}) {
    const Ran r = ignis_cli({"info", deck.string()});
    EXPECT_EQ(r.code, 64) << r.err.substr(0, 2000);
    expect_contains(r.err, deck.string());
    EXPECT_LT(r.err.size(), 600u) << r.err.substr(0, 2000);
  }
}

TEST(Cli, DuplicateGaugesExit64FromRun) {
  const auto out = test_dir() / "run";
  const Ran r = ignis_cli({"run", good_deck_file(), "--set", "gauges.positions_mm=[0.5,0.5]",
                           "--out", out.string()});
  EXPECT_EQ(r.code, 64) << r.err;
  expect_contains(r.err, "'gauges.positions_mm'");
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
}

TEST(Cli, ExitCodesAreTheReadmes) {
  const auto deck = good_deck_file();
  const auto dir = test_dir();
  const std::vector<std::string> small{"--set", "resolution.d_over_dx=4", "--set",
                                       "output.snapshots=false", "--set", "time.end_us=0.01"};
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"run", deck, "--out", (dir / name).string()};
    args.insert(args.end(), small.begin(), small.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return ignis_cli(args);
  };
  // 0: the run reached its end time.
  Ran r = run("ok", {});
  EXPECT_EQ(r.code, 0) << r.err;
  expect_contains(read_text(dir / "ok" / "summary.json"), "\"exit\": \"ok\"");
  // 2: the run stopped on the way (here, at time.max_steps), its directory complete.
  r = run("stopped", {"--set", "time.max_steps=2"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "stopped" / "summary.json"));
  // 64: an invalid deck (a key the schema does not know), or --out into another run's
  // directory.
  r = run("bad", {"--set", "flyer.spin=3"});
  EXPECT_EQ(r.code, 64) << r.err;
  r = run("ok", {});
  EXPECT_EQ(r.code, 64) << r.err;
  expect_contains(r.err, "holds another run");
  // 3: refused before starting, the machine cannot hold it (the memory it would need).
  r = run("huge", {"--set", "resolution.d_over_dx=1e6", "--set", "pellet.length_mm=100"});
  EXPECT_EQ(r.code, 3) << r.err;
  expect_contains(r.err, "resolution.d_over_dx");
  EXPECT_FALSE(std::filesystem::exists(dir / "huge"));
  // A sweep is refused the same way before any case starts.
  r = ignis_cli({"sweep", deck, "--vary", "resolution.d_over_dx=5e5:1e6:5e5", "--set",
                 "pellet.length_mm=100", "--out", (dir / "huge_sweep").string()});
  EXPECT_EQ(r.code, 3) << r.err;
  expect_contains(r.err, "sweep:");
  // 1: anything else (compare of run directories that do not exist).
  r = ignis_cli({"compare", (dir / "none1").string(), (dir / "none2").string()});
  EXPECT_EQ(r.code, 1) << r.err;
}

TEST(Deck, ExampleDecksAreValid) {
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(IGNIS_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(ignis::make_config(Deck::load(entry.path().string()))) << entry.path();
  }
}

// The README's deck reference is the schema's table, row for row (`ignis keys` prints it).
TEST(Deck, ReadmeListsEveryKeyAsTheSchemaDoes) {
  std::ifstream in(std::string(IGNIS_SOURCE_DIR) + "/README.md");
  std::stringstream readme;
  readme << in.rdbuf();
  std::stringstream table(ignis::deck::reference_table());
  std::string row;
  while (std::getline(table, row))
    EXPECT_NE(readme.str().find(row), std::string::npos) << "README.md lacks the row: " << row;
}
