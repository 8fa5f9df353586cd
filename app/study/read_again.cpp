#include "app/study/read_again.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace cohesim::app {

double read_again_step(const EffectInfo& e) { return 0.25 * e.default_strength; }

namespace {
// A strength `s` below the weakest read, as a level to read: rounded to the step, at least one step; 0 when that
// is not weaker than every strength read or the case cannot run it.
double level_below(const EffectInfo& e, double s, double weakest,
                   const std::function<bool(const EffectInfo&, double)>& runnable) {
  const double step = read_again_step(e);
  const double at = std::max(1.0, std::round(s / step)) * step;
  return std::isfinite(weakest) && at < weakest * (1 - 1e-9) && runnable(e, at) ? at : 0.0;
}
}  // namespace

std::vector<double> strengths_to_read_again(const DiagnosisResult& r, const DiagnosisData& d,
                                            const std::vector<const EffectInfo*>& physical,
                                            const std::function<bool(const EffectInfo&, double)>& runnable) {
  if (!r.gap) return {};
  std::vector<double> strengths(physical.size(), 0.0);
  struct Fitted {
    std::string effect;
    double strength, top;  // the mode and its interval's top
  };
  std::vector<Fitted> fits;
  if (!r.which.empty()) fits.push_back({r.which.front().effect, r.which.front().strength, r.which.front().high});
  if (r.mixture)
    fits.push_back({r.mixture->a, r.mixture->strength_a, r.mixture->high_a}),
        fits.push_back({r.mixture->b, r.mixture->strength_b, r.mixture->high_b});
  bool any = false;
  for (size_t q = 0; q < physical.size(); ++q) {
    const DiagnosisData::Candidate& c = d.candidates[q];
    const std::vector<double> strengths_read = c.strengths_read();
    const double read = *std::max_element(strengths_read.begin(), strengths_read.end());
    const double step = read_again_step(*physical[q]);
    const double weakest = c.weakest_read();
    for (const auto& f : fits) {
      // A fit below half the weakest strength read rests on the response scaled down linearly from it to 0; a
      // response not linear there (a release's moves a blob more than in proportion at a fifth of its default)
      // is read at the fit, rounded to the step, at least one step.
      if (f.effect == c.effect && f.strength > 0 && f.strength < 0.5 * weakest && !(strengths[q] > 0))
        if (const double at = level_below(*physical[q], f.strength, weakest, runnable); at > 0)
          strengths[q] = at, any = true;
      if (f.effect != c.effect || !(f.top > 1.25 * read)) continue;
      const double s = f.strength > 1.25 * read ? f.strength : f.top;
      for (double n = std::min(std::round(s / step), std::floor(c.highest() / step + 1e-9));
           n * step > read * (1 + 1e-9); --n)
        if (runnable(*physical[q], n * step)) {
          strengths[q] = n * step, any = true;
          break;
        }
    }
  }
  return any ? strengths : std::vector<double>();
}

std::vector<double> strengths_to_read_for_power(const DiagnosisResult& r, const DiagnosisData& d,
                                                const std::vector<const EffectInfo*>& physical,
                                                const std::function<bool(const EffectInfo&, double)>& runnable) {
  std::vector<double> strengths(physical.size(), 0.0);
  bool any = false;
  for (size_t q = 0; q < physical.size(); ++q) {
    const DiagnosisData::Candidate& c = d.candidates[q];
    const auto fit =
        std::find_if(r.which.begin(), r.which.end(), [&](const CandidateFit& f) { return f.effect == c.effect; });
    if (fit == r.which.end() || !std::isfinite(fit->detectable) || !(fit->detectable > 0)) continue;
    if (const double at = level_below(*physical[q], fit->detectable, c.weakest_read(), runnable); at > 0)
      strengths[q] = at, any = true;
  }
  return any ? strengths : std::vector<double>();
}

std::vector<bool> physical_to_run_on_more_packings(const DiagnosisResult& r, const DiagnosisData& d, size_t physical,
                                                   size_t packings) {
  if (!r.gap || !r.mixture || !r.mixture->explains) return {};
  std::vector<bool> more(physical, false);
  bool any = false;
  for (size_t q = 0; q < physical; ++q) {
    const DiagnosisData::Candidate& c = d.candidates[q];
    if ((c.effect == r.mixture->a || c.effect == r.mixture->b) && c.runs.size() < packings) more[q] = any = true;
  }
  return any ? more : std::vector<bool>();
}

}  // namespace cohesim::app
