// What a diagnosis says of its candidates beside their fits: the strength each would be named at (its
// detectable strength), and the candidates the data cannot tell apart (alike).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "app/study/diagnosis.hpp"

namespace cohesim::app::diag {

// Each candidate's detectable strength: the smallest |strength| an experiment made with that effect alone would
// be named at in 80% of draws, the rule diagnose names by simulated on the linear model of the signatures. Every
// candidate is fitted to the same draw, so an effect is detectable only where it also beats the others: a
// signature another candidate nearly copies is won half the time at most, and its detectable strength is
// infinite. Per draw: the whitened signatures w (the base's covariance, k's own direction taken out since k is
// refitted), each candidate's gain t_a² with t_a = (w_a/|w_a|)·y (0 for a one-sided one whose fit would go
// below 0); c named when its gain is the largest (every single fit has the same two parameters), beats the
// criterion's −2 and both improvement tests (t_c² > z_c² times the chi-square's scale, |ŝ| > z_c packing sd,
// z_c² the χ²₁ quantile at `tail`), with |ŝ| beyond its interval floor's reach and of the sign drawn. The noise
// is white in that space, scaled along c so that c's mode scatters by the larger of its likelihood width at s
// (the signature's own variance added to the base's) and the packings' sd at s, and along each rival by its own
// packing sd under no effect (at least the chi-square's scale). Only strengths inside the fit's range and up to
// the strongest the signature was read at are searched: a mode beyond the range would be pinned at its end and
// never named, and beyond the strongest read the response is extrapolated.
// `which` and `candidates` in the same order; `signature` each candidate's response per unit strength, sigma0
// the base's covariance at its k, dmu k's own direction in the observables there, `tail` the improvement
// test's level (alpha over the candidates).
void set_detectable_strengths(std::vector<CandidateFit>& which, const std::vector<DiagnosisData::Candidate>& candidates,
                              const std::vector<Eigen::VectorXd>& signature, const Eigen::MatrixXd& sigma0,
                              const Eigen::VectorXd& dmu, double chi2_scale, double tail);

// Candidates the data cannot tell apart: whitened signatures, with the direction of k projected out.
// `which` in the candidates' order, with their fits.
std::vector<DiagnosisResult::Alike> alike_candidates(const DiagnosisData& d, const std::vector<CandidateFit>& which,
                                                     const std::vector<Eigen::VectorXd>& signature,
                                                     const Eigen::MatrixXd& sigma0, const Eigen::VectorXd& dmu);

}  // namespace cohesim::app::diag
