// Which physical signatures `cohesim diagnose` runs again, and at what strength: a physical candidate's
// response is measured where its signature was run and extended linearly beyond the strongest, so a fit (or
// the interval about it) that reaches past that rests on an extrapolation until the signature is run there.
#pragma once

#include <functional>
#include <vector>

#include "app/diagnosis.hpp"
#include "engine/effect.hpp"

namespace cohesim::app {

// The step a strength run again is rounded to: a quarter of the effect's default (so that its runs are
// shared by every experiment whose fit rounds the same way).
double read_again_step(const EffectInfo& e);

// Per physical candidate (`physical`, the first of data.candidates), the strength to run its signature at
// again, or 0; empty when there is none. For the leading candidate and a screened pair's two, when the
// fitted strength lies beyond 1.25 times every strength read (then at the fit), or its interval does (then at
// the interval's top: the interval rests on the response extended linearly past its last read, and a
// response that saturates, as rolling resistance's does once it holds the contacts from rolling, would put
// the fit at the strongest read whatever the truth beyond it); rounded to the step, within the effect's
// physical top and below what the case accepts (`runnable`: a lubrication's range ends at half the neighbour
// skin), the next step down otherwise, never at or below a strength read. The pair's, where the leading
// candidate and a pair ask for the same effect.
std::vector<double> strengths_to_read_again(const DiagnosisResult& r, const DiagnosisData& d, const std::vector<const EffectInfo*>& physical,
                                            const std::function<bool(const EffectInfo&, double)>& runnable);

}  // namespace cohesim::app
