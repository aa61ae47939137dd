// Section 6.2's moving domain (src/driver/moving_domain.hpp): inflow through a held buffer,
// a boundary tracking the shock, outflow behind it, and the ledger of what crossed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "src/diagnostics/compare.hpp"
#include "tests/test_support.hpp"

using namespace ignis;

namespace {

// A 1D impact on a pellet long enough that the shock stays far from its far face.
const char* kLongPellet = R"(
[flyer]
thickness_um = 200
velocity_km_s = 1.5
[pellet]
length_mm = 3
[resolution]
d_over_dx = 20
mode = "standard"
[gauges]
positions_mm = [0.05, 0.2, 0.3]
interval_ns = 0.05
[output]
snapshot_interval_us = 0.1
)";

// The columns of a CSV file with a header line, by name.
std::map<std::string, std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t k = 0; std::getline(row, cell, ','); ++k) cols[names.at(k)].push_back(std::stod(cell));
  }
  return cols;
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) throw std::runtime_error("no " + key + " in summary");
  return std::stod(m[1]);
}

// The text of the object `key` in summary.json (its first occurrence).
std::string json_object(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) throw std::runtime_error("no " + key + " in summary");
  const auto open = json.find('{', at);
  int depth = 0;
  for (std::size_t k = open; k < json.size(); ++k) {
    depth += json[k] == '{' ? 1 : json[k] == '}' ? -1 : 0;
    if (depth == 0) return json.substr(open, k - open + 1);
  }
  throw std::runtime_error("unterminated " + key);
}

// kLongPellet run closed with `sets` and open with `sets` and `open` added, into two fresh
// directories named after `name`; both must end ok. Returns {closed, open}.
std::pair<std::string, std::string> run_closed_and_open(const std::string& name, const std::vector<std::string>& sets,
                                                        const std::vector<std::string>& open) {
  const std::string a = test::fresh_dir(name + "_closed"), b = test::fresh_dir(name + "_open");
  auto with_open = sets;
  with_open.insert(with_open.end(), open.begin(), open.end());
  const auto closed = test::run_deck(kLongPellet, sets, a);
  EXPECT_EQ(closed.exit_code, 0) << closed.exit;
  const auto out = test::run_deck(kLongPellet, with_open, b);
  EXPECT_EQ(out.exit_code, 0) << out.exit;
  return {a, b};
}

// Run `test`'s gauges against the closed run `ref`'s: each peak (NaN samples, outside the
// domain, left out) within 0.5 %, each arrival at 1 GPa within 0.1 ns.
void expect_closed_run_gauges(const std::string& test, const std::string& ref) {
  const auto g = diagnostics::read_run_gauges(test), r = diagnostics::read_run_gauges(ref);
  ASSERT_EQ(g.names.size(), r.names.size());
  for (std::size_t k = 0; k < g.names.size(); ++k) {
    double peak = 0, peak_ref = 0;
    for (double p : g.P[k]) peak = std::isnan(p) ? peak : std::max(peak, p);
    for (double p : r.P[k]) peak_ref = std::max(peak_ref, p);
    EXPECT_NEAR(peak, peak_ref, 0.005 * peak_ref) << g.names[k];
    EXPECT_NEAR(diagnostics::arrival_time(g.t, g.P[k], 1.0), diagnostics::arrival_time(r.t, r.P[k], 1.0), 0.1e-3)
        << g.names[k];
  }
}

}  // namespace

// A boundary that never moves (prescribed, at 1e-6 km/s, 0.8 mm into the pellet: the shock
// reaches 0.45 mm by 0.08 us) holds the reserve beyond it and releases nothing: every particle
// that the shock or the gauges see evolves exactly as in the closed domain, so the gauges
// are the closed run's to the bit.
TEST(MovingDomain, ABoundaryThatNeverMovesIsTheClosedDomain) {
  const auto [a, b] = run_closed_and_open("never_moves", {"time.end_us=0.08"},
                                           {"domain.inflow=prescribed", "domain.inflow_speed_km_s=1e-6", "domain.lead_um=800"});
  ASSERT_FALSE(::testing::Test::HasFailure());  // both runs ended ok
  EXPECT_EQ(test::read_file(b + "/gauges.csv"), test::read_file(a + "/gauges.csv"));
  const std::string s = test::read_file(b + "/summary.json");
  EXPECT_EQ(json_number(json_object(s, "added"), "mass"), 0.0);  // nothing released
  EXPECT_GT(json_number(s, "reserve_particles"), 0.0);
}

// The pellet at e = 0 is in tension at rest (P = -0.084 GPa): a free edge there would pull
// inward at ~P / (rho0 c0) ~ 2e-2 mm/us. The held buffer stays exactly at rest, and inside
// the material between the front and the tracked boundary moves as in the closed domain
// (whose far face is 2.5 mm away). What moves there is the SPH front's own precursor,
// falling by ~2.2 per particle ahead of the front's toe (static alpha = 1.5, h = 1.5 dx;
// ~2.6 at alpha = 1, h = 2 dx): 1e-2 mm/us at the toe, 6e-7 at the boundary 6 h ahead,
// where the held particles stop it; the difference that makes is at most 5.7e-7 mm/us
// (measured; 7e-8 at alpha = 1, h = 2 dx), allowed 1e-6 plus 1e-5 of the closed run's
// velocity, four orders below a free edge. (Releasing the reserve between steps and
// re-evaluating made it 1e-6 at the toe: the reserve now enters inside a step, in its
// evaluation.) The 6 h between front and boundary hold 9 spacings at h = 1.5 dx.
TEST(MovingDomain, InflowingMaterialAtRestStaysAtRest) {
  const auto [a, b] = run_closed_and_open("at_rest", {"time.end_us=0.1", "pellet.initial_state=zero_energy"},
                                           {"domain.inflow=tracked"});
  ASSERT_FALSE(::testing::Test::HasFailure());  // both runs ended ok
  const auto front = read_csv(b + "/domain.csv");
  const double x_front = front.at("front_x_mm").back(), x_inflow = front.at("inflow_x_mm").back();
  ASSERT_GT(x_inflow, 0.4);
  const std::string snap = "/snapshots/0001.h5";
  const auto x = test::read_dataset(b + snap, "position"), v = test::read_dataset(b + snap, "velocity");
  const auto held = test::read_dataset(b + snap, "held"), id = test::read_dataset(b + snap, "id");
  const auto mat = test::read_dataset(b + snap, "material");
  const auto v_ref = test::read_dataset(a + snap, "velocity"), id_ref = test::read_dataset(a + snap, "id");
  std::map<double, double> closed;
  for (std::size_t a = 0; a < id_ref.size(); ++a) closed[id_ref[a]] = v_ref[3 * a];
  const auto rho = test::read_dataset(b + snap, "density"), e = test::read_dataset(b + snap, "energy");
  std::size_t ahead = 0, held_count = 0;
  double rho_rest = 0;
  for (std::size_t k = 0; k < held.size(); ++k) {
    if (mat[k] != 1) continue;
    if (held[k] != 0) {
      ++held_count;
      EXPECT_EQ(v[3 * k], 0.0);
      EXPECT_EQ(e[k], 0.0);
      if (held_count == 1) rho_rest = rho[k];
      EXPECT_EQ(rho[k], rho_rest);
    } else if (x[3 * k] > x_front) {
      ++ahead;
      const double v_closed = closed.at(id[k]);
      EXPECT_LE(std::abs(v[3 * k] - v_closed), 1e-5 * std::abs(v_closed) + 1e-6) << "x = " << x[3 * k];
    }
  }
  EXPECT_GE(ahead, 8u);
  EXPECT_GT(held_count, 5u);
}

// The shock of a 200 um flyer at 1.5 km/s is steady over 0.1 us. The tracked boundary
// stays `lead` ahead of the front, less the front's last jump (at most one spacing, 5 um,
// found each step), and the front's speed is the shock speed the gauges give between
// 0.2 and 0.3 mm (arrival times at 1 GPa in the same run, 3.39 mm/us): fitted over
// 0.02-0.1 us, measured within 0.2 %, allowed 1 %; domain.csv's last speed, fitted over
// 20 ns of a front that moves by whole particles (14 of them here), allowed 3 %. The gauges see
// what the closed domain's see: peaks within 0.5 %, arrivals within 0.1 ns (all that differs
// is the precursor the held boundary stops, 1e-7 of the front's velocity).
TEST(MovingDomain, ATrackedBoundaryStaysAtItsLeadOnASteadyShock) {
  const auto [a, b] = run_closed_and_open("tracked", {"time.end_us=0.1", "output.snapshots=false", "resolution.d_over_dx=40"},
                                           {"domain.inflow=tracked", "domain.lead_um=60"});
  ASSERT_FALSE(::testing::Test::HasFailure());  // both runs ended ok
  const auto d = read_csv(b + "/domain.csv");
  const double spacing = 0.2 / 40;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < d.at("t_us").size(); ++k) {
    if (d.at("t_us")[k] < 0.01) continue;
    const double gap = d.at("inflow_x_mm")[k] - d.at("front_x_mm")[k];
    EXPECT_LE(gap, 0.06 + 1e-12);
    EXPECT_GE(gap, 0.06 - spacing) << "t = " << d.at("t_us")[k];
    ++checked;
  }
  EXPECT_GT(checked, 50u);
  const auto g = diagnostics::read_run_gauges(b);
  const double U = (0.3 - 0.2) / (diagnostics::arrival_time(g.t, g.P[2], 1.0) - diagnostics::arrival_time(g.t, g.P[1], 1.0));
  EXPECT_NEAR(d.at("front_speed_mm_us").back(), U, 0.03 * U);
  double st = 0, sx = 0, stt = 0, stx = 0, n = 0;  // the front's mean speed over 0.02-0.1 us
  for (std::size_t k = 0; k < d.at("t_us").size(); ++k) {
    const double t = d.at("t_us")[k], x = d.at("front_x_mm")[k];
    if (t < 0.02) continue;
    n += 1, st += t, sx += x, stt += t * t, stx += t * x;
  }
  EXPECT_NEAR((n * stx - st * sx) / (n * stt - st * st), U, 0.01 * U);
  expect_closed_run_gauges(b, a);
  // The 0.3 mm gauge reads nothing (NaN) until the domain reaches it.
  EXPECT_TRUE(std::isnan(g.P[2].front()));
}

// 2D, reactive, with inflow on both open faces and outflow 0.1 mm behind the front, so that
// material enters and leaves within 0.08 us. Inside = at start + added - removed - held
// back closes to round-off for mass, momentum and energy (measured ~1e-14; allowed 1e-11 of
// the mass, the flyer's momentum and its kinetic energy, as Run.ConservesMassMomentumAndEnergy),
// and so does each material's mass.
TEST(MovingDomain, TheLedgerCloses) {
  const char* deck = R"(
scene.kind = "flyer_2d"
[flyer]
thickness_um = 75
width_um = 150
velocity_km_s = 3.7
[pellet]
length_mm = 0.6
width_mm = 0.8
[gauges]
positions_mm = [0.1, 0.3]
[resolution]
d_over_dx = 6
mode = "standard"
[reaction]
enabled = true
[time]
end_us = 0.08
[output]
snapshots = false
)";
  const std::string dir = test::fresh_dir("ledger");
  const auto out = test::run_deck(deck, {"domain.inflow=tracked", "domain.outflow=behind_front",
                                         "domain.outflow_distance_um=100"}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const std::string s = test::read_file(dir + "/summary.json");
  const std::string closure = json_object(s, "closure");
  for (const char* k : {"mass", "momentum", "energy"}) EXPECT_LT(std::abs(json_number(closure, k)), 1e-11) << k;
  EXPECT_GT(json_number(json_object(s, "added"), "mass"), 0.0);
  EXPECT_GT(json_number(json_object(s, "removed"), "mass"), 0.0);
  EXPECT_GT(json_number(json_object(s, "removed"), "reacted_mass"), 0.0);
  // Per material: the arrays of inside_at_start, added, removed and inside.
  auto masses = [&](const std::string& key) {
    const std::string o = json_object(s, key);
    const auto open = o.find('[', o.find("material_mass"));
    std::stringstream list(o.substr(open + 1, o.find(']', open) - open - 1));
    std::vector<double> m;
    for (std::string cell; std::getline(list, cell, ',');) m.push_back(std::stod(cell));
    return m;
  };
  const auto m0 = masses("inside_at_start"), in = masses("added"), gone = masses("removed"), now = masses("inside");
  ASSERT_EQ(m0.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_NEAR(now[k], m0[k] + in[k] - gone[k], 1e-12 * (m0[k] + in[k])) << k;
}

// Keys the open domain does not use with the chosen boundaries, or needs and lacks.
TEST(MovingDomain, ItsKeysAreCheckedAgainstTheBoundaries) {
  auto error = [](const std::vector<std::string>& sets) {
    try {
      (void)test::run_deck(kLongPellet, sets, test::fresh_dir("domain_keys"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({"domain.inflow=prescribed"}).find("domain.inflow_speed_km_s"), std::string::npos);
  EXPECT_NE(error({"domain.lead_um=50"}).find("'domain.lead_um'"), std::string::npos);
  EXPECT_NE(error({"domain.inflow=tracked", "domain.inflow_speed_km_s=5"}).find("'domain.inflow_speed_km_s'"),
            std::string::npos);
  EXPECT_NE(error({"domain.outflow=behind_inflow"}).find("'domain.outflow'"), std::string::npos);
  EXPECT_NE(error({"domain.outflow_distance_um=500"}).find("'domain.outflow_distance_um'"), std::string::npos);
}

// With resolution.mode = ahead, the reserve is the zoned (coarse) pellet and enters coarse;
// mode ahead refines it before the shock arrives. The gauges are the fine closed run's:
// peaks within 0.5 %, arrivals within 0.1 ns (as Run.AheadZoningKeepsTheGaugesOfTheFineRun),
// and the ledger closes across both stages' changes.
TEST(MovingDomain, WorksWithAdaptiveResolution) {
  const auto [a, b] = run_closed_and_open("domain_ahead", {"time.end_us=0.1", "output.snapshots=false", "resolution.d_over_dx=40"},
                                           {"resolution.mode=ahead", "domain.inflow=tracked"});
  ASSERT_FALSE(::testing::Test::HasFailure());  // both runs ended ok
  const std::string log = test::read_file(b + "/log.txt");
  EXPECT_NE(log.find("regularised at step 50"), std::string::npos);
  expect_closed_run_gauges(b, a);
  const std::string closure = json_object(test::read_file(b + "/summary.json"), "closure");
  for (const char* k : {"mass", "momentum", "energy"}) EXPECT_LT(std::abs(json_number(closure, k)), 1e-11) << k;
}

// A prescribed boundary slower than the shock (1 km/s against 3.4 mm/us) is caught: the
// held buffer would reflect the shock, so the run stops (exit 2) naming the keys. A lead
// shorter than the buffer (the front's kernel would reach the held particles) and an outflow
// plane within two buffers of the front are refused.
TEST(MovingDomain, AShockThatCatchesTheBoundaryStopsTheRun) {
  const auto caught = test::run_deck(kLongPellet, {"time.end_us=0.1", "domain.inflow=prescribed",
                                                   "domain.inflow_speed_km_s=1"}, test::fresh_dir("caught"));
  EXPECT_EQ(caught.exit_code, 2);
  EXPECT_NE(caught.exit.find("the shock reached the held inflow buffer"), std::string::npos) << caught.exit;
  EXPECT_NE(caught.exit.find("domain.inflow_speed_km_s"), std::string::npos) << caught.exit;
  const auto short_lead = test::run_deck(kLongPellet, {"time.end_us=0.1", "domain.inflow=tracked", "domain.lead_um=20"},
                                         test::fresh_dir("short_lead"));
  EXPECT_EQ(short_lead.exit_code, 2);
  EXPECT_NE(short_lead.exit.find("'domain.lead_um'"), std::string::npos) << short_lead.exit;
  const auto close_cut = test::run_deck(kLongPellet, {"time.end_us=0.1", "domain.outflow=behind_front",
                                                      "domain.outflow_distance_um=50"}, test::fresh_dir("close_cut"));
  EXPECT_EQ(close_cut.exit_code, 2);
  EXPECT_NE(close_cut.exit.find("'domain.outflow_distance_um'"), std::string::npos) << close_cut.exit;
  EXPECT_EQ(test::read_file(test::fresh_dir("close_cut") + "/summary.json").find("open_domain"), std::string::npos);
}
