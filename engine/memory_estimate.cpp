#include "engine/memory_estimate.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/errors.hpp"
#include "engine/grid_interpolation.hpp"
#include "engine/particles.hpp"
#include "engine/vec3.hpp"

namespace cohesim {
namespace {

std::string bytes_text(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000.0 && u < 6) b /= 1000.0, ++u;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %s", b, units[u]);
  return buf;
}

}  // namespace

double estimated_run_memory(const Case& c, double particles) {
  constexpr double d = sizeof(double), f = sizeof(float), v = sizeof(Vec3);
  // The program itself: its libraries and buffers, 120 MB (the resident size of a one-particle DEM run).
  double total = 120e6;
  // Per particle: Particles (6 Vec3, 5 doubles, an id); the wall histories (tangential and rolling, 6 walls);
  // the neighbour list, about 8 pairs per particle in a packed blob, each slot with its partner, shear,
  // rolling, wet damping, touching flag, partner force and torque, near force and flag and reverse slot,
  // twice during a rebuild (the old list); the linked cells (up to 4 cells per particle, the sort).
  // (Measured: 1.9 kB per particle for a lattice of 10^5 with 3 pairs each.)
  const double per_pair = 2.0 * (4 + 3 * v + d + 1 + 3 * v + 1 + 4);
  double per_particle = 6 * v + 5 * d + 4 + 6 * 2 * v + 8 * per_pair + 4 * 8 + 3 * 8;
  // With the liquid: the particles' face and cell stencils, drag coefficients and forces, held forces.
  if (c.fluid.enabled) per_particle += 4 * sizeof(GridStencil) + d + 3 * v + 2 * d;
  total += particles * per_particle;
  if (c.fluid.enabled) {
    const double cells = double(c.grid.cells[0]) * double(c.grid.cells[1]) * double(c.grid.cells[2]);
    // The liquid (fluid_solver.hpp): 7 face fields per component (velocity, the previous explicit terms, drag
    // coefficient and source, predicted velocity, beta, face void fraction) and 4 cell fields (pressure,
    // void fraction, its rate, right-hand side), plus a work field. The void fraction (void_fraction.hpp):
    // 3 cell fields. The pressure solver (pressure_solver.hpp): the double operator on the finest grid
    // (4 fields) and the conjugate gradient's 4 vectors; per level a float operator (4) with inverse
    // diagonal, answer, right-hand side and residual (4), the coarse levels together at most the finest;
    // the V-cycle's float right-hand side and answer. A full-field output (liquid_output.cpp): 6 floats and
    // 6 double sums per cell, its bytes twice (the appended data, the file's text).
    // (Measured: 470-500 B per cell for 50^3 to 150^3 cells.)
    const double liquid = (7 * 3 + 4 + 1) * d + 3 * d;
    const double pressure = (4 + 4) * d + 2 * (4 + 4) * f + 2 * f;
    const double output = 6 * f + 6 * d + 2 * 6 * f;
    total += cells * (liquid + pressure + output);
  }
  return total;
}

double available_memory() {
  double avail = 0.0;
  {
    std::ifstream in("/proc/meminfo");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("MemAvailable:", 0) == 0) {
        std::istringstream s(line.substr(13));
        double kb = 0;
        if (s >> kb) avail = kb * 1024.0;
      }
  }
  if (avail <= 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) avail = double(pages) * double(size);
  }
  // A cgroup (v2) limit: what is left of it.
  std::ifstream max_in("/sys/fs/cgroup/memory.max"), cur_in("/sys/fs/cgroup/memory.current");
  double limit = 0, current = 0;
  if (max_in >> limit && cur_in >> current && limit > current && (avail <= 0 || limit - current < avail))
    avail = limit - current;
  return avail;
}

void check_run_memory(const Case& c, double particles) {
  const double need = estimated_run_memory(c, particles);
  const double have = available_memory();
  if (have <= 0 || need <= have) return;
  char count[32];
  std::snprintf(count, sizeof count, "%.4g", particles);
  std::string what = std::string(count) + " particles";
  if (c.fluid.enabled)
    what += ", " + std::to_string(c.grid.cells[0]) + " x " + std::to_string(c.grid.cells[1]) + " x " +
            std::to_string(c.grid.cells[2]) + " liquid cells";
  throw InputError("the case needs about " + bytes_text(need) + " of memory (" + what + "), more than the " +
                   bytes_text(have) + " this machine has available: lower " +
                   (c.fluid.enabled ? "grid.cells or particles.count" : "particles.count"));
}

}  // namespace cohesim
