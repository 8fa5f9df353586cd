// A candidate's response: its mean shift and the sd of that mean at the strengths read, between them and
// tabulated on a strength grid, and the cross term of two candidates read together.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <vector>

#include "app/study/diagnosis.hpp"

namespace cohesim::app::diag {

// A candidate's mean response and the sd of that mean at one strength read (0: the base itself).
struct Read {
  double s = 0;
  Eigen::VectorXd mean, sd;
};

// A response read from n paired differences (a candidate's run less its base run of the same packing): their
// mean from the sum and the sum of squares, and the sd of that mean (0 from a single pair, then trusted as it
// is).
Read paired_read(double s, const Eigen::VectorXd& sum, const Eigen::VectorXd& sum2, double n);

// The response at strength s: between the two strengths read around it, or along the outermost segment
// beyond them; `extra` the variance of that shift.
void response_at(const std::vector<Read>& reads, double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra);

// A candidate's response tabulated on its strength grid.
struct Tabulated {
  std::vector<double> s;
  std::vector<Eigen::VectorXd> shift, extra;
};

Tabulated tabulate(const std::vector<Read>& reads, const std::vector<double>& s_grid);

// The cross term of a physical and a measurement candidate read together (DiagnosisData::Joint), on a pair's
// two grids: tabulated over the measurement's grid at each physical strength read (0 first, where it is 0),
// and linear in the physical strength between them, extended along the outermost segment beyond.
struct Cross {
  bool physical_is_a = true;
  std::vector<Tabulated> at;  // [physical strength read] over the measurement's grid
  std::vector<size_t> lo;     // [physical grid point] the segment of `at` it lies on
  std::vector<double> f;      // [physical grid point] the fraction along it
  // The pair's point (a, b), as the tables are indexed: the segment's two ends and their weights.
  void weights(size_t a, size_t b, const double*& shift_lo, const double*& shift_hi, const double*& extra_lo,
               const double*& extra_hi, double& w_lo, double& w_hi) const {
    const size_t p = physical_is_a ? a : b, q = physical_is_a ? b : a;
    shift_lo = at[lo[p]].shift[q].data(), shift_hi = at[lo[p] + 1].shift[q].data();
    extra_lo = at[lo[p]].extra[q].data(), extra_hi = at[lo[p] + 1].extra[q].data();
    w_hi = f[p], w_lo = 1 - f[p];
  }
  void add(size_t a, size_t b, Eigen::VectorXd& shift, Eigen::VectorXd& extra) const {
    const double *sl, *sh, *el, *eh;
    double wl, wh;
    weights(a, b, sl, sh, el, eh, wl, wh);
    for (Eigen::Index j = 0; j < shift.size(); ++j)
      shift[j] += wl * sl[j] + wh * sh[j], extra[j] += wl * wl * el[j] + wh * wh * eh[j];
  }
};

// The cross term of candidates `a` and `b` on their grids, when one was read on the other's runs; none
// otherwise. Per seed, (both) − (physical alone) − (measurement alone − base): what the two read together add
// to the sum of the two read apart; its mean over the seeds read (but the seed `left`, if any) and the sd of
// that mean.
constexpr size_t kNoSeedLeft = std::numeric_limits<size_t>::max();

// The readings of candidates `a` and `b` together (DiagnosisData::Joint), either way round.
std::vector<const DiagnosisData::Joint*> joints_of(const DiagnosisData& d, size_t a, size_t b);

std::optional<Cross> cross_term(const DiagnosisData& d, size_t a, size_t b, const std::vector<double>& grid_a,
                                const std::vector<double>& grid_b, size_t left = kNoSeedLeft);

}  // namespace cohesim::app::diag
