#include "src/deck/schema.hpp"

#include <fmt/format.h>

namespace ignis::deck {
namespace {

KeySpec num(std::string key, double fallback, double min, double max, std::string doc,
            bool min_exclusive = false) {
  return {std::move(key), Type::number, Value{fallback}, false, min, max, min_exclusive, {},
          std::move(doc)};
}
KeySpec integer(std::string key, long fallback, double min, double max, std::string doc) {
  return {std::move(key), Type::integer, Value{fallback}, false, min, max, false, {},
          std::move(doc)};
}
KeySpec choice(std::string key, std::string fallback, std::vector<std::string> choices,
               std::string doc) {
  return {std::move(key), Type::string, Value{std::move(fallback)}, false, 0, 0, false,
          std::move(choices), std::move(doc)};
}
KeySpec boolean(std::string key, bool fallback, std::string doc) {
  return {std::move(key), Type::boolean, Value{fallback}, false, 0, 0, false, {}, std::move(doc)};
}

std::vector<KeySpec> make_schema() {
  constexpr double inf = 1e300;
  std::vector<KeySpec> s;
  s.push_back(choice("scene.kind", "flyer_1d",
                     {"flyer_1d", "flyer_2d", "flyer_3d", "sod_1d", "sod_2d", "sod_3d", "sedov_3d"},
                     "the scene: a flyer on a pellet in 1D (plane, infinite width), 2D (plane "
                     "strain, flyer d x W) or 3D (flyer d x W x W); or a verification problem "
                     "with an exact solution, in its own dimensionless units (time.end_us is "
                     "then the problem's time): Sod's shock tube (gamma = 1.4, on [-1, 1], a "
                     "periodic slab in 2D/3D) or the Sedov-Taylor blast of SPH-EXA's test "
                     "(gamma = 5/3, E = 1); tools/verify_gas.py scores the run"));
  s.push_back(integer("threads", 1, 1, 1024, "OpenMP threads for the particle and pair loops"));
  s.push_back(num("parallel.imbalance", 0.1, 0, 10,
                  "a distributed run (mpirun/srun, 2D and 3D) repartitions when its heaviest rank "
                  "carries more than 1 + this times the mean weight (parallel.weight_*)"));
  s.push_back(num("parallel.weight_at_rest", 0.4, 0, 100,
                  "what a particle still at rest weighs in a distributed run's split, against 1 "
                  "for a moving one: the share of a step's work it costs while sph.skip_rest "
                  "skips its rates (measured 0.34-0.43; 1 when sph.skip_rest = false)", true));
  s.push_back(num("parallel.weight_burning", 2.0, 0, 100,
                  "what a burning particle (0 < F < 1) weighs in a distributed run's split, "
                  "against 1 for a moving inert one: its mixture state and I&G sub-steps (measured 2.2)", true));
  s.push_back(integer("parallel.migrate_every", 100, 1, 1000000,
                      "a distributed run hands particles to their owners at most this many steps "
                      "apart (sooner when one would stray past the halo's skin)"));
  s.push_back(choice("domain.symmetry", "auto", {"auto", "full", "half", "quarter"},
                     "symmetry planes through the flyer's axis (mirror ghosts): half (y = 0), "
                     "quarter (y = 0 and z = 0, 3D), full (none); auto: half in 2D, quarter "
                     "in 3D"));
  s.push_back(choice("domain.transverse", "free", {"free", "periodic"},
                     "the transverse boundaries: free surfaces, or periodic (flyer and pellet "
                     "both as wide as pellet.width_mm: a 2D/3D slice of the 1D problem)"));

  s.push_back(choice("domain.inflow", "off", {"off", "tracked", "prescribed"},
                     "open boundaries on the pellet's far face and (2D/3D) its lateral faces, "
                     "section 6.2: the pellet beyond them exists only as its rest state and "
                     "enters through a held buffer; tracked: they keep domain.lead_um ahead of "
                     "the shock front found each step; prescribed: they start domain.lead_um "
                     "ahead of the impact face and the flyer's edge and move at "
                     "domain.inflow_speed_km_s; off: the whole pellet is simulated"));
  s.push_back({"domain.inflow_speed_km_s", Type::number, std::nullopt, false, 0, 20, true, {},
               "the prescribed inflow boundaries' speed (km/s); required with domain.inflow = "
               "prescribed"});
  s.push_back({"domain.lead_um", Type::number, std::nullopt, false, 0, 1e5, true, {},
               "how far the inflow boundaries stay ahead of the front (um); unset: 6 h, the "
               "kernel's reach (2 h) of the front's toe, of the buffer and of the travel "
               "between updates"});
  s.push_back(num("domain.front_threshold", 0.01, 0, 10,
                  "the shock front: the foremost pellet particle whose compression -h div v / "
                  "c exceeds this (with domain.inflow = tracked or domain.outflow = "
                  "behind_front)", true));
  s.push_back(choice("domain.outflow", "off", {"off", "behind_inflow", "behind_front"},
                     "an outflow boundary across the flight axis, domain.outflow_distance_um "
                     "behind the inflow boundary (the report's) or behind the tracked front: "
                     "material behind it is held in its state (its pressure stays) and removed "
                     "once a buffer deep"));
  s.push_back({"domain.outflow_distance_um", Type::number, std::nullopt, false, 0, 1e5, true, {},
               "the outflow boundary's distance behind the inflow boundary or the front (um); "
               "unset: 800, the report's"});

  s.push_back(choice("flyer.material", "kapton", {"kapton"}, "flyer material"));
  s.push_back({"flyer.thickness_um", Type::number, std::nullopt, false, 0, 1e5, true, {},
               "flyer thickness d (um); required in a flyer scene"});
  s.push_back({"flyer.velocity_km_s", Type::number, std::nullopt, false, 0, 20, true, {},
               "impact velocity v_f (km/s); required in a flyer scene"});
  s.push_back({"flyer.width_um", Type::number, std::nullopt, false, 0, 1e6, true, {},
               "flyer width W (um), 2D and 3D with free transverse boundaries"});
  s.push_back({"flyer.radius_um", Type::number, std::nullopt, false, 0, 1e6, true, {},
               "radius of curvature of a curved flyer's mid-surface (um, 2D; section 6.3): "
               "the flyer bulges toward the pellet with the thickness and mass of the flat one"});
  s.push_back(choice("flyer.strength", "none", {"none", "kapton_dupont"},
                     "flyer strength: none (hydrodynamic), or elastic-plastic Kapton fitted to "
                     "DuPont's tensile curve (docs/strength.md)"));
  s.push_back({"flyer.spall_GPa", Type::number, std::nullopt, false, 0, 1e3, false, {},
               "the flyer's spall strength: Kapton torn beyond P = -spall_GPa has failed and "
               "carries no tension or shear from then on; default 0.231 (DuPont's ultimate "
               "tensile strength) with flyer.strength = kapton_dupont, unlimited without"});
  s.push_back(choice("pellet.material", "hns4", {"hns4", "pbx9501", "pbx9404"},
                     "pellet explosive: HNS-IV (rho0 = 1.6, the report's Tables 2.1-2.2), PBX 9501 "
                     "(1.838, Tarver et al. UCRL-JC-141967) or PBX 9404 (1.842, Murphy et al. 1993); "
                     "src/materials/explosives.hpp cites every parameter"));
  s.push_back(num("pellet.length_mm", 2.0, 0, 1e3, "pellet length along the flyer's path (mm)",
                  true));
  s.push_back({"pellet.width_mm", Type::number, std::nullopt, false, 0, 1e3, true, {},
               "pellet width (diameter) across the flyer's path (mm), 2D and 3D"});
  s.push_back(choice("pellet.initial_state", "zero_pressure", {"zero_pressure", "zero_energy"},
                     "rest state of the pellet: e0 with P(rho0, e0) = 0, or e = 0 "
                     "(P = -0.084 GPa with Table 2.1)"));

  s.push_back(num("resolution.d_over_dx", 40, 1, 1e6,
                  "flyer thickness over the initial particle spacing d/Delta", false));
  s.push_back(num("resolution.h_over_dx", 1.5, 0.5, 4,
                  "smoothing length over spacing (the report's 1.5; in 1D sph.moment_correction "
                  "keeps waves at c there)"));
  s.push_back(choice("resolution.smoothing_length", "auto", {"auto", "constant", "density", "spacing"},
                     "constant: every particle keeps h (the report's 1D runs); density: h = "
                     "h_over_dx (m/rho)^(1/D) follows compression (standard SPH, the report's 2D "
                     "solution a); spacing: h follows the largest principal spacing, the density's "
                     "h times the stretch of the flow since t = 0 (2D and 3D; as density in 1D); "
                     "auto: constant in 1D flyer scenes, spacing in Sod's tube in 2D and 3D (gas "
                     "expanding along one axis), density elsewhere"));
  s.push_back(choice("resolution.mode", "auto", {"auto", "standard", "uniform", "zoned", "grid", "ahead"},
                     "section 6.1.1's solutions, or auto: ahead in flyer scenes (the same answers "
                     "as standard at half the particle-steps, bench/RESULTS.md), standard in gas "
                     "scenes, across periodic boundaries and below d/Delta = 2; standard SPH (a: "
                     "nothing of the grid is built); "
                     "uniform (b: back onto the initial lattice every N steps); zoned (c: once, "
                     "a fine zone twice the flyer width across, coarser outside, 2D/3D); grid "
                     "(d: every N steps, every particle remapped on the forest with PETSc's h "
                     "field); ahead (e: every N steps, only pristine material ahead of the "
                     "shock refined and quiet material coarsened; nothing shocked or burning is "
                     "remapped unless resolution.quiet_pressure_GPa releases it). zoned, grid and ahead are fine at resolution.d_over_dx and "
                     "coarse at resolution.base_d_over_dx"));
  s.push_back({"resolution.regularise_every", Type::integer, std::nullopt, false, 1, 1e9, false, {},
               "steps between regularisations in the modes uniform, grid and ahead (unset: "
               "50); mass, momentum, total energy and m F are conserved to round-off"});
  s.push_back({"resolution.base_d_over_dx", Type::number, std::nullopt, false, 1, 1e6, false, {},
               "zoned, grid, ahead: the coarsest d/Delta, resolution.d_over_dx over a power of "
               "2 (unset: resolution.d_over_dx / 8, or / 4, / 2 where d/Delta < 8, < 4; zoned: / 4)"});
  s.push_back({"resolution.quiet_pressure_GPa", Type::number, std::nullopt, false, 0, 1e3, false, {},
               "grid, ahead: explosive not fully burnt, below this pressure in magnitude and "
               "not compressing, is released (quiet: it may be coarsened, and is refined again "
               "only when a wave reaches it, split to its leaf's level; it grows at most G1 P^y, "
               "0.37 /us at 1 GPa); the flyer never is; unset: 0, none is (bench/RESULTS.md: at "
               "1 and 2 GPa section 6.1.1 takes 1.4 and 2.4 % fewer particle-steps)"});
  s.push_back({"resolution.shock_indicator", Type::number, std::nullopt, false, 0, 100, true, {},
               "grid, ahead: the shock band: unburnt material seeds the refined band only where "
               "-h div v / c exceeds this (disturbed material below it neither draws the band nor "
               "is quiet); unset: all material neither pristine nor quiet seeds it"});
  s.push_back({"resolution.burn_gradient", Type::number, std::nullopt, false, 0, 100, true, {},
               "grid, ahead: the burn band: material seeds the refined band where |grad F| h "
               "exceeds this (the front, burning or not; a uniformly burning region below it is "
               "disturbed, unless the shock band holds it); unset: where resolution.burn_low < F "
               "< resolution.burn_high"});
  s.push_back({"resolution.lead_factor", Type::number, std::nullopt, false, 0, 100, true, {},
               "grid, ahead: the band reaches into pristine material this many times as far as "
               "each seed's own signal (c + |v|) runs until the next regularisation, plus "
               "h_fine + h_coarse (toward other material, h_fine + h of the next level only); "
               "unset: 1.5"});
  s.push_back({"resolution.coarsen_burnt", Type::boolean, std::nullopt, false, 0, 0, false, {},
               "ahead: true: fully burnt products (F >= resolution.burn_high) are quiet and may be "
               "coarsened, merged by the cells of their initial positions (one rank only); unset "
               "or false: they keep their resolution (coarsened behind a 1D detonation they "
               "carry the Taylor wave within 1-4 % rms of standard SPH at a quarter to a third "
               "of its particle-steps: bench/RESULTS.md)"});
  s.push_back({"resolution.burn_low", Type::number, std::nullopt, false, 0, 1, false, {},
               "grid, ahead: material with F above it is burning (never quiet) until F "
               "reaches resolution.burn_high; unset: 1e-4"});
  s.push_back({"resolution.burn_high", Type::number, std::nullopt, false, 0, 1, false, {},
               "grid, ahead: material with F at or above it is fully burnt (quiet); unset: 0.99"});
  s.push_back({"resolution.h_max_ratio", Type::number, std::nullopt, false, 1.0, 100, false, {},
               "with h following the density: the largest h over the initial h (expanding "
               "material would grow h, and the neighbour search, without bound; unset: 4 in 1D "
               "gas scenes, where Sod's left star gas expands by 2.35, 3 in 2D and 3D ones under "
               "the spacing rule (h grows with the spacing along the tube), else 2: a 2D or 3D "
               "slab's free ends would outgrow its periodic width)"});

  s.push_back(choice("eos.energy_form", "standard", {"standard", "literal"},
                     "energy term: standard (omega rho e, gamma0 rho0 e) or the report's "
                     "literal Eqs. 2.37/2.41 (omega mu rho e, gamma0 rho e)"));
  s.push_back(choice("eos.low_density", "power", {"power", "exponential", "none"},
                     "low-density correction of unreacted HNS-IV: A.16 (k = 1), A.25, or none"));
  s.push_back(choice("eos.kapton_expansion", "linear", {"linear", "eq_2_37"},
                     "Kapton in tension: rho0 C0^2 (rho/rho0 - 1) (hydrocode practice) or "
                     "Eq. 2.37 extended to eta < 0"));
  s.push_back(num("eos.mu_L", 0.85, 0.1, 1.0, "mu_L of the exponential correction (A.25)",
                  true));

  s.push_back(boolean("reaction.enabled", false,
                      "Ignition & Growth burn of the pellet (section 2.5); off: inert pellet"));
  s.push_back({"reaction.F0max", Type::number, std::nullopt, false, 0, 1, true, {},
               "F0max of Eq. 2.52; when set it overrides reaction.F0max_preset"});
  s.push_back(choice("reaction.F0max_preset", "by_thickness",
                     {"by_thickness", "table_2_2", "tarver_thin", "d25", "d12_5"},
                     "F0max: 0.08 (table_2_2), 0.18 (tarver_thin, d < 20 um in Tarver & "
                     "Chidester), 0.13 (d25) or 0.21 (d12_5) of section 5.2; by_thickness "
                     "takes the calibration nearest the flyer's d: 0.21 below 18.75 um, 0.13 "
                     "below 37.5 um, else 0.08"));
  s.push_back(integer("reaction.substeps_max", 1000, 1, 1e6,
                      "N_sub,max of section 4.2; 1 is the reference predictor-corrector (4.1)"));
  s.push_back(choice("reaction.F0max_crossing", "land", {"land", "step_over"},
                     "a burn sub-step crossing F0max ends on it (land) or overshoots it"));
  s.push_back(boolean("reaction.smoothing", false,
                      "burn-ratio smoothing of section 4.3 (the report leaves it off)"));
  s.push_back(boolean("reaction.stop_at_detonation", false,
                      "end the run when the pellet detonates (critical-velocity searches need "
                      "no more; the summary's time is then t_det)"));
  s.push_back(choice("reaction.detonation", "front", {"front", "first_burnt"},
                     "what counts as detonation: the shock front on the axis running at "
                     "front_speed_fraction D_CJ over front_sustain_mm (L_run where it began, "
                     "as a Pop plot measures it), or the report's first particle at F = 1"));
  s.push_back(num("reaction.front_P_GPa", 1.0, 0, 1e3,
                  "front rule: the pressure that marks a particle as shocked (GPa)", true));
  s.push_back(num("reaction.front_speed_fraction", 0.95, 0, 2,
                  "front rule: the fraction of D_CJ the front must run at", true));
  s.push_back(num("reaction.front_window_mm", 0.05, 0, 1e3,
                  "front rule: the depth over which the front's speed is taken (mm)", true));
  s.push_back(num("reaction.front_window_spacings", 20.0, 0, 1e4,
                  "front rule: the window is at least this many particle spacings (a coarse "
                  "detonation's speed pulsates with a period of about 12; docs/physics.md); 0: "
                  "front_window_mm alone"));
  s.push_back(num("reaction.front_sustain_mm", 0.1, 0, 1e3,
                  "front rule: the depth over which the speed must hold (mm)", true));
  s.push_back({"reaction.front_pressure_fraction", Type::number, std::nullopt, false, 0, 10, true, {},
               "front rule: a front carrying this fraction of P_CJ (the largest pressure on the "
               "axis within front_window_mm behind it) counts as running at detonation, as one "
               "at front_speed_fraction D_CJ does (a diverging detonation runs below D_CJ); "
               "unset: the speed alone"});
  s.push_back(num("reaction.L0_mm", 1.0, 0, 1e3, "reference length L0 of f_d (Eq. 5.1, mm)",
                  true));
  s.push_back(choice("dissipation.mode", "static", {"static", "variable", "cullen_dehnen"},
                     "artificial dissipation: static (SAD), the report's variable switches "
                     "(VAD), or Cullen & Dehnen's (2010) switch (alpha at once to its target "
                     "where compression sets in, up to alpha_max; lambda = conduction)"));
  s.push_back(choice("dissipation.reconstruction", "none", {"none", "van_leer"},
                     "the viscosity's velocity jump: the particles' own, or their "
                     "reconstructions at the pair's midpoint, van Leer-limited (Rosswog 2020)"));
  s.push_back(choice("dissipation.expansion", "products", {"none", "products", "all"},
                     "receding pairs: no viscosity (Monaghan's, the report's), or the linear "
                     "term of the acoustic Riemann solver, alpha c (v_ab . r_ab / r), where "
                     "both particles have burnt to F >= 0.9 (products: a detonation then "
                     "runs at D_CJ, docs/physics.md) or everywhere (all)"));
  s.push_back(num("dissipation.conduction", 0.0, 0, 10,
                  "static and cullen_dehnen modes: the artificial conductivity lambda, fixed "
                  "(the report's SAD: lambda = alpha)"));
  s.push_back(num("dissipation.alpha", 1.5, 0, 10, "static mode: alpha"));
  s.push_back(num("dissipation.amplitude", 5.0, 0, 1e3, "variable mode: source amplitude A = A_u"));
  s.push_back(num("dissipation.alpha_min", 0.0, 0, 10, "variable mode: alpha_min"));
  s.push_back(num("dissipation.alpha_max", 1.0, 0, 10, "variable mode: alpha_max", true));
  s.push_back(num("dissipation.lambda_min", 0.0, 0, 10, "variable mode: lambda_min"));
  s.push_back(num("dissipation.lambda_max", 2.0, 0, 10, "variable mode: lambda_max", true));
  s.push_back(num("dissipation.decay_C", 0.1, 0, 10, "variable mode: C of Eq. 2.31", true));
  s.push_back(num("dissipation.beta_ratio", 4.0, 0, 4,
                  "beta / alpha of the viscosity (Eq. 2.27: 2); beyond 4 the step would need "
                  "the viscous limit"));
  s.push_back(num("dissipation.epsilon", 0.1, 0, 1, "epsilon of Eqs. 2.28 and 2.36", true));

  s.push_back(num("sph.xsph_chi", 0.5, 0, 0.5, "XSPH chi of Eq. 2.23"));
  s.push_back(num("sph.cfl", 0.3, 0, 1, "Courant number of the time step", true));
  s.push_back(boolean("sph.tensile_correction", false,
                      "Monaghan's (2000) artificial stress R_ab f^n against the tensile "
                      "instability (the report leaves it off)"));
  s.push_back(num("sph.tensile_epsilon", 0.3, 0, 10, "epsilon of the artificial stress"));
  s.push_back(num("sph.tensile_exponent", 4, 0, 100, "exponent n of f^n", true));
  s.push_back(choice("sph.contact", "no_tension", {"no_tension", "bonded"},
                     "flyer-pellet interface: transmits no tension, or is bonded"));
  s.push_back(choice("sph.work_split", "equal", {"equal", "own"},
                     "how a pair's work heats its two particles: half each (the compatible "
                     "update's equal split), or each its own pressure and stress work with "
                     "the viscous and contact work halved: for material released at a free "
                     "face that reaches c^2 < 0 (docs/physics.md)"));
  s.push_back(boolean("sph.moment_correction", true,
                      "1D: each pair's kernel gradient divided by its lattice moment at the "
                      "particles' own spacing (0.988 at h = 1.5 dx), so that waves run at c "
                      "(docs/physics.md); false: the report's kernel. No effect in 2D and 3D"));
  s.push_back({"sph.moment_by_side", Type::boolean, std::nullopt, false, 0, 0, false, {},
               "1D, with sph.moment_correction: each side of a particle divided by its own half "
               "moment where material fills it: across a seam of resolution the divergence of a "
               "linear flow is off by 7 % at most, not 20 % (spacings 1 : 2; bench/RESULTS.md); unset: true where quiet material "
               "is coarsened in motion (resolution.coarsen_burnt, resolution.quiet_pressure_GPa), "
               "else false"});
  s.push_back(boolean("sph.skip_rest", true,
                      "skip the particles still at rest among neighbours at rest, whose rates "
                      "are exactly zero (the result is bitwise the same; false: compute all)"));
  s.push_back(boolean("sph.contact_core", true,
                      "2D and 3D: a short-range repulsion between particles nearer than half "
                      "their spacing at rest, so that torn material and splash do not "
                      "interpenetrate and pair (docs/physics.md); false: the report's pair "
                      "forces alone"));

  s.push_back(num("time.end_us", 0.4, 0, 1e3, "simulated time (us)", true));
  s.push_back({"time.first_dt_us", Type::number, std::nullopt, false, 0, 1e3, true, {},
               "an upper bound on the first step (us; unset: the CFL step)"});
  s.push_back({"time.dt_growth", Type::number, std::nullopt, false, 1, 1e6, false, {},
               "the largest factor by which the step may grow from one step to the next "
               "(unset: unlimited)"});
  s.push_back(num("gas.dx", 0.01, 0, 0.5, "sod and sedov scenes: the particle spacing (left "
                  "of the interface in Sod; Sedov: 1/dx particles per side of the unit box)", true));
  s.push_back(num("gas.right_spacing_ratio", 1, 0.1, 16, "Sod: the right gas's spacing over "
                  "the left's (8 in 1D or 2 in 3D gives equal masses)"));
  s.push_back(integer("gas.layers", 20, 1, 10000, "Sod in 2D and 3D: the periodic slab's "
                      "width in left spacings (twice the kernel's reach at h_max: under the spacing "
                      "rule h grows 3-fold along the tube)"));
  s.push_back(choice("gas.domain", "octant", {"octant", "box"}, "Sedov: the octant x, y, z >= 0 "
                     "with three symmetry planes, or the periodic box [-0.5, 0.5]^3"));
  s.push_back(num("time.min_dt_ratio", 1e-4, 0, 1,
                  "a step below this fraction of the first step is a collapse and stops the run",
                  true));
  s.push_back(integer("time.max_steps", 100000000, 1, 1e12, "stop with an error after this many steps"));

  KeySpec gauges{"gauges.positions_mm", Type::number_list,
                 Value{std::vector<double>{0.02, 0.3, 0.5, 0.7, 0.9}}, false, 0, inf, false, {},
                 "gauge depths into the pellet from the impact surface (mm)"};
  s.push_back(gauges);
  s.push_back(num("gauges.interval_ns", 0.05, 0, 1e6, "gauge sampling interval (ns)", true));
  s.push_back(choice("gauges.frame", "material", {"material", "space"},
                     "gauges follow the material (Lagrangian) or stay fixed in space"));

  s.push_back(num("output.snapshot_interval_us", 0.05, 0, 1e3,
                  "time between HDF5 snapshots (us); the last state is always written", true));
  s.push_back(num("output.progress_interval_s", 10, 0, 1e6,
                  "seconds between progress lines when output is not a terminal", true));
  s.push_back(boolean("output.snapshots", true, "write HDF5 snapshots with an XDMF series"));
  s.push_back(num("output.checkpoint_interval_s", 600, 0, 1e7,
                  "wall seconds between checkpoints (checkpoint.bin, for ignis run --restart); a "
                  "signal also writes one; 0: only then"));
  return s;
}

}  // namespace

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> s = make_schema();
  return s;
}

const KeySpec* find_key(const std::string& key) {
  for (const auto& k : schema())
    if (k.key == key) return &k;
  return nullptr;
}

std::string type_name(Type t) {
  switch (t) {
    case Type::number: return "a number";
    case Type::integer: return "an integer";
    case Type::boolean: return "true or false";
    case Type::string: return "a string";
    case Type::number_list: return "a list of numbers";
  }
  return "?";
}

std::string expectation(const KeySpec& k) {
  if (k.type == Type::string && !k.choices.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + k.choices[i];
    return s;
  }
  std::string s = type_name(k.type);
  if (k.type == Type::number || k.type == Type::integer || k.type == Type::number_list) {
    const bool has_min = k.min > -1e299, has_max = k.max < 1e299;
    if (k.type == Type::number_list) s += ", each";
    if (has_min) s += fmt::format(" {} {:g}", k.min_exclusive ? ">" : ">=", k.min);
    if (has_min && has_max) s += " and";
    if (has_max) s += fmt::format(" <= {:g}", k.max);
  }
  return s;
}

namespace {

std::string default_text(const KeySpec& k) {
  if (!k.fallback) return k.required ? "required" : "unset";
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) return "`\"" + v + "\"`";
        else if constexpr (std::is_same_v<T, bool>) return v ? "`true`" : "`false`";
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string s = "`[";
          for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:g}", i ? ", " : "", v[i]);
          return s + "]`";
        } else return fmt::format("`{:g}`", static_cast<double>(v));
      },
      *k.fallback);
}

}  // namespace

std::string reference_table() {
  std::string t = "| key | default | expected | meaning |\n|---|---|---|---|\n";
  for (const auto& k : schema())
    t += fmt::format("| `{}` | {} | {} | {} |\n", k.key, default_text(k), expectation(k), k.doc);
  return t;
}

}  // namespace ignis::deck
