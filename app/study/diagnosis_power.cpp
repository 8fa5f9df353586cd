#include "app/study/diagnosis_power.hpp"

#include <algorithm>
#include <cmath>

#include "engine/effect.hpp"

namespace cohesim::app {

double detectable_share(double detectable, double low, double high) {
  if (!(high > low)) return 0.0;
  if (!std::isfinite(detectable)) return 0.0;
  const double d = std::max(0.0, detectable);
  // The part of [low, high] outside (−d, d): above d plus below −d.
  const double above = std::max(0.0, high - std::max(low, d));
  const double below = std::max(0.0, std::min(high, -d) - low);
  return (above + below) / (high - low);
}

std::vector<PowerRow> power_table(const std::vector<CandidateFit>& which) {
  // In the registry's order, the user's own candidates after it: a table to read down, whatever the ranking.
  const auto& registry = effect_registry();
  auto place = [&](const CandidateFit& f) {
    const EffectInfo* e = find_effect(f.effect);
    return e ? size_t(e - registry.data()) : registry.size();
  };
  std::vector<const CandidateFit*> order;
  for (const CandidateFit& f : which) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(), [&](auto* a, auto* b) { return place(*a) < place(*b); });
  std::vector<PowerRow> rows;
  for (const CandidateFit* fit : order) {
    const CandidateFit& f = *fit;
    PowerRow row;
    row.effect = f.effect, row.detectable = f.detectable;
    if (const EffectInfo* e = find_effect(f.effect); e && !e->named_only) {
      row.unit = e->unit, row.has_range = true;
      row.realistic_low = e->realistic_low, row.realistic_high = e->realistic_high;
      row.share = detectable_share(f.detectable, e->realistic_low, e->realistic_high);
    } else if (e) {
      row.unit = e->unit;  // a model error: no realistic strength at all
    } else {
      row.unit = "x the change";
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace cohesim::app
