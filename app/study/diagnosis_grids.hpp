// The diagnosis's grids: the posterior's mode on (k, strength) grids, its 90% interval and its floor at
// the packings' scatter, and the strength grids themselves.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "app/study/calibration.hpp"

namespace cohesim::app::diag {

struct Fit {
  double k = 0, s = 0, log_l = -std::numeric_limits<double>::infinity();
};

// The mode of (k, s) on the grids: every 4th point of each, then every point around the best of those, then
// s 40 times finer over the grid steps either side of it (k over its neighbours). The packing sd is the RMS
// of such modes: on the grid alone, a strength the data fix to a fraction of a step lands on 0 or a step off,
// and the RMS of such modes would be 0.
template <class Response>
Fit coarse_to_fine(const Predictive& base, const Eigen::VectorXd& y, const std::vector<double>& k_grid,
                   const std::vector<double>& s_grid, const Response& response) {
  Eigen::VectorXd shift, extra;
  Fit best;
  size_t bi = 0, bq = 0;
  auto try_at = [&](size_t i, double s) {  // whether (k_i, s) is the best yet
    response(s, shift, extra);
    const double l = base.log_likelihood(k_grid[i], y, shift, extra);
    if (!(l > best.log_l)) return false;
    best = {k_grid[i], s, l}, bi = i;
    return true;
  };
  auto try_on_grid = [&](size_t i, size_t q) {
    if (try_at(i, s_grid[q])) bq = q;
  };
  const size_t step = 4;
  for (size_t i = 0; i < k_grid.size(); i += step)
    for (size_t q = 0; q < s_grid.size(); q += step) try_on_grid(i, q);
  const size_t ci = bi, cq = bq;
  for (size_t i = ci > step ? ci - step : 0; i <= std::min(k_grid.size() - 1, ci + step); ++i)
    for (size_t q = cq > step ? cq - step : 0; q <= std::min(s_grid.size() - 1, cq + step); ++q) try_on_grid(i, q);
  if (s_grid.size() < 2) return best;
  const size_t fi = bi, fq = bq, per = 40;
  const double from = s_grid[fq > 0 ? fq - 1 : 0], to = s_grid[std::min(s_grid.size() - 1, fq + 1)];
  const size_t points = per * (fq > 0 && fq + 1 < s_grid.size() ? 2 : 1);
  for (size_t i = fi > 0 ? fi - 1 : 0; i <= std::min(k_grid.size() - 1, fi + 1); ++i)
    for (size_t q = 0; q <= points; ++q) try_at(i, from + (to - from) * double(q) / double(points));
  return best;
}

// The 90% highest-density interval of a posterior density tabulated on an increasing `grid` (weights
// unnormalised; a k grid's fine points are closer in some of its intervals than in others): the narrowest
// [a, b] holding 90% of it, so that a mode at the range's end (no effect) gives an interval from it, not an
// equal-tailed one that leaves it out.
std::pair<double, double> highest_density_90(const std::vector<double>& grid, const std::vector<double>& weight);

// A 90% interval narrower than 20 steps of the grid it was read on is as coarse as that grid: its mode and
// its ends land on grid points. The window to read it again over: the interval widened by its width on each
// side (a normal's 90% interval so widened is ±4.9 sd, which holds all of it but 1e-6) and 2 steps more,
// within [bottom, top]; none when the interval is wide enough.
std::optional<std::pair<double, double>> read_again_window(std::pair<double, double> interval, double step,
                                                           double bottom, double top);

// A packing sd measured at some strengths, `table` of (strength, sd) in increasing strength, at s: linear
// between the strengths read, held beyond the outermost (a fit far beyond it is run again there: cohesim
// diagnose); never below `floor`, the scatter under no effect.
double held_between(const std::vector<std::pair<double, double>>& table, double floor, double s);

// n + 1 points evenly from `from` to `to`.
std::vector<double> uniform_grid(double from, double to, int n);

// A one-sided strength grid [0, top] extended by its mirror image below 0 (a two-sided one as it is): the
// packing scatter of a strength is fitted there, so that a mode pinned at 0 does not hide it.
std::vector<double> mirrored_below_zero(const std::vector<double>& grid);

// With the observables' correlations left out the posterior is narrower than the packings' scatter of the
// mode: each side of the interval reaches at least z of that scatter (the 90% two-sided bound: 1.645 for a
// scatter known, Student's t on the degrees of freedom it was measured on: PackingScatter), within the grid.
std::pair<double, double> floored_at_packing_sd(std::pair<double, double> interval, double mode, double packing_sd,
                                                double z, const std::vector<double>& grid);

// The same where the packing scatter changes with the strength (`sd_at(s)`): the floor holds every s whose own
// scatter reaches the mode, |mode − s| ≤ z sd(s) (the 90% confidence set of that test, inverted), on a grid
// ten times the fit's, its ends found between that grid's points by bisection. A response that flattens is
// told apart from its flat part less well than from below it: the floor reaches further up than down. With
// sd constant, mode ± z sd.
template <class SdAt>
std::pair<double, double> floored_at_packing_sd(std::pair<double, double> interval, double mode, const SdAt& sd_at,
                                                double z, const std::vector<double>& grid) {
  auto held = [&](double s) { return std::abs(mode - s) <= z * sd_at(s); };
  const int n = 10 * int(grid.size() - 1);
  const double ds = (grid.back() - grid.front()) / n;
  double low = mode, high = mode;
  for (int q = 0; q <= n; ++q)
    if (const double s = grid.front() + ds * q; held(s)) low = std::min(low, s), high = std::max(high, s);
  // The last point held and the first beyond it, the end between them.
  auto edge = [&](double in, double out) {
    for (int i = 0; i < 40; ++i) (held(0.5 * (in + out)) ? in : out) = 0.5 * (in + out);
    return in;
  };
  if (high + ds <= grid.back()) high = edge(high, high + ds);
  if (low - ds >= grid.front()) low = edge(low, low - ds);
  return {std::max(grid.front(), std::min(interval.first, low)),
          std::min(grid.back(), std::max(interval.second, high))};
}

}  // namespace cohesim::app::diag
