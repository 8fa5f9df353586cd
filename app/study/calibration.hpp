// Calibrating k against an experiment from an ensemble of runs on a grid of k values and several seeds.
//
// Observables y_j (the measured velocities at a table's times, or the blob's front depth and width at the
// footage's times) are set against the same quantities of every run. Two estimates:
//  - the paper's correlation method: the RMS difference between the seed-mean run and the measurement at each
//    grid k; the best k is the minimum (refined by a parabola through it and its neighbours);
//  - a likelihood: the experiment is one more realisation of the random packing, measured with noise, so
//    y ~ N(mu(k), Sigma(k)) with mu the seed mean, Sigma = diag(sigma_m^2) + (1 + 1/n) C(k) and C the
//    seed-to-seed covariance of the n seeds (between grid points mu and C are interpolated linearly in k).
//    With a flat prior on the grid's range the posterior gives the best k (its mode) and the 90% central
//    credible interval (its 5% and 95% quantiles).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace cohesim::app {

struct CalibrationData {
  std::vector<double> k;                               // the grid, increasing (J/m^3)
  std::vector<std::vector<std::vector<double>>> runs;  // [grid point][seed][observable]
  std::vector<double> measured, noise;                 // [observable]; noise: the measurement's sd
  // [observable], or empty: the part of the noise the runs share, read on the same pixels (a clip's rounding,
  // which is in the runs' seed scatter too). It is counted once: the predictive's variance is the rest of
  // the noise plus the larger of it and the scatter. At most the noise.
  std::vector<double> shared_noise;
  // [observable], or empty: the metric each observable reads, one metric's observables in increasing time. The
  // seed scatter is then pooled over each observable and its neighbours in time within its metric, as it is
  // over neighbouring k: three seeds read on whole pixels agree by chance at one time and not at the next.
  std::vector<std::string> series;
  // The drops the measurement averages: m repeated drops of one case, each its own packing, `measured` their
  // mean and `noise` its sd (one drop's over sqrt(m)). The experiment's packing scatter is then C/m, and the
  // predictive's Sigma = diag(sigma_m^2) + (1/m + 1/n) C(k).
  int drops = 1;
  // The noise the experiment adds to a run read the same way: sqrt(noise^2 - shared_noise^2).
  double own_noise(size_t j) const;
};

struct CalibrationResult {
  std::vector<double> misfit;                // [grid point] RMS of seed mean − measured
  std::vector<double> spread;                // [grid point] RMS over observables of the seed-to-seed sd
  double k_correlation = 0;                  // the correlation method's best k
  std::vector<double> k_fine, posterior;     // the posterior density on a fine grid (1/(J/m^3))
  double k_best = 0, k_low = 0, k_high = 0;  // mode and 90% interval
  double k_mean = 0, k_sd = 0;
  // The scatter of the mode over packings: each seed in turn read as the experiment, against the other seeds
  // (leave_one_seed_out). 0 below 3 seeds.
  double k_packing_sd = 0;
  double k_floor_z = 1.645;  // the interval reaches k_floor_z k_packing_sd either side (PackingScatter)
  double posterior_low = 0, posterior_high = 0;  // the posterior's own 90% interval, before that floor
  bool at_edge = false;                          // the interval touches the grid's end: widen the grid
};

// InputError when the shapes disagree, the grid has fewer than 2 points or a noise is not positive.
// With 3 seeds or more the interval reaches at least k_floor_z packing sd (k_packing_sd) on each side of the
// mode: the likelihood takes each observable's seed scatter as independent, but a packing that falls faster
// falls faster at every time, and the posterior alone can be several times narrower than the scatter of k
// over packings.
// `shrinkage` as the Predictive's. A clip's readings outnumber the degrees of freedom of a few seeds (15-33 of
// them against 6; Experiment::calibration_shrinkage): with the clip's own reading noise, as small as it is, the
// full covariance over-trusts the directions it has not seen, and the fits of 3 of 6 tiny null clips ran to
// the grid's end (docs/calibration.md). Its diagonal alone (1) does not.
CalibrationResult calibrate(const CalibrationData& data, double shrinkage = 0.0);

// The likelihood's predictive at any k in the grid's range: the seed mean and the pooled, inflated scatter
// interpolated linearly between grid points, plus the noise, and the Student t's degrees of freedom.
class Predictive {
 public:
  // `shrinkage` λ ∈ [0, 1] shrinks the seed covariance towards its diagonal, (1 − λ) C + λ diag(C): with
  // fewer degrees of freedom than observables C is singular and over-trusts the directions it has not seen.
  explicit Predictive(const CalibrationData& data, double shrinkage = 0.0);  // the checks of calibrate()
  Eigen::VectorXd mean(double k) const;
  Eigen::MatrixXd covariance(double k) const;
  // ln L of y under t(mu(k) + shift, Sigma(k) + diag(extra)), up to a constant; and the whitened residual
  // L⁻¹(y − mu − shift). `extra` (empty: none) is the variance of the shift, when it is itself estimated.
  double log_likelihood(double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
                        const Eigen::VectorXd& extra = Eigen::VectorXd()) const;
  Eigen::VectorXd whitened(double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
                           const Eigen::VectorXd& extra = Eigen::VectorXd()) const;
  double dof(double k) const;  // of the Student t at k (Welch–Satterthwaite with the noise)
  // Of a subset of the observables alone: infinite where every variance in it is a known one (the noise, or
  // a shared noise's floor standing for a scatter the runs did not reach).
  double dof(double k, const std::vector<Eigen::Index>& subset) const;
  // The variances at k without a factorisation: with the scatter shrunk to its diagonal (shrinkage 1) only.
  bool diagonal() const { return diagonal_; }
  Eigen::VectorXd variance(double k) const { return variance(k, Eigen::VectorXd()); }
  const std::vector<double>& grid() const { return k_; }
  size_t seeds() const { return seeds_; }
  const Eigen::VectorXd& seed_mean(size_t grid_index) const { return mean_[grid_index]; }

 private:
  std::pair<size_t, double> locate(double k) const;  // the grid interval and the fraction in it
  // The variance of the linear interpolation's own error at a fraction f of grid interval i, per observable:
  // (f(1 − f) h²/2)² times the squared second derivative of the seed mean in k, estimated at the interval's
  // interior ends.
  Eigen::VectorXd interpolation_variance(size_t i, double f) const;
  std::vector<Eigen::VectorXd> curvature2_;  // [grid point] the debiased squared second derivative (0 at an end)
  std::vector<double> k_;
  std::vector<Eigen::VectorXd> mean_;
  std::vector<Eigen::MatrixXd> pooled_;
  std::vector<double> dof_;
  Eigen::MatrixXd noise_;
  // With the scatter shrunk to its diagonal (λ = 1) the likelihood needs no factorisation: the variances alone.
  bool diagonal_ = false;
  std::vector<Eigen::VectorXd> pooled_diagonal_;
  std::vector<Eigen::VectorXd> estimated_diagonal_;  // pooled_diagonal_ where estimated from the seeds, 0 at a floor
  Eigen::VectorXd noise_diagonal_;
  Eigen::VectorXd variance(double k, const Eigen::VectorXd& extra) const;  // diagonal_ only
  size_t seeds_ = 0;
};

// ln of the multivariate Student t density, up to a constant, from ln det Σ, the squared whitened residual z²,
// ν degrees of freedom and m observables: −½ ln det Σ − ½ (ν + m) ln(1 + z²/ν); the Gaussian's beyond ν = 10⁴.
inline double student_log_density(double log_det, double z2, double nu, double m) {
  if (nu < 1e4) return -0.5 * log_det - 0.5 * (nu + m) * std::log1p(z2 / nu);
  return -0.5 * (z2 + log_det);
}

// One of the base's packings read as an experiment, against the base's other packings.
struct PseudoExperiment {
  std::shared_ptr<const Predictive> base;
  Eigen::VectorXd y;
  size_t grid_index = 0;  // the grid point its run is from
  size_t seed = 0;        // the seed left out (its index at every grid point)
};

struct LeaveOneSeedOut {
  std::vector<PseudoExperiment> experiments;
  // sqrt((1/m + 1/n)/(1 + 1/(n − 1))), m the data's drops: a pseudo-experiment is one drop against n − 1
  // seeds; the experiment is m drops against n. A fit's scatter over them times this is the experiment's.
  double to_full_base = 1;
};

// A fitted value's scatter over the base's packings read as experiments, and the reach of a 90% interval
// floored at it. The sd is censored_rms of the errors (times LeaveOneSeedOut::to_full_base); the reach is z
// of it, z the 95% quantile of Student's t on the degrees of freedom the errors carry (the prediction
// interval of a new value about a known centre, its sd estimated from ν values): the normal's 1.645 only
// when the sd is known. A packing is read at every grid point, and its errors there move together (a packing
// that falls faster falls faster at every k): ν is the number of errors over the design effect
// 1 + (m − 1) ρ, m errors a packing, ρ their correlation within a packing (estimated, within [0, 1]); from
// the packings' count (ρ = 1) to the errors' (ρ = 0).
struct PackingScatter {
  double sd = 0, z = 1.645;
  double reach() const { return z * sd; }
};
PackingScatter packing_scatter(const std::vector<double>& errors, const std::vector<double>& pinned_beyond,
                               const std::vector<size_t>& packing, double to_full_base);

// A fitted value's errors over the base's packings read as experiments, each with its packing and the grid
// point it was made at.
struct PackingErrors {
  std::vector<double> errors, pinned;  // fitted − made at; pinned_beyond of each (−1: not pinned)
  std::vector<size_t> packing, at;     // the packing left out, the grid point
  void add(double error, size_t seed, size_t grid_index = 0);  // a fit that cannot be pinned (a strength)
  // k fitted on `grid` from a run at grid[grid_index]: pinned where it lies at the grid's end.
  void add_k(double fitted, size_t grid_index, size_t seed, const std::vector<double>& grid);
};
PackingScatter packing_scatter(const PackingErrors& e, double to_full_base);

// k's scatter where k is fitted: packing_scatter of the errors made at the two grid points that bracket `k`
// (one where k is a grid point at the grid's end). A k response that flattens (a blob cohesion holds together
// whatever k) scatters the fits made there far wider than where it is steep: pooled over the grid, its flat
// end widened every interval.
PackingScatter k_scatter_at(double k, const std::vector<double>& grid, const PackingErrors& e, double to_full_base);

// The scatter of fitted values about the values they were made at (`errors`), where a fit can be pinned at
// an end of the range it was fitted over (a k fitted on the grid, whose packing would have taken it beyond):
// such a fit says only that its error reaches at least its distance to that end (`pinned_beyond`, the entry
// of each pinned fit; negative for the others). The maximum-likelihood sd of a zero-mean normal so censored:
// a pinned error contributes log Q(c / sd), Q the normal's upper tail, and one made at the end itself (c = 0)
// log 1/2 whatever the sd. With no fit pinned, the RMS. Counting a pinned fit as its distance to the end, as
// the RMS did, takes its error as 0 at a grid's end point, where half of the fits are pinned.
double censored_rms(const std::vector<double>& errors, const std::vector<double>& pinned_beyond);

// A fit's entry of `pinned_beyond` above: for a value fitted on [front, back] from one made at `made_at`, its
// distance to the end it is pinned at, or −1 when it lies inside.
double pinned_beyond(double fitted, double made_at, double front, double back);

// Every seed at every grid point, with one drop's own noise drawn onto it (a fixed stream: the result stays
// reproducible), against a Predictive of the other seeds with `shrinkage` (one drop each). None below 3 seeds.
LeaveOneSeedOut leave_one_seed_out(const CalibrationData& data, double shrinkage);

// calibrate() with the base's packings read as experiments already made (leave_one_seed_out of the same data
// and shrinkage), for a caller that uses them too.
CalibrationResult calibrate(const CalibrationData& data, double shrinkage, const LeaveOneSeedOut& pseudo);

}  // namespace cohesim::app
