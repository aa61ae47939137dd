#include "src/deck/config.hpp"

#include <fmt/format.h>

namespace ignis {

double F0max_preset(const std::string& preset, double d) {
  if (preset == "table_2_2") return 0.08;
  if (preset == "tarver_thin") return 0.18;
  if (preset == "d25") return 0.13;
  if (preset == "d12_5") return 0.21;
  // by_thickness: the calibration of the nearest thickness (12.5, 25, and 50 um or more).
  return d < 0.01875 ? 0.21 : d < 0.0375 ? 0.13 : 0.08;
}

RunConfig make_config(const deck::Deck& d) {
  RunConfig c;
  auto& s = c.scene;
  s.thickness = d.number("flyer.thickness_um") * 1e-3;
  s.velocity = d.number("flyer.velocity_km_s");  // 1 km/s = 1 mm/us
  s.pellet_length = d.number("pellet.length_mm");
  s.dx = s.thickness / d.number("resolution.d_over_dx");
  s.h_over_dx = d.number("resolution.h_over_dx");
  s.pellet_zero_pressure = d.string("pellet.initial_state") == "zero_pressure";

  using materials::LowDensityCorrection;
  c.materials.form = d.string("eos.energy_form") == "literal" ? materials::EnergyForm::literal
                                                               : materials::EnergyForm::standard;
  const std::string& low = d.string("eos.low_density");
  c.materials.low_density = low == "power"         ? LowDensityCorrection::power
                            : low == "exponential" ? LowDensityCorrection::exponential
                                                   : LowDensityCorrection::none;
  c.materials.mu_L = d.number("eos.mu_L");
  c.materials.kapton_linear_expansion = d.string("eos.kapton_expansion") == "linear";

  auto& rx = c.reaction;
  rx.enabled = d.boolean("reaction.enabled");
  rx.F0max = d.has("reaction.F0max") ? d.number("reaction.F0max")
                                     : F0max_preset(d.string("reaction.F0max_preset"), s.thickness);
  rx.substeps_max = static_cast<int>(d.integer("reaction.substeps_max"));
  rx.land_on_F0max = d.string("reaction.F0max_crossing") == "land";
  rx.smoothing = d.boolean("reaction.smoothing");
  rx.L0 = d.number("reaction.L0_mm");

  auto& dis = c.sph.dissipation;
  dis.variable = d.string("dissipation.mode") == "variable";
  dis.A = dis.A_u = d.number("dissipation.amplitude");
  dis.alpha_min = d.number("dissipation.alpha_min");
  dis.alpha_max = d.number("dissipation.alpha_max");
  dis.lambda_min = d.number("dissipation.lambda_min");
  dis.lambda_max = d.number("dissipation.lambda_max");
  dis.decay_C = d.number("dissipation.decay_C");
  dis.epsilon = d.number("dissipation.epsilon");
  if (dis.alpha_min > dis.alpha_max)
    throw deck::DeckError(fmt::format("{}: key 'dissipation.alpha_min': expected <= "
                                      "dissipation.alpha_max ({:g}), got {:g}",
                                      d.source(), dis.alpha_max, dis.alpha_min));
  if (dis.lambda_min > dis.lambda_max)
    throw deck::DeckError(fmt::format("{}: key 'dissipation.lambda_min': expected <= "
                                      "dissipation.lambda_max ({:g}), got {:g}",
                                      d.source(), dis.lambda_max, dis.lambda_min));
  c.static_alpha = d.number("dissipation.alpha");
  c.sph.xsph_chi = d.number("sph.xsph_chi");
  c.sph.contact_no_tension = d.string("sph.contact") == "no_tension";
  c.cfl = d.number("sph.cfl");

  c.t_end = d.number("time.end_us");
  c.min_dt_ratio = d.number("time.min_dt_ratio");
  c.max_steps = d.integer("time.max_steps");

  c.gauge_depths = d.numbers("gauges.positions_mm");
  for (double g : c.gauge_depths)
    if (g > s.pellet_length)
      throw deck::DeckError(fmt::format(
          "{}: key 'gauges.positions_mm': expected depths within the pellet (<= "
          "pellet.length_mm = {:g}), got {:g}",
          d.source(), s.pellet_length, g));
  c.gauge_interval = d.number("gauges.interval_ns") * 1e-3;
  c.gauges_follow_material = d.string("gauges.frame") == "material";
  c.snapshots = d.boolean("output.snapshots");
  c.snapshot_interval = d.number("output.snapshot_interval_us");
  c.progress_interval_s = d.number("output.progress_interval_s");
  c.threads = static_cast<int>(d.integer("threads"));
  if (c.threads != 1)
    throw deck::DeckError(fmt::format("{}: key 'threads': expected 1 for the 1D scene (its pair "
                                      "loop runs on one thread), got {}",
                                      d.source(), c.threads));
  return c;
}

}  // namespace ignis
