// A case turned into a simulation: the tank, the force models of the registries, the initial particles
// (the packed blob, or a particle file), the DEM solver and, with the liquid on, the CFD-DEM coupling.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "engine/case.hpp"
#include "engine/coupling.hpp"
#include "engine/dem_solver.hpp"
#include "engine/packing.hpp"

namespace cohesim {

class BinaryReader;
class BinaryWriter;

// A particle faster than this has blown up: at least kMinBlowUpSpeed (the paper's blob falls at centimetres
// per second) and at least twice the fall across the tank's diagonal under the case's gravity, what no
// settling particle reaches.
constexpr double kMinBlowUpSpeed = 10.0;  // m/s
double max_particle_speed(const Case& c);
// DEM steps between the health checks of a run without the liquid: the paper's coupling interval.
constexpr int64_t kHealthCheckSteps = 100;

DemSettings dem_settings_from_case(const Case& c);
BlobSpec blob_spec_from_case(const Case& c);
Grid grid_from_case(const Case& c);

// The particles at the release (t = 0): packed in the blob cylinder (cached) or read from the case's file,
// checked against the tank, the time step and deep overlaps.
Particles initial_particles(const Case& c, PackingReport* report = nullptr, const StopToken& stop = {});
// Throws InputError for particles (read from `path`) that do not fit the case: one outside the tank, one
// too small for time.dem_dt, a pair overlapping by more than a quarter of the smaller radius.
void check_start_particles(const Case& c, const Particles& p, const std::string& path);

class Simulation {
 public:
  Simulation(const Case& c, Particles initial);
  Simulation(const Case& c, BinaryReader& checkpoint);  // restores what save() wrote

  // Advances `steps` DEM steps, a multiple of coupling_interval().
  void advance(int64_t steps);
  // DEM steps per liquid step (1 without the liquid).
  int64_t coupling_interval() const { return coupling_ ? coupling_->dem_steps() : 1; }
  int64_t step() const { return dem_.step(); }
  double time() const { return double(dem_.step()) * dem_.dt(); }
  const DemSolver& dem() const { return dem_; }
  const Coupling* coupling() const { return coupling_.get(); }
  const Case& case_data() const { return case_; }

  void save(BinaryWriter& out) const;

 private:
  Simulation(const Case& c, std::unique_ptr<Coupling> coupling, DemSolver dem);
  static std::unique_ptr<Coupling> make_coupling(const Case& c);
  static std::vector<std::unique_ptr<ForceModel>> force_models(const Case& c, Coupling* coupling);

  Case case_;
  std::unique_ptr<Coupling> coupling_;  // on the heap: the DEM's liquid force model points to it
  DemSolver dem_;
};

}  // namespace cohesim
