// `cohesim validate`: the long validations of the liquid and the coupling against known answers, written as
// a Markdown table (DIR/validation.md) and printed. The test suite runs short versions of the same flows.
//   fluid      the Taylor–Green vortex: convergence order, divergence after each projection
//   terminal   a lone 85 °C particle on 2 mm and 1 mm cells against Di Felice's terminal velocity
//   batch      batch settling at φ = 0.1 … 0.4: the Richardson–Zaki exponent
//   momentum   the drag exchange of a falling blob, the rest of a settled suspension
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "app/cli/commands.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/simulation.hpp"
#include "engine/validation.hpp"

namespace cohesim::app {
namespace {

struct Report {
  std::ostringstream md;
  void section(const std::string& title, const std::string& header) {
    md << "\n### " << title << "\n\n" << header << "\n";
    std::printf("\n%s\n%s\n", title.c_str(), header.c_str());
    std::fflush(stdout);
  }
  void row(const std::string& line) {
    md << line << "\n";
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
};

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buf[400];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

void fluid_checks(Report& r) {
  r.section("Liquid alone: Taylor–Green vortex (free-slip box, T = 0.5 s)",
            "| U | n = 16 | n = 32 | n = 64 | order 16→32 | order 32→64 | max RMS divergence after a projection |\n"
            "|---|---|---|---|---|---|---|");
  for (double U : {0.01, 1e-5}) {
    const auto a = taylor_green(16, U), b = taylor_green(32, U), c = taylor_green(64, U);
    r.row(fmt("| %.0e m/s | %.3e | %.3e | %.3e | ", U, a.error, b.error, c.error) +
          fmt("%.2f | %.2f | %.2e 1/s (tolerance 1e-8) |", std::log2(a.error / b.error), std::log2(b.error / c.error),
              std::max({a.max_divergence, b.max_divergence, c.max_divergence})));
  }
}

void terminal_checks(Report& r) {
  const double vt = difelice_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81);
  const double sn = schiller_naumann_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81);
  r.section("A lone 85 °C particle (d = 530 µm) settling in still liquid, two-way coupled, after 0.3 s",
            "| cells | settling speed | against Di Felice's " + fmt("%.4f", vt) + " m/s | against Schiller–Naumann's " +
                fmt("%.4f", sn) + " m/s |\n|---|---|---|---|");
  for (int cells : {30, 60}) {
    const Case c = case_from_toml_text("[grid]\ncells = [" + std::to_string(cells) + ", " + std::to_string(cells) +
                                           ", " + std::to_string(cells * 10 / 3) + "]\n",
                                       "lone.toml");
    const double v = lone_particle_speed(c, 0.3);
    r.row(fmt("| %.0f mm | %.5f m/s | %+.1f%% | %+.1f%% |", 60.0 / cells, v, 100 * (v / vt - 1), 100 * (v / sn - 1)));
  }
}

// Di Felice's drag in model A at solid fraction φ: the pressure gradient carries φ of the buoyant weight W,
// so β(ε, Re) u_slip = εW with u_slip = v/ε; v/v_t of a uniform suspension.
double model_a_hindered_ratio(double phi) {
  const double d = 530e-6, rho = 700, mu = 0.591e-3, nu = mu / rho,
               W = (853 - rho) * std::numbers::pi / 6 * d * d * d * 9.81;
  auto speed = [&](double eps) {
    double lo = 1e-9, hi = 1.0;
    for (int i = 0; i < 200; ++i) {
      const double u = 0.5 * (lo + hi), re = d * eps * u / nu;
      const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2), lg = 1.5 - std::log10(re);
      const double chi = 3.7 - 0.65 * std::exp(-0.5 * lg * lg);
      (0.125 * cd * rho * std::numbers::pi * d * d * std::pow(eps, 2 - chi) * u * u < eps * W ? lo : hi) = u;
    }
    return eps * lo;
  };
  return speed(1.0 - phi) / speed(1.0);
}

void batch_checks(Report& r, bool quick) {
  const Case base = case_from_toml_text("[grid]\ncells = [5, 5, 20]\n", "batch.toml");
  const double vt = difelice_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81);
  const double t_end = quick ? 0.3 : 0.5;
  r.section("Batch settling: a homogeneous suspension in a closed 10 x 10 x 40 mm column (2 mm cells, free-slip walls)",
            "| solid fraction | particles | bulk settling speed v | v / v_t | model A's v / v_t | interface speed "
            "(99th percentile) |\n"
            "|---|---|---|---|---|---|");
  std::vector<BatchSettlingResult> runs;
  for (double phi : {0.1, 0.2, 0.3, 0.4}) {
    const BatchSettlingResult b = batch_settling(base, phi, 0.1, t_end);
    runs.push_back(b);
    r.row(fmt("| %.3f | %.0f | %.5f m/s | %.3f | ", b.solid_fraction, double(b.particles), b.bulk_speed,
              b.bulk_speed / vt) +
          fmt("%.3f | %.5f m/s |", model_a_hindered_ratio(b.solid_fraction), b.interface_speed));
  }
  const double lone = lone_particle_speed(case_from_toml_text("[grid]\ncells = [30, 30, 100]\n", "lone.toml"), 0.3);
  r.row(fmt(
      "\nRichardson–Zaki exponent n (v = v_t (1 − φ)^n, least squares over φ = 0.1–0.4): %.2f with v_t = Di Felice's "
      "%.4f m/s, %.2f with v_t = the lone particle on this grid (%.4f m/s); expected 3.2–3.9.",
      richardson_zaki_exponent(runs, vt), vt, richardson_zaki_exponent(runs, lone), lone));
}

void momentum_checks(Report& r) {
  r.section("Momentum", "| check | result |\n|---|---|");
  Case c = case_from_toml_text(
      "[particles]\ncount = 1000\nblob_diameter = 0.006\nblob_height = 0.006\n[grid]\ncells = [30, 30, 100]\n",
      "exchange.toml");
  Simulation sim(c, initial_particles(c));
  double worst = 0.0;
  sim.advance(100);
  for (int step = 0; step < 200; ++step) {
    sim.advance(100);
    worst = std::max(worst, sim.coupling()->momentum_exchange_error());
  }
  r.row(
      fmt("| drag the liquid receives vs drag on the particles, 1000-particle blob, 200 coupling steps | largest "
          "|sum| / |drag| = %.1e |",
          worst));
}

}  // namespace

Command add_validate_command(CLI::App& app) {
  struct Args {
    std::string out = "validation";
    std::vector<std::string> only;
    bool quick = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub =
      app.add_subcommand("validate", "Run the long validations of the liquid and the coupling (a Markdown report)");
  sub->add_option("--out", a->out, "Folder for validation.md");
  sub->add_option("--only", a->only, "Some of: fluid, terminal, batch, momentum")->delimiter(',');
  sub->add_flag("--quick", a->quick, "Shorter batch-settling runs");
  return [a] {
    auto wanted = [&](const std::string& name) {
      return a->only.empty() || std::find(a->only.begin(), a->only.end(), name) != a->only.end();
    };
    for (const auto& name : a->only)
      if (name != "fluid" && name != "terminal" && name != "batch" && name != "momentum")
        throw InputError("--only: unknown validation '" + name + "' (fluid, terminal, batch, momentum)");
    Report r;
    r.md << "## cohesim validate\n";
    if (wanted("fluid")) fluid_checks(r);
    if (wanted("terminal")) terminal_checks(r);
    if (wanted("momentum")) momentum_checks(r);
    if (wanted("batch")) batch_checks(r, a->quick);
    make_directories(a->out);
    write_file_atomically(a->out + "/validation.md", r.md.str());
    std::printf("\n%s/validation.md\n", a->out.c_str());
    return 0;
  };
}

}  // namespace cohesim::app
