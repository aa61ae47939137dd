#include "src/deck/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "src/materials/strength.hpp"

namespace ignis {

double F0max_preset(const std::string& preset, double d) {
  if (preset == "table_2_2") return 0.08;
  if (preset == "tarver_thin") return 0.18;
  if (preset == "d25") return 0.13;
  if (preset == "d12_5") return 0.21;
  // by_thickness: the calibration of the nearest thickness (12.5, 25, and 50 um or more).
  return d < 0.01875 ? 0.21 : d < 0.0375 ? 0.13 : 0.08;
}

namespace {

[[noreturn]] void bad(const deck::Deck& d, const std::string& key, const std::string& expected,
                      const std::string& got) {
  throw deck::DeckError(fmt::format("{}: key '{}': expected {}, got {}", d.source(), key,
                                    expected, got));
}

// The transverse geometry of 2D and 3D scenes, and the keys that only they may set.
void read_geometry(const deck::Deck& d, FlyerSceneConfig& s) {
  const std::string& kind = d.string("scene.kind");
  s.dimension = kind == "flyer_1d" ? 1 : kind == "flyer_2d" ? 2 : 3;
  s.periodic = d.string("domain.transverse") == "periodic";
  s.flyer_strength = d.string("flyer.strength") == "kapton_dupont";
  s.flyer_spall = d.has("flyer.spall_GPa") ? d.number("flyer.spall_GPa")
                  : s.flyer_strength      ? materials::kapton_strength().Y_max
                                          : 0.0;
  const std::string& sym = d.string("domain.symmetry");
  if (s.dimension == 1) {
    for (const char* key : {"flyer.width_um", "flyer.radius_um", "pellet.width_mm"})
      if (d.has(key)) bad(d, key, "no value in a 1D scene (scene.kind = flyer_1d)", "a value");
    if (sym != "auto" && sym != "full") bad(d, "domain.symmetry", "auto or full in 1D", sym);
    if (s.periodic) bad(d, "domain.transverse", "free in 1D (it has no transverse direction)", "periodic");
    return;
  }
  if (!d.has("pellet.width_mm"))
    bad(d, "pellet.width_mm", "the pellet's width (mm) in a 2D or 3D scene", "nothing");
  s.pellet_width = d.number("pellet.width_mm");
  if (s.periodic) {
    if (d.has("flyer.width_um") && std::abs(d.number("flyer.width_um") * 1e-3 - s.pellet_width) > 1e-12)
      bad(d, "flyer.width_um", "no value or pellet.width_mm with periodic transverse boundaries",
          fmt::format("{:g}", d.number("flyer.width_um")));
    if (sym != "auto" && sym != "full")
      bad(d, "domain.symmetry", "auto or full with periodic transverse boundaries", sym);
    s.width = s.pellet_width;
    s.symmetry = Symmetry::full;
  } else {
    if (!d.has("flyer.width_um"))
      bad(d, "flyer.width_um", "the flyer's width (um) in a 2D or 3D scene", "nothing");
    s.width = d.number("flyer.width_um") * 1e-3;
    if (s.width > s.pellet_width)
      bad(d, "flyer.width_um", fmt::format("at most pellet.width_mm = {:g} mm", s.pellet_width),
          fmt::format("{:g} um", s.width * 1e3));
    s.symmetry = sym == "full" ? Symmetry::full
                 : sym == "half" || (sym == "auto" && s.dimension == 2) ? Symmetry::half
                                                                         : Symmetry::quarter;
    if (s.symmetry == Symmetry::quarter && s.dimension == 2)
      bad(d, "domain.symmetry", "full or half in 2D", "quarter");
  }
  if (d.has("flyer.radius_um")) {
    if (s.dimension != 2) bad(d, "flyer.radius_um", "no value outside 2D (curved flyers are 2D)", "a value");
    if (s.periodic) bad(d, "flyer.radius_um", "no value with periodic transverse boundaries", "a value");
    s.radius = d.number("flyer.radius_um") * 1e-3;
    const double half_angle = 0.5 * s.width / s.radius;
    if (half_angle >= 0.5 * 3.141592653589793)
      bad(d, "flyer.radius_um", fmt::format("more than W/pi = {:g} um (the flyer a half circle at most)",
                                            s.width * 1e3 / 3.141592653589793),
          fmt::format("{:g}", s.radius * 1e3));
  }
}

// A verification problem's set-up; the flyer's keys and the reaction have no place in it.
void read_gas(const deck::Deck& d, RunConfig& c) {
  auto& s = c.scene;
  const std::string& kind = s.kind;
  s.dimension = kind[kind.size() - 2] - '0';  // sod_1d, ..., sedov_3d
  for (const char* key : {"flyer.thickness_um", "flyer.velocity_km_s", "flyer.width_um",
                          "flyer.radius_um", "pellet.width_mm"})
    if (d.has(key)) bad(d, key, fmt::format("no value in a {} scene", kind), "a value");
  if (d.boolean("reaction.enabled")) bad(d, "reaction.enabled", fmt::format("false in a {} scene (an ideal gas does not burn)", kind), "true");
  c.gas.dx = d.number("gas.dx");
  c.gas.right_spacing_ratio = d.number("gas.right_spacing_ratio");
  c.gas.layers = static_cast<int>(d.integer("gas.layers"));
  c.gas.octant = d.string("gas.domain") == "octant";
  s.dx = c.gas.dx;
}

// resolution.mode and the keys of its regularisations, each refused where the mode has no
// use for it.
void read_resolution_mode(const deck::Deck& d, RunConfig& c) {
  using R = RunConfig::Resolution;
  const std::string& chosen = d.string("resolution.mode");
  // auto: ahead wherever it applies (bench/RESULTS.md, section 6.1.1 in all five modes), on
  // one rank or several alike (the same answers to round-off).
  const bool periodic = d.string("domain.transverse") == "periodic";
  const bool coarse = !is_gas_scene(c.scene.kind) && d.number("resolution.d_over_dx") < 2;
  const std::string mode =
      chosen != "auto" ? chosen : is_gas_scene(c.scene.kind) || periodic || coarse ? "standard" : "ahead";
  const std::string label = chosen == "auto" ? fmt::format("\"auto\" ({} here)", mode) : "\"" + mode + "\"";
  c.resolution = mode == "uniform" ? R::uniform
                 : mode == "zoned" ? R::zoned
                 : mode == "grid"  ? R::grid
                 : mode == "ahead" ? R::ahead
                                   : R::standard;
  const bool repeated = c.resolution == R::uniform || c.resolution == R::grid || c.resolution == R::ahead;
  const bool zoning = c.resolution == R::zoned || c.resolution == R::grid || c.resolution == R::ahead;
  auto only_with = [&](const char* key, bool used, const char* modes) {
    if (d.has(key) && !used)
      bad(d, key, fmt::format("no value with resolution.mode = {} (it applies to {})", label, modes), "a value");
  };
  only_with("resolution.regularise_every", repeated, "uniform, grid and ahead");
  for (const char* key : {"resolution.shock_indicator", "resolution.burn_gradient", "resolution.lead_factor"})
    only_with(key, c.resolution == R::grid || c.resolution == R::ahead, "grid and ahead");
  only_with("resolution.coarsen_burnt", c.resolution == R::ahead, "ahead");
  for (const char* key : {"resolution.base_d_over_dx", "resolution.quiet_pressure_GPa",
                          "resolution.burn_low", "resolution.burn_high"})
    only_with(key, zoning, "zoned, grid and ahead");
  c.regularise_every = repeated ? (d.has("resolution.regularise_every") ? d.integer("resolution.regularise_every") : 50) : 0;
  if (!zoning) return;
  if (is_gas_scene(c.scene.kind)) bad(d, "resolution.mode", "standard or uniform in a gas scene", "\"" + mode + "\"");
  if (c.resolution == R::zoned && c.scene.dimension == 1)
    bad(d, "resolution.mode", "a 2D or 3D scene for \"zoned\" (its zone is across the flyer's width)", "scene.kind = \"flyer_1d\"");
  const double fine = d.number("resolution.d_over_dx");
  const double base = d.has("resolution.base_d_over_dx") ? d.number("resolution.base_d_over_dx")
                     : c.resolution == R::zoned                ? fine / 4
                                                               : fine / (fine >= 8 ? 8 : fine >= 4 ? 4 : 2);
  const double ratio = std::log2(fine / base);
  if (!(ratio >= 1 && std::abs(ratio - std::round(ratio)) < 1e-9 && ratio <= 12))
    bad(d, "resolution.base_d_over_dx",
        fmt::format("resolution.d_over_dx ({:g}) over a power of 2 between 2 and 4096", fine), fmt::format("{:g}", base));
  c.levels = static_cast<int>(std::lround(ratio));
  auto number_or = [&d](const char* key, double fallback) { return d.has(key) ? d.number(key) : fallback; };
  c.quiet_pressure = number_or("resolution.quiet_pressure_GPa", 0.0);
  c.shock_indicator = number_or("resolution.shock_indicator", 0.0);
  c.lead_factor = number_or("resolution.lead_factor", 1.5);
  c.burn_gradient = number_or("resolution.burn_gradient", 0.0);
  c.coarsen_burnt = d.has("resolution.coarsen_burnt") && d.boolean("resolution.coarsen_burnt");
  c.burn_low = number_or("resolution.burn_low", 1e-4);
  c.burn_high = number_or("resolution.burn_high", 0.99);
  if (!(c.burn_low < c.burn_high))
    bad(d, "resolution.burn_high", fmt::format("above resolution.burn_low ({:g})", c.burn_low), fmt::format("{:g}", c.burn_high));
}

// domain.inflow and domain.outflow, and the keys that only they use.
void read_open_domain(const deck::Deck& d, RunConfig& c) {
  using O = RunConfig::OpenDomain;
  auto& o = c.domain;
  const std::string& inflow = d.string("domain.inflow");
  const std::string& outflow = d.string("domain.outflow");
  o.inflow = inflow == "tracked" ? O::Inflow::tracked : inflow == "prescribed" ? O::Inflow::prescribed : O::Inflow::off;
  o.outflow = outflow == "behind_inflow" ? O::Outflow::behind_inflow
              : outflow == "behind_front" ? O::Outflow::behind_front
                                          : O::Outflow::off;
  auto only_with = [&d](const char* key, bool used, const std::string& when) {
    if (d.has(key) && !used) bad(d, key, "no value unless " + when, "a value");
  };
  only_with("domain.inflow_speed_km_s", o.inflow == O::Inflow::prescribed, "domain.inflow = \"prescribed\"");
  only_with("domain.lead_um", o.inflow != O::Inflow::off, "domain.inflow is tracked or prescribed");
  only_with("domain.outflow_distance_um", o.outflow != O::Outflow::off, "domain.outflow is set");
  if (!o.active()) return;
  if (is_gas_scene(c.scene.kind))
    bad(d, o.inflow != O::Inflow::off ? "domain.inflow" : "domain.outflow", "\"off\" in a gas scene (the open boundaries are the pellet's)",
        "\"" + (o.inflow != O::Inflow::off ? inflow : outflow) + "\"");
  if (o.outflow == O::Outflow::behind_inflow && o.inflow == O::Inflow::off)
    bad(d, "domain.outflow", "behind_front or off without an inflow boundary (domain.inflow = \"off\")", "\"behind_inflow\"");
  if (o.inflow == O::Inflow::prescribed) {
    if (!d.has("domain.inflow_speed_km_s"))
      bad(d, "domain.inflow_speed_km_s", "a speed (km/s) with domain.inflow = \"prescribed\"", "none (missing)");
    o.speed = d.number("domain.inflow_speed_km_s");
  }
  o.lead = d.has("domain.lead_um") ? d.number("domain.lead_um") * 1e-3 : 0.0;
  o.front_threshold = d.number("domain.front_threshold");
  if (d.has("domain.outflow_distance_um")) o.outflow_distance = d.number("domain.outflow_distance_um") * 1e-3;
}

}  // namespace

RunConfig make_config(const deck::Deck& d) {
  RunConfig c;
  auto& s = c.scene;
  s.kind = d.string("scene.kind");
  s.pellet_length = d.number("pellet.length_mm");
  if (is_gas_scene(s.kind)) {
    read_gas(d, c);
  } else {
    for (const char* key : {"flyer.thickness_um", "flyer.velocity_km_s"})
      if (!d.has(key)) bad(d, key, fmt::format("a value in a flyer scene ({})", d.string("scene.kind")), "none (missing)");
    s.thickness = d.number("flyer.thickness_um") * 1e-3;
    s.velocity = d.number("flyer.velocity_km_s");  // 1 km/s = 1 mm/us
    s.dx = s.thickness / d.number("resolution.d_over_dx");
    s.pellet_zero_pressure = d.string("pellet.initial_state") == "zero_pressure";
    s.pellet_material = d.string("pellet.material");
    read_geometry(d, s);
  }
  s.h_over_dx = d.number("resolution.h_over_dx");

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
  rx.F0max_explicit = d.has("reaction.F0max");
  rx.F0max = d.has("reaction.F0max") ? d.number("reaction.F0max")
                                     : F0max_preset(d.string("reaction.F0max_preset"), s.thickness);
  rx.substeps_max = static_cast<int>(d.integer("reaction.substeps_max"));
  rx.land_on_F0max = d.string("reaction.F0max_crossing") == "land";
  rx.smoothing = d.boolean("reaction.smoothing");
  rx.L0 = d.number("reaction.L0_mm");
  rx.detonation = d.string("reaction.detonation") == "front" ? DetonationRule::front
                                                             : DetonationRule::first_burnt;
  rx.front.P_front = d.number("reaction.front_P_GPa");
  rx.front.speed_fraction = d.number("reaction.front_speed_fraction");
  rx.front.window = std::max(d.number("reaction.front_window_mm"),
                             d.number("reaction.front_window_spacings") * s.dx);
  rx.front.sustain = d.number("reaction.front_sustain_mm");
  if (d.has("reaction.front_pressure_fraction"))
    rx.front.pressure_fraction = d.number("reaction.front_pressure_fraction");
  rx.stop_at_detonation = d.boolean("reaction.stop_at_detonation");

  auto& dis = c.sph.dissipation;
  const std::string mode = d.string("dissipation.mode");
  dis.mode = mode == "variable"  ? sph::Switch::variable
             : mode == "static" ? sph::Switch::fixed
                                : sph::Switch::cullen_dehnen;
  dis.conduction = d.number("dissipation.conduction");
  dis.reconstruct = d.string("dissipation.reconstruction") == "van_leer";
  const std::string expansion = d.string("dissipation.expansion");
  dis.expansion = expansion == "products" ? sph::DissipationParams::Expansion::products
                  : expansion == "all"   ? sph::DissipationParams::Expansion::all
                                         : sph::DissipationParams::Expansion::none;
  dis.A = dis.A_u = d.number("dissipation.amplitude");
  dis.alpha_min = d.number("dissipation.alpha_min");
  dis.alpha_max = d.number("dissipation.alpha_max");
  dis.lambda_min = d.number("dissipation.lambda_min");
  dis.lambda_max = d.number("dissipation.lambda_max");
  dis.decay_C = d.number("dissipation.decay_C");
  dis.epsilon = d.number("dissipation.epsilon");
  dis.beta_ratio = d.number("dissipation.beta_ratio");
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
  // A 1D column has no edges to splash around, and its constant h lets a shocked lattice
  // reach half the rest spacing: the core is for 2D and 3D.
  c.sph.core.enabled = d.boolean("sph.contact_core") && s.dimension > 1;
  c.sph.skip_rest = d.boolean("sph.skip_rest");
  c.sph.own_work = d.string("sph.work_split") == "own";
  c.sph.moment_correction = d.boolean("sph.moment_correction");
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
  // Each gauge is a column P_<depth>mm of gauges.csv with the depth at 6 significant digits
  // (src/diagnostics/gauges.cpp): two depths of one name would make a file that `compare`
  // refuses, so the deck refuses them first.
  for (std::size_t i = 0; i < c.gauge_depths.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double a = c.gauge_depths[j], b = c.gauge_depths[i];
      if (fmt::format("{:g}", a) != fmt::format("{:g}", b)) continue;
      throw deck::DeckError(
          a == b ? fmt::format("{}: key 'gauges.positions_mm': expected distinct depths, got "
                               "{:g} twice (entries {} and {})",
                               d.source(), a, j + 1, i + 1)
                 : fmt::format("{}: key 'gauges.positions_mm': expected distinct depths, got "
                               "{:.17g} and {:.17g} (entries {} and {}), which share the "
                               "gauge column P_{:g}mm",
                               d.source(), a, b, j + 1, i + 1, a));
    }
  c.gauge_interval = d.number("gauges.interval_ns") * 1e-3;
  c.gauges_follow_material = d.string("gauges.frame") == "material";
  c.snapshots = d.boolean("output.snapshots");
  c.snapshot_interval = d.number("output.snapshot_interval_us");
  c.progress_interval_s = d.number("output.progress_interval_s");
  c.checkpoint_interval_s = d.number("output.checkpoint_interval_s");
  read_resolution_mode(d, c);
  // Quiet material coarsened in motion puts seams of resolution into the flow.
  c.sph.moment_by_side = d.has("sph.moment_by_side") ? d.boolean("sph.moment_by_side")
                                                     : c.coarsen_burnt || c.quiet_pressure > 0;
  read_open_domain(d, c);
  c.threads = static_cast<int>(d.integer("threads"));
  c.parallel.imbalance = d.number("parallel.imbalance");
  c.parallel.migrate_every = d.integer("parallel.migrate_every");
  c.parallel.weight_at_rest = d.number("parallel.weight_at_rest");
  c.parallel.weight_burning = d.number("parallel.weight_burning");
  c.sph.tensile.enabled = d.boolean("sph.tensile_correction");
  c.sph.tensile.epsilon = d.number("sph.tensile_epsilon");
  c.sph.tensile.exponent = d.number("sph.tensile_exponent");
  c.sph.tensile.h_over_dx = s.h_over_dx;
  // Gas problems follow the density in 1D too: with constant h, Sod's left star state comes
  // out wrong (p = 0.43 against 0.303 in 2D).
  const std::string& smoothing = d.string("resolution.smoothing_length");
  // auto: the spacing rule where the gas expands along one axis (Sod's tube in 2D and 3D);
  // Sedov's shell, compressed radially, is sharper with the density's smaller h (L1(rho)
  // 0.109 against 0.121 at dx = 1/30, bench/RESULTS.md).
  const bool sod = s.kind.rfind("sod", 0) == 0;
  const bool spacing = smoothing == "spacing" || (smoothing == "auto" && s.dimension > 1 && sod);
  if (spacing || smoothing == "density" ||
      (smoothing == "auto" && (s.dimension > 1 || is_gas_scene(s.kind)))) {
    c.sph.h_eta = s.h_over_dx;
    c.sph.h_follows_spacing = spacing && s.dimension > 1;
    const double largest_dx = is_gas_scene(s.kind) ? s.dx * std::max(1.0, c.gas.right_spacing_ratio)
                                                   : s.dx * std::ldexp(1.0, c.levels);
    const double ratio = d.has("resolution.h_max_ratio") ? d.number("resolution.h_max_ratio")
                         : !is_gas_scene(s.kind) ? 2.0
                         : s.dimension == 1      ? 4.0
                         : spacing               ? 3.0
                                                 : 2.0;
    c.sph.h_max = ratio * s.h_over_dx * largest_dx;
  }
  if (d.has("time.first_dt_us")) c.first_dt = d.number("time.first_dt_us");
  if (d.has("time.dt_growth")) c.dt_growth = d.number("time.dt_growth");
  return c;
}

}  // namespace ignis
