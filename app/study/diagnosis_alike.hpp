// What a diagnosis says of its candidates beside their fits: the strength each would be named at (its
// detectable strength), and the candidates the data cannot tell apart (alike).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "app/study/diagnosis.hpp"

namespace cohesim::app::diag {

// Each candidate's detectable strength. For a signature linear in s (g per unit strength, sd_g the sd of its
// seed mean) the fitted mode's likelihood width is sigma_s = 1/|w⊥|, w = L⁻¹g whitened by the predictive at
// s, its component along k's own direction removed since k is refitted (the Fisher information of s with k
// profiled out) and widened by the chi-square's scale. The effect is named when both improvement tests pass,
// |ŝ| > z_c sigma_s and |ŝ| > z_c packing sd (z_c² the χ²₁ quantile at alpha/candidates), and its interval
// clears 0, |ŝ| beyond its floor's reach (CandidateFit::reach_at, z of the packing sd at the strength).
// The mode itself scatters about s by the larger of sigma_s and the packing sd at s, which grows with s where
// each packing responds by its own amount: named with probability 0.8 when s lies z = 0.8416 of that scatter
// beyond the larger threshold.
// `signature` is each candidate's response per unit strength, sigma0 the base's covariance at its k, dmu k's
// own direction in the observables there, `tail` the improvement test's level (alpha over the candidates).
void set_detectable_strengths(std::vector<CandidateFit>& which, const std::vector<Eigen::VectorXd>& signature,
                              const Eigen::MatrixXd& sigma0, const Eigen::VectorXd& dmu, double chi2_scale,
                              double tail);

// Candidates the data cannot tell apart: whitened signatures, with the direction of k projected out.
// `which` in the candidates' order, with their fits.
std::vector<DiagnosisResult::Alike> alike_candidates(const DiagnosisData& d, const std::vector<CandidateFit>& which,
                                                     const std::vector<Eigen::VectorXd>& signature,
                                                     const Eigen::MatrixXd& sigma0, const Eigen::VectorXd& dmu);

}  // namespace cohesim::app::diag
