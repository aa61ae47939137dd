#include "src/io/summary.hpp"

#include <variant>

namespace ignis::io {

Json deck_echo(const deck::Deck& d) {
  Json j(Json::Object{});
  for (const auto& [key, v] : d.values())
    std::visit([&](const auto& x) { j.set(key, Json(x), true); }, v);
  return j;
}

namespace {

Json pairing_json(const PairingFigure& c) {
  Json j(Json::Object{});
  j.set("min_over_dx", c.min_over_dx);
  j.set("t_us", c.t_us);
  j.set("particle", c.particle);
  return j;
}

// The reaction's figures; null for an inert pellet, which has none.
void set_reaction_figures(Json& s, const ReactionFigures* r) {
  if (!r) {
    for (const char* key : {"max_F", "detonated", "L_run_mm", "t_det_us", "f_d"}) s.set(key, nullptr);
    return;
  }
  s.set("max_F", r->max_F);
  s.set("detonated", r->detonated);
  s.set("L_run_mm", r->detonated ? Json(r->L_run_mm) : Json());
  s.set("t_det_us", r->detonated ? Json(r->t_det_us) : Json());
  s.set("f_d", r->f_d);
  Json rx(Json::Object{});
  rx.set("detonation_rule", r->rule);
  auto outcome = [](const ReactionFigures::Outcome& o) {
    Json j(Json::Object{});
    j.set("detonated", o.detonated);
    j.set("L_run_mm", o.detonated ? Json(o.L_run_mm) : Json());
    j.set("t_det_us", o.detonated ? Json(o.t_det_us) : Json());
    return j;
  };
  rx.set("front", outcome(r->front));
  rx.set("front.depth_mm", r->front_depth_mm, true);
  rx.set("front.speed_mm_us", r->front_speed, true);
  rx.set("first_burnt", outcome(r->first_burnt));
  rx.set("D_CJ_mm_us", r->D_CJ);
  rx.set("P_CJ_GPa", r->P_CJ);
  rx.set("e0_kJ_g", r->e0);
  rx.set("F0max", r->F0max);
  rx.set("substeps_max", r->substeps_limit);
  rx.set("substeps.max", r->substeps_max, true);
  rx.set("substeps.mean", r->substeps_mean, true);
  rx.set("substeps.mean_of_step_max", r->substeps_mean_of_step_max, true);
  s.set("reaction", std::move(rx));
}

}  // namespace

Json summary_json(const deck::Deck& deck, const RunFigures& f) {
  Json s(Json::Object{});
  s.set("deck", deck_echo(deck));
  s.set("wall_s", f.wall_s);
  s.set("steps", f.steps);
  s.set("t_end_us", f.t_end_us);
  Json parts(Json::Object{});
  parts.set("initial", f.particles_initial);
  parts.set("final", f.particles);
  parts.set("max", f.particles_max);
  parts.set("time_mean", f.particles_mean);
  s.set("particles", std::move(parts));
  s.set("particle_steps", f.particle_steps);
  s.set("particle_steps_per_s", f.wall_s > 0 ? f.particle_steps / f.wall_s : 0.0);
  s.set("dimension", static_cast<long>(f.dimension));
  s.set("threads", static_cast<long>(f.threads));
  s.set("neighbours_mean", f.neighbours_mean);
  s.set("rest_skipped_fraction", f.rest_skipped);
  if (f.dimension > 1) {
    s.set("pairing", pairing_json(f.pairing));
    s.set("pairing_intact", pairing_json(f.pairing_intact));
    Json end(Json::Object{});
    end.set("closest_over_dx", f.end_closest_over_dx);
    end.set("close_particles", f.end_close_particles);
    s.set("pairing_at_end", std::move(end));
  }
  set_reaction_figures(s, f.reaction);
  Json d(Json::Object{});
  d.set("mass", f.drift_mass);
  d.set("momentum", f.drift_momentum);
  d.set("energy", f.drift_energy);
  s.set("drift", std::move(d));
  if (f.domain) s.set("open_domain", *f.domain);
  if (f.parallel) s.set("parallel", *f.parallel);
  s.set("exit", f.exit);
  return s;
}

}  // namespace ignis::io
