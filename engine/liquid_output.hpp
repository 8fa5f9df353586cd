// ParaView files of the liquid: the central x–z slice (y = Ly/2, the paper's Fig. 9 plane) and the whole
// field, cell-centred velocity, speed, void fraction and dynamic pressure, as .vti image data.
#pragma once

#include <string>
#include <vector>

#include "engine/fluid_solver.hpp"

namespace cohesim {

void write_liquid_slice(const std::string& path, const FluidSolver& fluid, double time);
// The velocity of the central slice as write_liquid_slice stores it: nx × nz cells, x fastest.
std::vector<Vec3> central_slice_velocity(const FluidSolver& fluid);
void write_liquid_field(const std::string& path, const FluidSolver& fluid, double time);

}  // namespace cohesim
