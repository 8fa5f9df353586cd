#include "engine/liquid_output.hpp"

#include "engine/vtk_writer.hpp"

#include <utility>

namespace cohesim {
namespace {

// Cell arrays over the cells [j0, j1) in y (averaging the cells of the range into one layer when `merge`).
std::vector<CellArray> liquid_arrays(const FluidSolver& f, int j0, int j1, bool merge) {
  const Grid& g = f.grid();
  const int layers = merge ? 1 : j1 - j0;
  const size_t n = size_t(g.nx) * size_t(layers) * size_t(g.nz);
  CellArray vel{"velocity", 3, std::vector<float>(3 * n)}, speed{"speed", 1, std::vector<float>(n)},
      eps{"void_fraction", 1, std::vector<float>(n)}, p{"pressure", 1, std::vector<float>(n)};
  const double share = merge ? 1.0 / double(j1 - j0) : 1.0;
  std::vector<double> acc(6 * n, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = (size_t(k) * size_t(layers) + size_t(merge ? 0 : j - j0)) * size_t(g.nx) + size_t(i);
        const Vec3 u = f.cell_velocity(i, j, k);
        acc[6 * c + 0] += share * u.x, acc[6 * c + 1] += share * u.y, acc[6 * c + 2] += share * u.z;
        acc[6 * c + 3] += share * f.void_fraction()(i, j, k);
        acc[6 * c + 4] += share * f.pressure()(i, j, k);
      }
  for (size_t c = 0; c < n; ++c) {
    const Vec3 u{acc[6 * c], acc[6 * c + 1], acc[6 * c + 2]};
    vel.values[3 * c] = float(u.x), vel.values[3 * c + 1] = float(u.y), vel.values[3 * c + 2] = float(u.z);
    speed.values[c] = float(norm(u));
    eps.values[c] = float(acc[6 * c + 3]);
    p.values[c] = float(acc[6 * c + 4]);
  }
  return {vel, speed, eps, p};
}

}  // namespace

// The cells [j0, j1) whose mean is the central slice: y = Ly/2 is a face for an even ny (the two cells
// beside it), else the middle cell.
static std::pair<int, int> central_cells(const Grid& g) {
  return {g.ny % 2 == 0 ? g.ny / 2 - 1 : g.ny / 2, g.ny / 2 + 1};
}

void write_liquid_slice(const std::string& path, const FluidSolver& f, double time) {
  const Grid& g = f.grid();
  const auto [j0, j1] = central_cells(g);
  write_cell_image(path, {0.0, 0.5 * g.ny * g.dy, 0.0}, {g.dx, g.dy, g.dz}, {g.nx, 0, g.nz},
                   liquid_arrays(f, j0, j1, true), time);
}

std::vector<Vec3> central_slice_velocity(const FluidSolver& f) {
  const auto [j0, j1] = central_cells(f.grid());
  const std::vector<CellArray> arrays = liquid_arrays(f, j0, j1, true);
  const std::vector<float>& v = arrays[0].values;  // "velocity", 3 components
  std::vector<Vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

void write_liquid_field(const std::string& path, const FluidSolver& f, double time) {
  const Grid& g = f.grid();
  write_cell_image(path, {0, 0, 0}, {g.dx, g.dy, g.dz}, {g.nx, g.ny, g.nz}, liquid_arrays(f, 0, g.ny, false), time);
}

}  // namespace cohesim
