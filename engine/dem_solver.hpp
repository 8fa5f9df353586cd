// The discrete element solver: spheres with Hertz contacts, cohesion, friction and rolling resistance as
// LIGGGHTS implements them, static walls, body forces, velocity Verlet with rotation.
//
// One step, as LIGGGHTS's fix nve/sphere and pair gran order it:
//   1. v += ½dt F/m, ω += ½dt T/I, x += dt v          (half kick, drift)
//   2. rebuild the neighbour list if some particle moved more than skin/2 (particles are re-sorted)
//   3. forces: particle pairs, then walls, then body forces (gravity, liquid or its stand-in)
//   4. v += ½dt F/m, ω += ½dt T/I                     (half kick)
// Per contact the slots run in the order normal → cohesion → tangential → rolling; the tangential and
// rolling caps use the normal force without the cohesive part.
//
// Threading: advance() runs one OpenMP parallel region over its steps. Pair forces are computed once per
// pair; the share of the partner particle is stored per pair and summed by that particle in a fixed
// order, so the result does not depend on the number of threads (the state hash proves it).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/contact_batch.hpp"
#include "engine/contact_law.hpp"
#include "engine/force_model.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/particles.hpp"
#include "engine/walls.hpp"

namespace cohesim {

class BinaryReader;
class BinaryWriter;

struct DemSettings {
  ContactLaw contact;
  std::vector<Wall> walls;
  double dt = 5e-6;             // s
  double neighbor_skin = 1e-4;  // m
  int threads = 0;              // 0: all cores
};

// Pair-contact statistics of the current state (walls excluded).
struct ContactStats {
  size_t contacts = 0;               // touching pairs
  double coordination = 0.0;         // contacts per particle, each contact counted for both
  double mean_overlap = 0.0;         // m
  double max_overlap = 0.0;          // m
  double mean_cohesive_force = 0.0;  // N, k·A of the cohesion model
};

// A state that blew up stops the run: a particle whose position or velocity is not finite, or whose speed
// exceeds `max_speed`. Throws SimulationError naming the particle (the lowest such id), where it is, its
// speed and the step; the coupled and the DEM-only runs check every coupling interval (100 steps).
void check_particle_health(const Particles& p, double max_speed, int64_t step, double dt);

class DemSolver {
 public:
  DemSolver(DemSettings settings, Particles particles, std::vector<std::unique_ptr<ForceModel>> forces);

  // Advances `steps` steps. The first call evaluates the initial forces (without updating contact
  // histories, as LIGGGHTS's setup does) unless the state came from a checkpoint.
  void advance(int64_t steps);

  const Particles& particles() const { return particles_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const DemSettings& settings() const { return settings_; }
  int64_t step() const { return step_; }
  double dt() const { return settings_.dt; }
  int threads() const { return threads_; }

  ContactStats contact_stats() const;
  // Per particle (storage order): the sum of the cohesive forces k·A of its particle contacts, N.
  std::vector<double> cohesive_force_per_particle() const;
  // Translational + rotational kinetic energy, J.
  double kinetic_energy() const;
  // FNV-1a hash of positions, velocities and angular velocities in particle-id order, and the step.
  uint64_t state_hash() const;

  // Replaces the walls (the blob preparation removes the cylinder) or the contact law; histories of the
  // walls that stay are kept.
  void set_walls(std::vector<Wall> walls);
  void set_contact_law(const ContactLaw& law);
  void set_force_models(std::vector<std::unique_ptr<ForceModel>> forces);
  // Zeroes velocities and angular velocities, keeps positions and contact histories.
  void stop_motion();
  // Sets the velocities (storage order), as an effect does at the release.
  void set_velocities(const std::vector<Vec3>& velocity);
  // Mass added to each particle's translation (by id, kg): the liquid it carries (the added_mass effect).
  // The integrator then uses 1/(m + m_a); contacts and gravity keep m. Until the next call.
  void set_added_mass(const std::vector<double>& by_id);

  void save(BinaryWriter& out) const;
  static DemSolver load(BinaryReader& in, DemSettings settings, std::vector<std::unique_ptr<ForceModel>> forces);

 private:
  void rebuild_neighbors(bool rolling);      // team call
  void compute_forces(bool update_history);  // team call
  template <class Cohesion, bool Rolling, bool Wet>
  void pair_forces(bool update_history);
  template <class Cohesion, bool Rolling, bool UpdateHistory>
  void wall_forces(size_t begin, size_t end);
  void list_wall_candidates();  // team call
  void wall_forces_dispatch(size_t begin, size_t end, bool update_history);
  void pair_forces_dispatch(bool update_history);
  void resize_wall_history();
  template <class F>
  void for_each_contact(F&& f) const;

  DemSettings settings_;
  Particles particles_;
  std::vector<std::unique_ptr<ForceModel>> forces_;
  NeighborList neighbors_;
  std::vector<Vec3> wall_shear_;    // [particle × wall], tangential spring elongation, m
  std::vector<Vec3> wall_rolling_;  // [particle × wall], rolling torque, N·m (empty without rolling)
  std::vector<uint32_t> wall_offset_, wall_candidate_;  // CSR: walls each particle may touch
  bool walls_listed_ = false;
  std::vector<ContactBatch> batches_;  // one per thread
  int64_t step_ = 0;
  bool forces_valid_ = false;
  int threads_ = 1;
  bool rebuild_flag_ = false;
};

}  // namespace cohesim
