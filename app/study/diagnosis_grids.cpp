#include "app/study/diagnosis_grids.hpp"

#include <algorithm>

#include "engine/piecewise_linear.hpp"

namespace cohesim::app::diag {

std::pair<double, double> highest_density_90(const std::vector<double>& grid, const std::vector<double>& weight) {
  const size_t n = grid.size();
  std::vector<double> cdf(n, 0.0);
  for (size_t q = 1; q < n; ++q) cdf[q] = cdf[q - 1] + 0.5 * (weight[q - 1] + weight[q]) * (grid[q] - grid[q - 1]);
  auto s_at = [&](double mass) { return piecewise_linear(cdf, grid, mass); };  // the inverse of the cdf
  std::pair<double, double> best{grid.front(), grid.back()};
  for (int q = 0; q <= 400; ++q) {
    const double from = 0.1 * cdf.back() * q / 400;
    const double a = s_at(from), b = s_at(from + 0.9 * cdf.back());
    if (b - a < best.second - best.first) best = {a, b};
  }
  return best;
}

std::optional<std::pair<double, double>> read_again_window(std::pair<double, double> interval, double step,
                                                           double bottom, double top) {
  const double width = interval.second - interval.first;
  if (!(step > 0) || width >= 20 * step) return std::nullopt;
  return std::pair{std::max(bottom, interval.first - width - 2 * step),
                   std::min(top, interval.second + width + 2 * step)};
}

double held_between(const std::vector<std::pair<double, double>>& table, double floor, double s) {
  if (table.empty()) return floor;
  const Bracket at = bracket(
      table.size(), [&](size_t q) { return table[q].first; }, s);
  return std::max(floor, blend(table[at.lo].second, table[at.hi].second, at.f));
}

std::vector<double> uniform_grid(double from, double to, int n) {
  std::vector<double> grid(size_t(n) + 1);
  for (int q = 0; q <= n; ++q) grid[size_t(q)] = from + (to - from) * q / n;
  return grid;
}

std::vector<double> mirrored_below_zero(const std::vector<double>& grid) {
  std::vector<double> wide;
  if (grid.front() == 0)
    for (size_t q = grid.size() - 1; q >= 1; --q) wide.push_back(-grid[q]);
  wide.insert(wide.end(), grid.begin(), grid.end());
  return wide;
}

std::pair<double, double> floored_at_packing_sd(std::pair<double, double> interval, double mode, double packing_sd,
                                                double z, const std::vector<double>& grid) {
  return {std::max(grid.front(), std::min(interval.first, mode - z * packing_sd)),
          std::min(grid.back(), std::max(interval.second, mode + z * packing_sd))};
}

}  // namespace cohesim::app::diag
