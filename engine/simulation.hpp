// A case turned into a simulation: the tank, the force models of the registry, the initial particles
// (the packed blob, or a particle file) and the DEM solver that advances them. The liquid joins here.
#pragma once

#include <cstdint>
#include <string>

#include "engine/case.hpp"
#include "engine/dem_solver.hpp"
#include "engine/packing.hpp"

namespace cohesim {

DemSettings dem_settings_from_case(const Case& c);
BlobSpec blob_spec_from_case(const Case& c);

// The particles at the release (t = 0): packed in the blob cylinder (cached) or read from the case's file,
// checked against the tank and the time step.
Particles initial_particles(const Case& c, PackingReport* report = nullptr);

class Simulation {
 public:
  Simulation(const Case& c, Particles initial);
  Simulation(const Case& c, DemSolver restored);

  void advance(int64_t steps) { dem_.advance(steps); }
  int64_t step() const { return dem_.step(); }
  double time() const { return double(dem_.step()) * dem_.dt(); }
  const DemSolver& dem() const { return dem_; }
  const Case& case_data() const { return case_; }

 private:
  Case case_;
  DemSolver dem_;
};

}  // namespace cohesim
