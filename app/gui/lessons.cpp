#include "app/gui/lessons.hpp"

#include <cmath>
#include <cstdio>

namespace cohesim::app::gui {
namespace {

// The liquid replaced by a linear drag c v that gives a lone particle its terminal velocity in still liquid,
// u_t = 0.0194 m/s (Di Felice at Re ~ 12; `cohesim validate` checks the coupled solver against it), so
// c = (rho_p - rho_f) V g / u_t, and gravity reduced by buoyancy, g (1 - rho_f/rho_p): every particle then
// falls as if it were alone (Table 1, 85 C).
std::vector<CaseOverride> lone_particle_drag() {
  const double d = 530e-6, rho_f = 700.0, rho_p = 853.0, g = 9.81, u_t = 0.0194;
  char drag[64], gravity[64];
  std::snprintf(drag, sizeof drag, "%.6g", (rho_p - rho_f) * M_PI / 6.0 * d * d * d * g / u_t);
  std::snprintf(gravity, sizeof gravity, "[0.0, 0.0, %.6g]", -9.81 * (1.0 - rho_f / rho_p));
  return {{"fluid.enabled", "false"}, {"dem.linear_drag", drag}, {"gravity", gravity}};
}

}  // namespace

const std::vector<Lesson>& lessons() {
  static const std::vector<Lesson> all = {
      {"what-k-does",
       "What does k do?",
       "k, the cohesion energy density (J/m^3), sets how hard touching particles pull on each other: "
       "SJKR2 gives F = k A with A = 4 pi R* delta, the area of the overlap. At k = 0 nothing holds the blob "
       "together: it spreads and sheds particles. The runs are k = 0, 4000 and 12000 because, with the "
       "liquid's buoyancy, k = 4000 (the paper's) hardly changes the fall: the liquid's pull on a particle "
       "at the blob's surface is larger than the pull-off force of its contacts, so the blob opens into a "
       "ring as at k = 0, only its clusters (colours) differ. Around k = 8000 the pull-off force wins (it "
       "grows as k^3): the blob falls as one compact body, with less surface per weight, about three times "
       "faster. That is the range in which k can be read from a filmed velocity.",
       "front",
       "cluster",
       120.0,
       {{"k = 0", {{"cohesion.k", "0.0"}}},
        {"k = 4000", {{"cohesion.k", "4000.0"}}},
        {"k = 12000", {{"cohesion.k", "12000.0"}}}}},
      {"ring",
       "Why does the blob turn into a ring?",
       "A falling cloud of particles drags the liquid inside it along, and the liquid circulates: down "
       "through the middle, out at the bottom, up around the sides and back in at the top (the slice shows "
       "this circulation). The circulation carries particles from the axis outwards, so the blob flattens "
       "into a cap, then a ring (a torus) which leaks particles into a tail and can break into pieces - what "
       "suspension drops do in viscous liquids. Cohesion resists it: the higher k, the longer the blob stays "
       "whole.",
       "slice",
       "speed",
       120.0,
       {{"k = 4000", {{"cohesion.k", "4000.0"}}}}},
      {"drag",
       "Where does the drag come from?",
       "The liquid pulls on each particle in proportion to the velocity of the particle relative to the "
       "liquid around it (Di Felice drag, corrected for the crowding of the particles). Alone, a particle "
       "settles at about 0.02 m/s. In the blob, the liquid moves down with the particles, the relative "
       "velocity is small, and the blob falls several times faster. On the right the liquid is replaced by "
       "each particle's own drag in still liquid: the blob falls slowly and evenly. The mean liquid force "
       "on a particle equals its weight once the blob settles steadily (Table 4); with the lone-particle drag "
       "it equals only the weight less the buoyancy, which gravity here already leaves out.",
       "slice",
       "speed",
       120.0,
       {{"liquid simulated", {{"cohesion.k", "4000.0"}}}, {"drag of a lone particle", lone_particle_drag()}}},
      {"why-so-fast",
       "Why did the paper's blob fall so fast?",
       "The paper ran CFDEMcoupling's model A with drag, pressure-gradient and viscous forces. In that model the "
       "liquid carries only the pressure its flow makes, not its own weight, so a particle feels buoyancy only "
       "through the Archimedes force model, which the paper does not list. Without it every particle falls with "
       "its full weight, 0.65 uN at 85 C, instead of its weight less the buoyancy, 0.12 uN: 5.6 times too heavy. "
       "Left, the physical model; right, the paper's (as published). The readouts give each run's liquid force "
       "per particle with and without the buoyancy: as published, drag, pressure gradient and viscous force "
       "carry the whole weight. The paper's blob reaches about 0.2 m/s within 0.1 s and settles near the "
       "paper's 0.08 m/s; the physical one falls at about half that. So the paper's k = 4000-5000 J/m^3 is the k "
       "of its model, not of the experiment.",
       "front",
       "speed",
       120.0,
       {{"physical (buoyancy)", {}, "physical"}, {"as published (no buoyancy)", {}, "as-published"}}},
  };
  return all;
}

const Lesson* find_lesson(const std::string& name) {
  for (const auto& l : lessons())
    if (l.name == name) return &l;
  return nullptr;
}

}  // namespace cohesim::app::gui
