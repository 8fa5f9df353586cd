// The checks of one fit: its prediction and residuals, how far it shrinks the base's gap, and why a fit
// that improves still explains nothing.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "app/study/calibration.hpp"

namespace cohesim::app::diag {

// The prediction at k with a shift of variance `extra`: per observable its mean, sd and y's standardised
// residual.
void predict(const Predictive& base, double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
             const Eigen::VectorXd& extra, std::vector<double>& mean, std::vector<double>& sd,
             std::vector<double>& residual);

// How far a fit at (k, shift, extra) shrinks the base's gap at k0: its residuals' chi-square against the
// base's, both read under the same variances, the base's at k0 and the fit's at k (with its response's own
// variance) in turn, the mean of the two reductions. Each model's residuals read under its own variances would
// compare them in different units: a base whose k sits where the packings scatter most (the blob beginning to
// break up) has a small chi-square for its large variances, not for small residuals, and a fit at a k where
// they scatter less would seem to widen the gap it closes. A fit that raises the likelihood only through a k
// whose seeds scatter less, its residuals no smaller, shrinks nothing under either.
double gap_reduction(const Predictive& base, const Eigen::VectorXd& y, double k0, double k,
                     const Eigen::VectorXd& shift, const Eigen::VectorXd& extra);

// Why a fit that improves (`improves`) explains nothing, where one of the last two tests decides it: the
// release frame's, or the chi-square's; empty otherwise.
std::string not_named_because(bool improves, double p_release_frame, double gap_reduction, double alpha);

}  // namespace cohesim::app::diag
