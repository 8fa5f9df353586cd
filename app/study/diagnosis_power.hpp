// The power table: for each candidate, the strength an experiment with these observables and noise would
// detect (CandidateFit::detectable, 80% power) beside the strengths the effect takes in a real experiment
// (EffectInfo::realistic_low / realistic_high), and the share of that realistic range it can tell. A user
// reads from it which causes an experiment can and cannot tell apart before (cohesim diagnose --power) or
// after a diagnosis.
#pragma once

#include <string>
#include <vector>

#include "app/study/diagnosis.hpp"

namespace cohesim::app {

struct PowerRow {
  std::string effect, unit;
  double detectable = 0;   // infinite: k absorbs it, never detectable
  bool has_range = false;  // a library effect (a candidate of the user's own has no realistic range)
  double realistic_low = 0, realistic_high = 0;
  double share = 0;  // of the realistic range, taken as uniform, the part with |s| >= detectable (0 to 1)
};

// The share of strengths s uniform on [low, high] with |s| >= detectable: 1 when every realistic strength
// is detectable, 0 when none is (or the range is empty).
double detectable_share(double detectable, double low, double high);

// One row per candidate of the diagnosis, in the registry's order (the user's own candidates last).
std::vector<PowerRow> power_table(const std::vector<CandidateFit>& which);

}  // namespace cohesim::app
