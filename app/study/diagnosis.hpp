// The statistics of a gap diagnosis: where a simulation and an experiment disagree beyond the seed scatter
// and the measurement noise, which candidate effect explains the disagreement, and how far the gap shrinks.
//
// The base is a calibration ensemble (calibration.hpp): runs on a grid of k and several seeds, whose seed
// mean mu(k) and pooled scatter C(k) give the predictive y ~ t(mu(k), Sigma(k)), Sigma = diag(sigma_m^2) +
// (1 + 1/n) C(k). A candidate effect e adds its signature: runs at one grid point k_e with the effect at a
// strength s_e, paired seed by seed with the base's runs there (the same packings), give per seed
// g = (run_e − run_base)/s_e; their mean g_e and its variance V_e/n make the model mu(k) + s g_e with the
// covariance Sigma(k) + s² diag(V_e/n): linear in the strength (or, read at several strengths, interpolated
// between them: the mean response and its sd piecewise linear in s), the same at every k (the effect's response
// is taken not to depend on k over the calibrated range), and no more certain than its runs. Each candidate's k and s
// are fitted together on a fine grid, so a k that had absorbed part of the gap is given back. Candidates are ranked by
// the Akaike criterion against the base (AIC = −2 ln L + 2 × parameters, k alone: 1, k and s: 2).
//
// The posterior of s treats the observables' seed scatter as independent; a packing that falls faster is
// faster at every time, so it can be narrower than the strength's true scatter. Each of the base's seeds in
// turn is therefore read as an experiment without the effect, against the other seeds (a leave-one-out
// jackknife over packings, every grid point): the RMS of its fitted strength is the packing sd of s, and
// the reported 90% interval reaches at least z of it on each side of the mode, z Student's t on the degrees
// of freedom so few packings give (PackingScatter).
//
// Two effects at once (MixtureFit): every pair of candidates, their responses added (and their cross term
// where the two were read together, DiagnosisData::Joint), fitted with k; the best pair is named when it
// improves on the better of its two alone as a single candidate must on k alone.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/study/calibration.hpp"
#include "app/study/diagnosis_distributions.hpp"  // chi2_survival

namespace cohesim::app {

struct DiagnosisData {
  CalibrationData base;             // the k grid × seeds × observables, the measurement and its noise
  std::vector<std::string> metric;  // [observable], e.g. "front_velocity"
  std::vector<std::string> window;  // [observable], e.g. "acceleration" (time_window() names them)
  std::vector<double> time;         // [observable], s
  struct Candidate {
    std::string effect;
    double strength = 0;                    // the strength its signature runs used
    size_t grid_index = 0;                  // the base grid point they were run at
    std::vector<std::vector<double>> runs;  // [seed][observable], the first seeds of base.runs[grid_index], in order
    double max_strength = 0;                // the fit's range is [min_strength, max_strength] (0: 5 × strength)
    double min_strength = 0;                // < 0 for an effect of either sign
    // max_strength is the effect's largest physical strength (a blend weight's 1, a force's full value): a
    // mode there is a value the effect can take, not one pinned at the search's limit.
    bool top_is_physical = false;
    // Further strengths read (a measurement effect re-reads the base runs at no cost but their filming):
    // the response is then interpolated between the strengths read, 0 and `strength` included, and extended
    // linearly beyond the outermost, instead of scaled from `strength` alone. A reading rounded to pixels
    // or a time shift's response is not linear over the range.
    struct Level {
      double strength = 0;
      std::vector<std::vector<double>> runs;  // [seed][observable], paired as `runs`
    };
    std::vector<Level> more;
    // The case keys through which it acts: a candidate of the user's own, the keys it changes; a library
    // effect, the keys whose error acts alike (EffectInfo::acts_through). Two candidates sharing one are
    // flagged alike whatever their signatures.
    std::vector<std::string> acts_through;
    // A physical effect's weaker strengths give only the size of its response, not its pattern: the response
    // at s is the pattern read at `strength` times a scalar h(s), piecewise linear through h(0) = 0,
    // h(strength) = 1 and each weaker strength's projection on that pattern (whitened by the predictive sd).
    // A weaker strength's own pattern is mostly its packings' scatter (the pairs' difference does not shrink
    // with the effect), read as one number over all observables it is not. A stronger one is read as it is.
    bool scalar_response = false;
    // The fit's range: [min(0, min_strength), max_strength, or 5 × strength when that is 0].
    double lowest() const { return min_strength < 0 ? min_strength : 0.0; }
    double highest() const { return max_strength > 0 ? max_strength : 5 * strength; }
    // Every strength read, `strength` first and then `more`'s; the runs read at one of them (InputError at
    // another).
    std::vector<double> strengths_read() const;
    // The weakest strength read above 0 (infinite when none is).
    double weakest_read() const;
    const std::vector<std::vector<double>>& runs_at(double s) const;
    std::vector<std::vector<double>>& runs_at(double s);
  };
  std::vector<Candidate> candidates;
  // A measurement candidate read on a physical one's signature runs: the two effects at once, whose response
  // is not the sum of the two read apart (a time origin read on a released blob shifts each depth by the
  // release's speed times the shift too, which on the base's blob, at rest at the start, it does not). A
  // mixture of the two is fitted with their cross term, read here.
  struct Joint {
    size_t physical = 0, measurement = 0;  // indices into candidates
    double physical_strength = 0;          // one of the physical candidate's strengths read: the runs read again
    std::vector<Candidate::Level>
        levels;  // at each of the measurement's strengths read, [seed][observable] paired as its runs
  };
  std::vector<Joint> joints;
  double alpha = 0.01;  // the significance level of "a gap"
};

struct WindowGap {
  std::string metric, window;
  int observables = 0;
  double chi2 = 0, p = 1;  // of the standardised residuals at the base's best k
  bool significant = false;
};

struct CandidateFit {
  std::string effect;
  double strength = 0, low = 0, high = 0;  // posterior mode and 90% highest-density interval of s
  double k = 0;                            // the refitted k
  double k_low = 0, k_high = 0;            // its 90% interval (marginal over s), floored at k_packing_sd as s's is
  double k_packing_sd = 0;                 // the scatter of the refitted k over the base's packings
  double chi2 = 0, p = 1;                  // of the standardised residuals at (k, s)
  // Of the release frame's alone (the observables at t = 0: only the reading moves the blob there); 1 when
  // the experiment has none.
  double p_release_frame = 1;
  double gap_reduction = 0;  // 1 − chi2 / chi2 of the base, both read under the same variances: the
                             // base's and the fit's in turn, the mean of the two (diagnosis.cpp)
  double criterion = 0;      // AIC − AIC of the base (negative: better)
  double p_improvement = 1;  // against k alone: the larger of the likelihood ratio's (χ²₁ at chi2_scale)
                             // and (strength / packing sd)²'s (χ²₁)
  double packing_sd = 0;     // the scatter of the mode over the base's packings (0: fewer than 3 seeds)
  // The scatter at the mode, which the interval reaches z of (reach_at): the packing sd measured at the strengths
  // read too (each seed's run with the effect as an experiment), interpolated; at least packing_sd.
  double interval_sd = 0;
  // (strength read, the packing sd there) and (strength read, the interval floor's reach there: Student's t
  // on the degrees of freedom of that sd, times it; PackingScatter), 0 among them, in increasing strength.
  std::vector<std::pair<double, double>> sd_at, reach_at;
  // The smallest |strength| these data would name with 80% probability (the improvement test and the interval
  // clear of 0, with k refitted); infinite when k alone absorbs the signature, or the signature's own scatter
  // over the packings grows as fast as its mean. An effect weaker than this is
  // not excluded by "no significant gap": these data cannot decide it.
  double detectable = 0;
  bool at_range_end = false;  // the mode is pinned at the end of the fit's range
  bool explains = false;      // improves beyond alpha/candidates, leaves no gap (p ≥ alpha) and none in
                              // the release frame, shrinks the chi-square, 0 outside the interval, not
                              // pinned at the range's end
  // Why a fit that improves explains nothing, where the release frame or the chi-square decides it
  // ("it moves the release frame (p 0.0023)", "the gap does not shrink"); empty otherwise.
  std::string not_named_because;
  std::vector<double> residual;  // [observable] standardised, at (k, s)
  std::vector<double> mean, sd;  // [observable] the prediction at (k, s) and its sd (seeds, signature, noise)
  std::vector<double> signature, signature_sd;  // [observable] g per unit strength and the sd of its seed mean
};

// Two candidates at once, k and both strengths fitted together: an experiment with two effects in it, which
// neither alone explains. Every pair is fitted; the best is kept when it passes the likelihood-ratio screen
// against the better of its two alone.
struct MixtureFit {
  std::string a, b;  // a: the one that fits better alone
  double strength_a = 0, low_a = 0, high_a = 0, packing_sd_a = 0;
  double strength_b = 0, low_b = 0, high_b = 0, packing_sd_b = 0;
  // The packing sds the intervals are floored at: the scatter under no effect, or where the two were read
  // together (a joint pair) each seed's run with both read as an experiment, if larger (CandidateFit's).
  double interval_sd_a = 0, interval_sd_b = 0;
  double k = 0, chi2 = 0, p = 1, gap_reduction = 0;
  double p_release_frame = 1;                      // as a single candidate's
  double k_low = 0, k_high = 0, k_packing_sd = 0;  // k's 90% interval (marginal over both strengths) and packing sd
  double criterion = 0;                            // AIC − AIC of the base (k and two strengths: 3 parameters)
  double p_improvement = 1;   // against `a` alone: the largest p of the likelihood ratio's (χ²₁ at chi2_scale)
                              // and each strength's against its packing sd
  bool at_range_end = false;  // either strength pinned at its range's end
  bool joint = false;  // fitted with the two's cross term (DiagnosisData::Joint), not their responses added alone
  // Improves on `a` alone beyond alpha / (pairs tried), leaves no gap (nor in the release frame), shrinks the
  // chi-square, ΔAIC 2 below the best single candidate's, both intervals clear of 0, neither pinned.
  bool explains = false;
  std::string not_named_because;           // as a single candidate's
  std::vector<double> residual, mean, sd;  // [observable] at (k, s_a, s_b)
};

struct DiagnosisResult {
  double k = 0;  // the base's best k
  // Its 90% interval and its scatter over the base's packings, as calibrate() gives them.
  double k_low = 0, k_high = 0, k_packing_sd = 0;
  // It, or the leading candidate's refitted k, at an end of the grid: the best fit may lie beyond it, and a
  // strength fitted there may be standing in for k. Widen the grid.
  bool k_at_grid_end = false;
  double chi2 = 0, p = 1;  // of all observables at it, against m − 1 degrees of freedom, read at chi2_scale
  // A null chi-square's scale over its nominal distribution: the median over the base's packings read as
  // experiments (at least 1; 1 below 3 seeds). Observables that follow one another raise it: three readings of
  // one observable, 3. Every chi-square and p here is read at it.
  double chi2_scale = 1;
  // p < alpha, or some candidate improves the fit beyond alpha / (number of candidates): the omnibus test
  // alone has little power against a gap that lies in a few observables.
  bool gap = false;
  std::vector<double> residual;     // [observable] standardised, at k
  std::vector<double> mean, sd;     // [observable] the prediction at k and its sd (seeds and noise)
  std::vector<WindowGap> where;     // per metric and window
  std::vector<CandidateFit> which;  // ranked, best criterion first
  // Pairs of candidates the data cannot tell apart: whitened signatures nearly parallel (|cos| > 0.95 after k
  // is projected out; `by_fits` false), or both explaining the gap with criteria less than 2 apart (`by_fits`
  // true). `separating` names the observable where they differ most: their signatures, or their fits.
  struct Alike {
    std::string a, b, separating;
    double cosine = 0;           // of their whitened signatures, k projected out
    double delta_criterion = 0;  // |criterion(a) − criterion(b)|
    bool by_fits = false;
    bool by_keys = false;  // they act through a case key in common (Candidate::acts_through)
  };
  std::vector<Alike> alike;
  std::optional<MixtureFit> mixture;  // a pair that passed the screen (there is a gap, two candidates or more)
  std::string verdict;  // the effect named, "A + B" for a mixture that explains, "no significant gap", or "unexplained"
};

// The window of the blob's fall a time belongs to: acceleration (up to 0.2 s), deceleration (to 0.5 s),
// quasi-terminal (to 1 s), dispersion.
std::string time_window(double t);

// InputError when shapes disagree (calibration.hpp's checks and the candidates').
DiagnosisResult diagnose(const DiagnosisData& data);

}  // namespace cohesim::app
