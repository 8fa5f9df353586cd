#include "app/study/diagnosis_response.hpp"

#include <algorithm>
#include <string>

#include "engine/errors.hpp"

namespace cohesim::app::diag {

Read paired_read(double s, const Eigen::VectorXd& sum, const Eigen::VectorXd& sum2, double n) {
  const Eigen::VectorXd mean = sum / n;
  const Eigen::VectorXd var = n > 1 ? Eigen::VectorXd(((sum2 / n - mean.cwiseProduct(mean)) / (n - 1)).cwiseMax(0.0))
                                    : Eigen::VectorXd::Zero(sum.size());
  return {s, mean, var.cwiseSqrt()};
}

void response_at(const std::vector<Read>& reads, double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra) {
  size_t a = 0;
  while (a + 2 < reads.size() && s > reads[a + 1].s) ++a;
  const Read &lo = reads[a], &hi = reads[a + 1];
  const double f = (s - lo.s) / (hi.s - lo.s);
  shift = lo.mean + f * (hi.mean - lo.mean);
  const Eigen::VectorXd sd = (lo.sd + f * (hi.sd - lo.sd)).cwiseAbs();
  extra = sd.cwiseProduct(sd);
}

Tabulated tabulate(const std::vector<Read>& reads, const std::vector<double>& s_grid) {
  Tabulated t{s_grid, {}, {}};
  for (double s : s_grid) {
    Eigen::VectorXd shift, extra;
    response_at(reads, s, shift, extra);
    t.shift.push_back(shift), t.extra.push_back(extra);
  }
  return t;
}

std::vector<const DiagnosisData::Joint*> joints_of(const DiagnosisData& d, size_t a, size_t b) {
  std::vector<const DiagnosisData::Joint*> joints;
  for (const auto& j : d.joints)
    if ((j.physical == a && j.measurement == b) || (j.physical == b && j.measurement == a)) joints.push_back(&j);
  return joints;
}

std::optional<Cross> cross_term(const DiagnosisData& d, size_t a, size_t b, const std::vector<double>& grid_a,
                                const std::vector<double>& grid_b, size_t left) {
  const std::vector<const DiagnosisData::Joint*> joints = joints_of(d, a, b);
  if (joints.empty()) return std::nullopt;
  Cross x;
  x.physical_is_a = joints.front()->physical == a;
  const DiagnosisData::Candidate &phys = d.candidates[joints.front()->physical],
                                 &meas = d.candidates[joints.front()->measurement];
  const std::vector<double>& grid_p = x.physical_is_a ? grid_a : grid_b;
  const std::vector<double>& grid_m = x.physical_is_a ? grid_b : grid_a;
  const auto& paired = d.base.runs[phys.grid_index];
  const Eigen::Index m = Eigen::Index(d.base.measured.size());
  auto row = [&](const std::vector<double>& v) {
    if (Eigen::Index(v.size()) != m)
      throw InputError("diagnosis: a joint reading gives " + std::to_string(v.size()) + " observables");
    return Eigen::Map<const Eigen::VectorXd>(v.data(), m);
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m);
  std::vector<std::pair<double, Tabulated>> levels{{0.0, tabulate({{0.0, zero, zero}, {1.0, zero, zero}}, grid_m)}};
  for (const DiagnosisData::Joint* j : joints) {
    const auto& alone = phys.runs_at(j->physical_strength);
    std::vector<Read> reads{{0.0, zero, zero}};
    for (const auto& level : j->levels) {
      const auto& measured = meas.runs_at(level.strength);
      const size_t runs = level.runs.size(), n = runs - (left < runs ? 1 : 0);
      if (n < 1 || runs > alone.size() || runs > measured.size())
        throw InputError("diagnosis: a joint reading of " + meas.effect + " has another number of runs");
      Eigen::VectorXd sum = zero, sum2 = zero;
      for (size_t q = 0; q < runs; ++q) {
        if (q == left) continue;
        const Eigen::VectorXd one = row(level.runs[q]) - row(alone[q]) - row(measured[q]) + row(paired[q]);
        sum += one, sum2 += one.cwiseProduct(one);
      }
      reads.push_back(paired_read(level.strength, sum, sum2, double(n)));
    }
    std::sort(reads.begin(), reads.end(), [](const Read& p, const Read& q) { return p.s < q.s; });
    levels.emplace_back(j->physical_strength, tabulate(reads, grid_m));
  }
  std::sort(levels.begin(), levels.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  for (auto& level : levels) x.at.push_back(std::move(level.second));
  for (double s : grid_p) {
    size_t k = 0;
    while (k + 2 < levels.size() && s > levels[k + 1].first) ++k;
    x.lo.push_back(k), x.f.push_back((s - levels[k].first) / (levels[k + 1].first - levels[k].first));
  }
  return x;
}

}  // namespace cohesim::app::diag
