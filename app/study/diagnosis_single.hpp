// One candidate alone: its response read from its runs at every strength read (paired with the base's runs of
// the same seeds), k and its strength fitted together on the fine k grid and the strength's grid, their marginal
// posteriors and 90% intervals floored at their packing sds, and the tests its naming passes (cohesim diagnose's
// `which`).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_context.hpp"
#include "app/study/diagnosis_response.hpp"

namespace cohesim::app::diag {

struct SingleFit {
  CandidateFit fit;
  Eigen::VectorXd signature;               // the response per unit strength, at the candidate's own strength
  std::vector<Read> reads;                 // the response at every strength read, 0 included, in order
  std::vector<std::vector<Read>> without;  // [seed] the same without that seed's runs (empty: one seed)
  std::vector<double> s_grid;              // the strengths its fit ranges over
};

SingleFit fit_single(const FitContext& context, const DiagnosisData::Candidate& candidate);

}  // namespace cohesim::app::diag
