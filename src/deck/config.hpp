// The typed configuration of a run, read once from a validated deck (deck units converted to
// the code's mm, us, g/cm^3, GPa, kJ/g here and nowhere else).
#pragma once
#include "src/scene/detonation_front.hpp"
#include <string>
#include <vector>

#include "particles/sph_params.hpp"
#include "src/deck/deck.hpp"
#include "src/materials/eos.hpp"

namespace ignis {

enum class Symmetry { full, half, quarter };

// The verification problems' set-up (src/scene/gas_scenes.hpp), in their own units.
struct GasSceneConfig {
  double dx = 0.01;
  double right_spacing_ratio = 1;  // Sod
  int layers = 20;                 // Sod in 2D/3D (schema.cpp)
  bool octant = true;              // Sedov
};

struct FlyerSceneConfig {
  std::string kind = "flyer_1d";  // scene.kind
  int dimension = 1;
  double thickness = 0;     // mm
  double velocity = 0;      // mm/us
  double pellet_length = 0; // mm
  double width = 0;         // flyer width W (mm); 2D/3D
  double radius = 0;        // curvature of the flyer's mid-surface (mm); 0: flat
  double pellet_width = 0;  // mm; 2D/3D
  Symmetry symmetry = Symmetry::full;
  bool periodic = false;    // transverse directions wrap around (flyer as wide as the pellet)
  bool flyer_strength = false;
  double flyer_spall = 0;   // GPa; <= 0: unlimited tension
  double dx = 0;            // initial spacing (mm)
  double h_over_dx = 1.5;
  bool pellet_zero_pressure = true;
  std::string pellet_material = "hns4";
};

struct MaterialsConfig {
  materials::EnergyForm form = materials::EnergyForm::standard;
  materials::LowDensityCorrection low_density = materials::LowDensityCorrection::power;
  double mu_L = 0.85;
  bool kapton_linear_expansion = true;
};

// What counts as detonation (src/scene/detonation_front.hpp): the front running at the
// detonation speed, or the report's first particle to burn completely.
enum class DetonationRule { front, first_burnt };

struct ReactionConfig {
  bool enabled = false;
  DetonationRule detonation = DetonationRule::front;
  FrontCriterion front;
  // The HNS-IV presets apply to HNS-IV; another explosive keeps its source's F0max unless
  // the deck sets reaction.F0max.
  double F0max = 0.08;
  bool F0max_explicit = false;
  int substeps_max = 1000;
  bool land_on_F0max = true;
  bool smoothing = false;
  double L0 = 1.0;  // mm
  bool stop_at_detonation = false;
};

// F0max of a preset for a flyer of thickness d (mm).
double F0max_preset(const std::string& preset, double d);

// Whether scene.kind names a verification problem (sod_*, sedov_*) rather than a flyer.
inline bool is_gas_scene(const std::string& kind) { return kind.rfind("flyer", 0) != 0; }

// How a distributed run splits its particles (parallel.*; parallel/domain.hpp).
struct ParallelSettings {
  double imbalance = 0.1;     // repartition when the heaviest rank exceeds the mean by this
  long migrate_every = 100;   // steps between migrations at most (they also reorder)
  double weight_at_rest = 0.4;  // a particle's weight in the split, against 1 moving
  double weight_burning = 2.0;
  bool decompose_one_rank = false;  // the decomposition's path on one rank too (tests)
};

struct RunConfig {
  FlyerSceneConfig scene;
  ParallelSettings parallel;
  GasSceneConfig gas;
  MaterialsConfig materials;
  ReactionConfig reaction;
  sph::SphParams sph;
  double static_alpha = 0.5;   // SAD: alpha = lambda
  double cfl = 0.3;
  double first_dt = 0;         // us; 0: no bound
  double dt_growth = 1e300;
  double t_end = 0.4;          // us
  double min_dt_ratio = 1e-4;
  long max_steps = 0;
  std::vector<double> gauge_depths;  // mm
  double gauge_interval = 0;         // us
  bool gauges_follow_material = true;
  bool snapshots = true;
  double snapshot_interval = 0;      // us
  double progress_interval_s = 10;
  double checkpoint_interval_s = 600;
  // section 6.1.1's solutions (resolution.mode)
  enum class Resolution { standard, uniform, zoned, grid, ahead } resolution = Resolution::standard;
  long regularise_every = 0;    // steps (uniform, grid, ahead)
  int levels = 0;               // zoned, grid, ahead: log2(d_over_dx / base_d_over_dx)
  double quiet_pressure = 0;    // GPa; 0: released material is not quiet
  double burn_low = 1e-4, burn_high = 0.99;
  double shock_indicator = 0;   // -h div v / c; 0: every disturbed particle seeds the band
  double lead_factor = 1.5;
  double burn_gradient = 0;     // |grad F| h; 0: the burn band is burn_low < F < burn_high
  bool coarsen_burnt = false;   // ahead: fully burnt products may be coarsened
  // section 6.2's moving domain (domain.inflow, domain.outflow)
  struct OpenDomain {
    enum class Inflow { off, tracked, prescribed } inflow = Inflow::off;
    enum class Outflow { off, behind_inflow, behind_front } outflow = Outflow::off;
    double speed = 0;            // mm/us, prescribed
    double lead = 0;             // mm
    double front_threshold = 0.01;
    double outflow_distance = 0.8;  // mm
    bool active() const { return inflow != Inflow::off || outflow != Outflow::off; }
  } domain;
  int threads = 1;
};

// Cross-key checks the schema cannot make (a gauge beyond the pellet, say) throw DeckError.
RunConfig make_config(const deck::Deck& d);

}  // namespace ignis
