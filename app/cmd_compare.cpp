// `cohesim compare RUN_DIR --table FILE`: a run against a measured velocity table (the paper's Table 3),
// read the way the table was measured (its `# quantity:` line: front_interval, front_cumulative or
// centroid), on the table's times. Writes DIR/comparison.csv (time, measured, simulated, difference) and
// DIR/summary.json (mean absolute and relative difference, RMS), and prints the table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct CompareOptions {
  std::string run_dir, table, out;
};

struct VelocityTable {
  std::string quantity = "front_interval";
  std::vector<double> time, velocity;  // s; m/s, positive down
};

VelocityTable read_table(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError("velocity table " + path + " does not exist");
  VelocityTable t;
  std::istringstream in(read_file(path));
  std::string line;
  bool header = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto q = line.find("quantity:");
      if (q != std::string::npos) {
        std::istringstream v(line.substr(q + 9));
        v >> t.quantity;
      }
      continue;
    }
    if (!header) {
      if (line.rfind("time_s,velocity_m_s", 0) != 0) throw InputError(path + ":" + std::to_string(n) + ": expected the header time_s,velocity_m_s");
      header = true;
      continue;
    }
    double a = 0, b = 0;
    char tail = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf%c", &a, &b, &tail) != 2) throw InputError(path + ":" + std::to_string(n) + ": not time_s,velocity_m_s");
    if (!t.time.empty() && a <= t.time.back()) throw InputError(path + ":" + std::to_string(n) + ": times must increase");
    t.time.push_back(a), t.velocity.push_back(b);
  }
  if (t.time.empty()) throw InputError(path + ": no rows");
  if (t.quantity != "front_interval" && t.quantity != "front_cumulative" && t.quantity != "centroid")
    throw InputError(path + ": quantity '" + t.quantity + "' (front_interval, front_cumulative, centroid)");
  return t;
}

// metrics.csv as columns.
struct Metrics {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double at(double time, const std::string& column) const {  // linear interpolation in time
    const size_t c = size_t(std::find(names.begin(), names.end(), column) - names.begin());
    if (c >= names.size()) throw InputError("metrics.csv has no column " + column);
    if (rows.empty() || time < rows.front()[0] - 1e-9 || time > rows.back()[0] + 1e-9)
      throw InputError("the run does not cover t = " + std::to_string(time) + " s");
    size_t i = 1;
    while (i < rows.size() && rows[i][0] < time) ++i;
    if (i >= rows.size()) return rows.back()[c];
    const double t0 = rows[i - 1][0], t1 = rows[i][0], f = t1 > t0 ? (time - t0) / (t1 - t0) : 0.0;
    return rows[i - 1][c] * (1 - f) + rows[i][c] * f;
  }
};

Metrics read_metrics(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + " does not exist: not a run directory");
  Metrics m;
  std::istringstream in(read_file(file.string()));
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) m.names.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::strtod(c.c_str(), nullptr));
    if (row.size() == m.names.size()) m.rows.push_back(row);
  }
  if (m.rows.empty()) throw InputError(file.string() + " has no rows");
  return m;
}

int compare(const CompareOptions& o) {
  if (o.table.empty()) throw InputError("give --table FILE (a measured velocity table)");
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir)) throw InputError("run directory " + o.run_dir + " does not exist");
  const Metrics m = read_metrics(dir / "metrics.csv");
  const VelocityTable t = read_table(o.table);
  std::ostringstream csv;
  csv.precision(6);
  csv << "time_s,measured_m_s,simulated_m_s,difference_m_s,relative_difference\n";
  double sum_abs = 0, sum_rel = 0, sum_sq = 0;
  std::string table = "| t (s) | measured (m/s) | cohesim (m/s) | difference |\n|---|---|---|---|\n";
  for (size_t i = 0; i < t.time.size(); ++i) {
    const double ti = t.time[i];
    double sim = 0;
    if (t.quantity == "front_interval") {  // s/t over the interval since the previous row (or the release)
      const double from = i ? t.time[i - 1] : 0.0;
      sim = (m.at(from, "front_z_m") - m.at(ti, "front_z_m")) / (ti - from);
    } else if (t.quantity == "front_cumulative") {
      sim = (m.at(0.0, "front_z_m") - m.at(ti, "front_z_m")) / ti;
    } else {
      sim = -m.at(ti, "centroid_vz_m_s");
    }
    const double d = sim - t.velocity[i], rel = d / t.velocity[i];
    sum_abs += std::fabs(d), sum_rel += std::fabs(rel), sum_sq += d * d;
    csv << ti << "," << t.velocity[i] << "," << sim << "," << d << "," << rel << "\n";
    char row[128];
    std::snprintf(row, sizeof row, "| %.2f | %.4f | %.4f | %+.4f (%+.0f%%) |\n", ti, t.velocity[i], sim, d, 100 * rel);
    table += row;
  }
  const double n = double(t.time.size());
  nlohmann::json j = {{"run", o.run_dir}, {"table", o.table}, {"quantity", t.quantity}, {"points", t.time.size()},
                      {"mean_abs_difference_m_s", sum_abs / n}, {"mean_relative_difference", sum_rel / n},
                      {"rms_difference_m_s", std::sqrt(sum_sq / n)}};
  // Everything computed: only now is anything written (or printed).
  const fs::path out = o.out.empty() ? dir / "comparison" : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError("cannot create the output folder " + out.string());
  std::fputs(table.c_str(), stdout);
  write_file_atomically((out / "comparison.csv").string(), csv.str());
  write_file_atomically((out / "summary.json").string(), j.dump(2) + "\n");
  std::printf("\n%s, %zu points: mean |difference| %.4f m/s (%.0f%%), RMS %.4f m/s; %s\n", t.quantity.c_str(),
              t.time.size(), sum_abs / n, 100 * sum_rel / n, std::sqrt(sum_sq / n), out.string().c_str());
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto* sub = app.add_subcommand("compare", "Compare a run with a measured velocity table (e.g. the paper's Table 3)");
  auto o = std::make_shared<CompareOptions>();
  sub->add_option("run_dir", o->run_dir, "Run directory (from cohesim run)")->required();
  sub->add_option("--table", o->table, "Velocity table CSV: time_s,velocity_m_s and a '# quantity:' line (assets/paper/table3.csv)");
  sub->add_option("--out", o->out, "Folder for comparison.csv and summary.json (default: RUN_DIR/comparison)");
  return [o] { return compare(*o); };
}

}  // namespace cohesim::app
