// The material table: a second explosive runs through it from a deck, and the table's
// derive is the materials' own state functions.
#include <gtest/gtest.h>

#include "src/materials/explosives.hpp"
#include "src/materials/hugoniot.hpp"
#include "src/scene/flyer_scene.hpp"
#include "tests/test_support.hpp"

using namespace ignis;

namespace {

// A 50 um Kapton flyer at 3 km/s onto PBX 9404 (examples/1d/flyer_pbx9404.toml): the shock
// runs into the pellet at the speed of the impedance match of Kapton onto PBX 9404's
// unreacted Hugoniot (independent of SPH; hugoniot.hpp). Measured between the gauges at 0.1
// and 0.2 mm, where the burn (F < 0.02 there) has not yet changed the front and the pulse
// (40 ns long) still holds the impact pressure: arrival times of the 1 GPa level, each
// within about h / Us (1 ns) of the front's centre, so the speed over 0.1 mm (25 ns) is good
// to 4 %; 3 % is asserted (when written: 0.24 %, 5.870 against 5.884 mm/us at d/dx = 20
// with the report's VAD; -0.04 % at d/dx = 40 with the static alpha = 1 of issue 10, whose
// wider front at the deck's d/dx = 20 is still forming at 0.1 mm, 20 h from the impact).
TEST(MaterialTable, SecondExplosiveFromADeckShocksAtItsHugoniotSpeed) {
  const std::string dir = test::fresh_dir("pbx9404");
  const std::string deck = std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_pbx9404.toml";
  const auto out = run_simulation(
      deck::Deck::load(deck, {"time.end_us=0.06", "gauges.positions_mm=[0.1, 0.2]", "resolution.d_over_dx=40",
                              "gauges.interval_ns=0.05", "output.snapshots=false"}),
      dir, nullptr);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const auto g = diagnostics::read_gauges_csv(dir + "/gauges.csv");
  const double t1 = diagnostics::arrival_time(g.t, g.P[0], 1.0);
  const double t2 = diagnostics::arrival_time(g.t, g.P[1], 1.0);
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, t1);
  const auto pbx = materials::pbx9404_explosive(materials::EnergyForm::standard,
                                                materials::LowDensityCorrection::power);
  const auto kapton = materials::kapton(materials::EnergyForm::standard);
  const double e0 = materials::energy_at_pressure(pbx.eos.unreacted, pbx.rho0, 0.0);
  auto P_k = [&](double rho, double e) { return materials::state(kapton, rho, e).P; };
  auto P_x = [&](double rho, double e) { return materials::mixture_pressure(pbx.eos, rho, e, 0.0); };
  const auto m = materials::impedance_match(P_k, kapton.rho0, 0.0, P_x, pbx.rho0, e0, 3.0);
  const double speed = 0.1 / (t2 - t1);
  std::printf("PBX 9404: shock %.4f mm/us against the Hugoniot's %.4f (P = %.2f GPa)\n", speed,
              m.target.Us, m.target.P);
  EXPECT_NEAR(speed, m.target.Us, 0.03 * m.target.Us);
}

// The summary echoes the explosive, and the reaction uses its own F0max (0.3), not the HNS-IV
// presets, unless the deck sets one.
TEST(MaterialTable, AnExplosiveKeepsItsSourcesF0max) {
  const auto deck = deck::Deck::load(std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_pbx9404.toml");
  EXPECT_EQ(flyer_scene_materials(make_config(deck))[kPelletMaterial].burn->F0max, 0.3);
  const auto set = deck::Deck::load(std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_pbx9404.toml",
                                    {"reaction.F0max=0.2"});
  EXPECT_EQ(flyer_scene_materials(make_config(set))[kPelletMaterial].burn->F0max, 0.2);
  const auto hns = deck::Deck::load(std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_reactive.toml");
  EXPECT_EQ(flyer_scene_materials(make_config(hns))[kPelletMaterial].burn->F0max, 0.08);
}

// derive() gives each particle its material's state function, bit for bit.
TEST(MaterialTable, DeriveIsTheMaterialsStateFunction) {
  MaterialsConfig mc;
  MaterialTable t;
  t.add(kapton_material(mc, false, 0.0));
  t.add(explosive_material("pbx9501", mc, std::nullopt));
  t.add(ideal_gas_material(1.4));
  sph::ParticleSet<1> p;
  p.resize(3);
  p.n_real = 3;
  const double rho[3] = {1.5, 1.9, 0.7}, e[3] = {0.1, 0.2, 2.0};
  for (int a = 0; a < 3; ++a) {
    p.material[a] = a;
    p.rho[a] = rho[a];
    p.e[a] = e[a];
  }
  t.derive(p);
  EXPECT_EQ(p.P[0], materials::state(std::get<materials::MieGruneisen>(t[0].eos), rho[0], e[0]).P);
  EXPECT_EQ(p.P[1], materials::mixture_state(*t[1].explosive(), rho[1], e[1], 0.0).P);
  EXPECT_EQ(p.P[2], materials::state(materials::IdealGas{1.4}, rho[2], e[2]).P);
  EXPECT_THROW(explosive_material("petn", mc, std::nullopt), std::invalid_argument);
}

}  // namespace

