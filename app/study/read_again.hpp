// Which physical signatures `cohesim diagnose` runs again, at what strength or on which packings: a physical
// candidate's response is measured where its signature was run and extended linearly beyond the strongest, so
// a fit (or the interval about it) that reaches past that rests on an extrapolation until the signature is run
// there; and a pair's two strengths rest on the packings their signatures were run on.
#pragma once

#include <functional>
#include <vector>

#include "app/study/diagnosis.hpp"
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
// skin), the next step down otherwise, never at or below a strength read. And when the fitted strength lies
// below half the weakest strength read (the response there is the read pattern scaled down linearly to 0): at
// the fit, rounded to the step and at least one step, when that is weaker than every strength read. The pair's,
// where the leading candidate and a pair ask for the same effect.
std::vector<double> strengths_to_read_again(const DiagnosisResult& r, const DiagnosisData& d,
                                            const std::vector<const EffectInfo*>& physical,
                                            const std::function<bool(const EffectInfo&, double)>& runnable);

// Per physical candidate (`physical`, the first of data.candidates), the strength to run its signature at again
// for its detectable strength, or 0; empty when there is none. A detectable strength below the weakest strength
// read is claimed from the response scaled down linearly from it to 0, and a response not linear there is not
// what an experiment at that strength shows: a cohesion range holds the nearest pairs first, and at half its
// default moves a blob two to four times as far as half its default's response, the way a larger k does. It is
// read at the detectable strength, rounded to the step and at least one step, when that is weaker than every
// strength read and runnable.
std::vector<double> strengths_to_read_for_power(const DiagnosisResult& r, const DiagnosisData& d,
                                                const std::vector<const EffectInfo*>& physical,
                                                const std::function<bool(const EffectInfo&, double)>& runnable);

// Per physical candidate (the first `physical` of data.candidates), whether to run its signature on the base's
// packings it was not run on, up to `packings`, at every strength it was read at: a physical member of the
// pair named. A pair is fixed along its two signatures only by what differs between them, and where these
// are nearly parallel (a release and a late time origin: cosine −0.996) that difference is what a packing
// moves most: read on two packings, the pair fell short of the truth on both draws of the withheld-effect
// benchmark, and read on three it held it on both. Empty when there is none.
std::vector<bool> physical_to_run_on_more_packings(const DiagnosisResult& r, const DiagnosisData& d, size_t physical,
                                                   size_t packings);

}  // namespace cohesim::app
