#include "engine/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "engine/checkpoint.hpp"
#include "engine/cores.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/liquid_output.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/metrics.hpp"
#include "engine/particle_csv.hpp"
#include "engine/run_manifest.hpp"
#include "engine/simulation.hpp"
#include "engine/version.hpp"
#include "engine/vtk_writer.hpp"

namespace fs = std::filesystem;

namespace cohesim {
namespace {

using Clock = std::chrono::steady_clock;

// Whole multiples of the coupling interval (one DEM step without the liquid).
int64_t steps_of(double interval, double dt, int64_t coupling) {
  return std::max<int64_t>(1, std::llround(interval / (dt * double(coupling)))) * coupling;
}

std::string hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const auto s = int64_t(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", (long long)(s / 3600), (long long)(s / 60 % 60),
                (long long)(s % 60));
  return buf;
}

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)v);
  return buf;
}

bool is_empty_dir(const fs::path& p) {
  return fs::is_directory(p) && fs::directory_iterator(p) == fs::directory_iterator();
}

// Every file and folder under DIR, by its path inside it.
std::vector<std::string> contents(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(entry.path(), dir).generic_string());
  return names;
}

// Refuses a directory the mode may not use; changes nothing.
void check_directory(const fs::path& dir, DirectoryMode mode) {
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (ec) throw InputError("run directory '" + dir.string() + "' cannot be used: " + ec.message());
  if (exists && !fs::is_directory(dir)) throw InputError("run directory '" + dir.string() + "' is a file");
  const bool occupied = exists && !is_empty_dir(dir);
  switch (mode) {
    case DirectoryMode::fresh:
      if (occupied)
        throw InputError("run directory '" + dir.string() +
                         "' exists and is not empty: use --force to replace it or --resume to continue it");
      break;
    case DirectoryMode::replace:
      if (!occupied) break;
      if (RunManifest::load(dir)) break;  // --force removes what the manifest lists
      if (!fs::exists(dir / "case.toml"))
        throw InputError("--force: '" + dir.string() +
                         "' is not a cohesim run directory (no case.toml); "
                         "refusing to delete it");
      // A run directory made before manifests: only the names a run directory holds.
      for (const auto& name : contents(dir))
        if (!is_documented_run_file(name))
          throw InputError("--force: '" + dir.string() + "' holds '" + name +
                           "', which no cohesim command writes; refusing to delete the directory's files");
      break;
    case DirectoryMode::resume:
      if (!exists) throw InputError("--resume: run directory '" + dir.string() + "' does not exist");
      if (!fs::exists(dir / "case.toml"))
        throw InputError("--resume: '" + dir.string() + "' has no case.toml: not a cohesim run directory");
      if (!fs::exists(dir / "checkpoint.bin"))
        throw InputError("--resume: '" + dir.string() + "' has no checkpoint.bin to continue from");
      break;
  }
}

// Removes what cohesim wrote into DIR: the files its manifest lists, or in a directory made before manifests
// its documented names (check_directory has made sure there is nothing else), then the folders left empty.
void remove_run_files(const fs::path& dir) {
  std::vector<std::string> names;
  if (auto m = RunManifest::load(dir)) {
    for (const auto& [name, e] : m->entries()) names.push_back(name);
    names.push_back(RunManifest::kFileName);
  } else {
    names = contents(dir);
  }
  std::vector<fs::path> folders;
  for (const auto& name : names) {
    const fs::path p = dir / name;
    if (fs::is_directory(p))
      folders.push_back(p);
    else
      fs::remove(p);
    for (fs::path up = fs::path(name).parent_path(); !up.empty(); up = up.parent_path()) folders.push_back(dir / up);
  }
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
    return a.string().size() > b.string().size();  // the deepest first
  });
  for (const auto& f : folders)
    if (is_empty_dir(f)) fs::remove(f);
}

// Empties (replace) and creates the directory, once everything that could fail on bad input has passed.
void prepare_directory(const fs::path& dir, DirectoryMode mode) {
  check_directory(dir, mode);
  if (mode == DirectoryMode::resume) return;
  if (mode == DirectoryMode::replace && fs::exists(dir)) remove_run_files(dir);
  std::error_code ec;
  fs::create_directories(dir / "snapshots", ec);
  if (ec) throw InputError("run directory '" + dir.string() + "' cannot be created: " + ec.message());
}

// The run directory can be made: its nearest existing ancestor is a directory this process may write in.
void check_creatable(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  while (!p.empty() && !fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec))
    throw InputError("run directory '" + dir.string() + "' cannot be created: '" + p.string() + "' is not a directory");
  // A probe made and removed at once: permissions alone miss read-only mounts and file systems such as /proc.
  std::string probe = (p / ".cohesim-probe-XXXXXX").string();
  if (!::mkdtemp(probe.data()))
    throw InputError("run directory '" + dir.string() + "' cannot be created: no directory can be made in '" +
                     p.string() + "' (" + std::strerror(errno) + ")");
  ::rmdir(probe.c_str());
}

class ProgressLine {
 public:
  ProgressLine(bool enabled, int64_t total, double dt, size_t particles)
      : enabled_(enabled), tty_(::isatty(2) != 0), total_(total), dt_(dt), particles_(particles) {}

  void update(int64_t step, int64_t steps_done, double wall, bool force = false) {
    if (!enabled_) return;
    const double since = wall - last_print_;
    if (!force && since < (tty_ ? 0.5 : 10.0)) return;
    last_print_ = wall;
    const double rate = wall > 0 ? double(steps_done) / wall : 0.0;
    const double eta = rate > 0 ? double(total_ - step) / rate : NAN;
    std::fprintf(stderr, "%sstep %lld/%lld  t = %.4f/%.4f s  wall %s  ETA %s  %.3g particle-steps/s%s",
                 tty_ ? "\r" : "", (long long)step, (long long)total_, double(step) * dt_, double(total_) * dt_,
                 hms(wall).c_str(), hms(eta).c_str(), rate * double(particles_), tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && tty_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_, tty_;
  int64_t total_;
  double dt_;
  size_t particles_;
  double last_print_ = -1e9;
};

// Keeps the header and the rows up to `step` (the `step` column) of an existing metrics.csv.
std::string truncated_metrics(const fs::path& file, int64_t step) {
  std::ifstream in(file);
  std::string header, line, out;
  if (!std::getline(in, header)) return metrics_csv_header();
  if (header + "\n" != metrics_csv_header())
    throw InputError(file.string() + ": columns differ from this version's; cannot resume into it");
  out = header + "\n";
  while (std::getline(in, line)) {
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) break;
    if (std::stoll(line.substr(comma + 1)) > step) break;
    out += line + "\n";
  }
  return out;
}

}  // namespace

RunStatus run_case(const Case& c, const std::string& dir_text, const RunOptions& options) {
  const fs::path dir(dir_text);
  check_thread_count("key 'run.threads'", c.run.threads);
  if (c.run.threads > 0) omp_set_num_threads(int(c.run.threads));  // the liquid's loops; the DEM sets its own
  const double dt = c.time.dem_dt;
  const int64_t coupling = c.fluid.enabled ? std::llround(c.time.cfd_dt / dt) : 1;
  const int64_t total = std::llround(c.run.duration / (dt * double(coupling))) * coupling;
  const int64_t metrics_every = steps_of(c.output.metrics_every, dt, coupling);
  const int64_t snapshot_every = steps_of(c.output.snapshot_every, dt, coupling);
  const int64_t checkpoint_every = steps_of(c.output.checkpoint_every, dt, coupling);
  const int64_t slice_every = c.fluid.enabled ? steps_of(c.output.slice_every, dt, coupling) : 0;
  const int64_t field_every = c.fluid.enabled ? steps_of(c.output.field_every, dt, coupling) : 0;
  const int64_t frame_every =
      options.on_frame && options.frame_every > 0 ? steps_of(options.frame_every, dt, coupling) : 0;
  const bool resume = options.mode == DirectoryMode::resume;

  // Everything that can fail on bad input happens before anything in DIR is touched.
  nlohmann::json packing_json = nlohmann::json::object();
  std::unique_ptr<Simulation> sim;
  RunLoopState state;
  std::optional<RunManifest> manifest;
  check_directory(dir, options.mode);
  if (!resume) check_creatable(dir);
  // A case too big for this machine's memory, before anything is allocated (a particle file counted once read).
  check_run_memory(c, c.init_from_csv() ? 0.0 : double(c.particles.count));
  if (resume) {
    Checkpoint ck = load_checkpoint((dir / "checkpoint.bin").string(), c);
    state = ck.state;
    sim = std::move(ck.simulation);
    if (sim->step() > total)
      throw InputError("--resume: the run is already at t = " + std::to_string(sim->time()) +
                       " s, past run.duration = " + std::to_string(c.run.duration) + " s");
    try {
      const auto old = nlohmann::json::parse(read_file((dir / "summary.json").string()));
      if (old.contains("packing")) packing_json = old["packing"];
    } catch (const std::exception&) {
    }
    manifest = RunManifest::load(dir);
    if (!manifest) {  // a run directory made before manifests: what it holds of a run's files
      manifest.emplace(dir);
      for (const auto& name : contents(dir))
        if (is_documented_run_file(name) && fs::is_regular_file(dir / name)) manifest->touch(name, "run");
    }
    manifest->touch("case.toml", "run");
    write_file_atomically((dir / "case.toml").string(), case_to_toml(c));  // the new duration and threads
  } else {
    PackingReport rep;
    if (!c.init_from_csv() && options.progress)
      std::fprintf(stderr, "preparing the blob: %lld particles in a %.4g x %.4g m cylinder...\n",
                   (long long)c.particles.count, c.particles.blob_diameter, c.particles.blob_height);
    Particles initial = initial_particles(c, &rep, options.stop);
    if (c.init_from_csv()) check_run_memory(c, double(initial.size()));
    if (!c.init_from_csv()) {
      packing_json = {{"solid_fraction", rep.solid_fraction}, {"bed_height_m", rep.bed_height},
                      {"max_overlap_m", rep.max_overlap},     {"coordination", rep.mean_coordination},
                      {"from_cache", rep.from_cache},         {"cache_file", rep.cache_file},
                      {"wall_time_s", rep.wall_seconds}};
      if (options.progress)
        std::fprintf(stderr, "blob %s: solid fraction %.4f, bed height %.4g m, coordination %.2f (%.1f s)\n",
                     rep.from_cache ? "from the cache" : "packed", rep.solid_fraction, rep.bed_height,
                     rep.mean_coordination, rep.wall_seconds);
    }
    sim = std::make_unique<Simulation>(c, std::move(initial));  // its arrays allocated before DIR is touched
    prepare_directory(dir, options.mode);
    manifest.emplace(dir);
    manifest->touch("case.toml", "run");
    write_file_atomically((dir / "case.toml").string(), case_to_toml(c));  // a run directory from its first moment
    manifest->touch("initial_particles.csv", "run");
    write_particle_csv((dir / "initial_particles.csv").string(), sim->dem().particles(),
                       "particles at the release, t = 0");
  }

  const int64_t start_step = sim->step();
  // The three series of ParaView files: particles, liquid slices, liquid fields.
  struct Series {
    const char* stem;  // snapshots/<stem>_NNNNNN.<ext>, listed in <stem>.pvd
    const char* ext;
    int64_t every;
    std::vector<std::pair<double, std::string>> entries;
    std::string name(int64_t k) const {
      char buf[96];
      std::snprintf(buf, sizeof buf, "snapshots/%s_%06lld.%s", stem, (long long)k, ext);
      return buf;
    }
  };
  std::vector<Series> series = {{"particles", "vtu", snapshot_every, {}},
                                {"liquid_slice", "vti", slice_every, {}},
                                {"liquid", "vti", field_every, {}}};
  for (auto& s : series)
    for (int64_t k = 0; s.every > 0 && k * s.every <= start_step && resume; ++k)
      s.entries.emplace_back(double(k * s.every) * dt, s.name(k));
  if (resume) {
    for (const auto& entry : fs::directory_iterator(dir / "snapshots")) {  // outputs past the checkpoint
      const std::string name = "snapshots/" + entry.path().filename().string();
      bool kept = false;
      for (const auto& s : series)
        for (const auto& e : s.entries) kept |= e.second == name;
      if (!kept) fs::remove(entry.path()), manifest->forget(name);
    }
    manifest->touch("metrics.csv", "run");
    write_file_atomically((dir / "metrics.csv").string(), truncated_metrics(dir / "metrics.csv", start_step));
  } else {
    manifest->touch("metrics.csv", "run");
    write_file_atomically((dir / "metrics.csv").string(), metrics_csv_header());
  }
  std::ofstream metrics(dir / "metrics.csv", std::ios::app);

  const size_t n = sim->dem().particles().size();
  ProgressLine progress(options.progress, total, dt, n);
  const auto t0 = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  auto outputs_at = [&](int64_t step) {
    if (step % metrics_every == 0) {
      const MetricsRow row = measure_metrics(sim->dem(), double(step) * dt,
                                             state.has_last_metrics ? &state.last_metrics : nullptr, sim->coupling());
      metrics << metrics_csv_line(row) << std::flush;
      manifest->touch("metrics.csv", "run");
      state.last_metrics = row;
      state.has_last_metrics = true;
    }
    for (auto& s : series) {
      if (s.every <= 0 || step % s.every != 0) continue;
      const std::string name = s.name(step / s.every);
      const double t = double(step) * dt;
      const std::string pvd = std::string(s.stem) + ".pvd";
      manifest->touch(name, "run");
      manifest->touch(pvd, "run");
      if (s.ext == std::string("vtu"))
        write_particles_vtu((dir / name).string(), sim->dem());
      else if (s.stem == std::string("liquid_slice"))
        write_liquid_slice((dir / name).string(), sim->coupling()->fluid(), t);
      else
        write_liquid_field((dir / name).string(), sim->coupling()->fluid(), t);
      s.entries.emplace_back(t, name);
      write_pvd((dir / pvd).string(), s.entries);
    }
  };
  auto summary = [&](const char* status) {
    const double segment = wall();
    const int64_t steps = sim->step() - start_step;
    nlohmann::json j;
    j["cohesim_version"] = kCohesimVersion;
    j["case"] = c.name;
    j["status"] = status;
    j["time_s"] = sim->time();
    j["steps"] = sim->step();
    j["particles"] = n;
    j["threads"] = sim->dem().threads();
    j["wall_time_s"] = segment;
    j["wall_time_total_s"] = state.wall_seconds + segment;
    j["particle_steps_per_s"] = segment > 0 ? double(steps) * double(n) / segment : 0.0;
    j["neighbor_list_builds"] = sim->dem().neighbors().builds();
    j["state_hash"] = hex(sim->dem().state_hash());
    j["packing"] = packing_json;
    if (const Coupling* cp = sim->coupling()) {
      const CouplingTimes& t = cp->times();
      j["time_split_s"] = {{"dem", t.dem},
                           {"fluid", t.fluid},
                           {"void_fraction", t.void_fraction},
                           {"drag_to_grid", t.drag},
                           {"forces_on_particles", t.forces}};
      // The liquid step's own parts; "health" is the survey for NaN, runaway speed and the CFL number.
      const FluidStepTimes& f = cp->fluid().times();
      const double parts = f.predict + f.divergence + f.pressure_operator + f.pressure_solve + f.correct;
      j["liquid_step_s"] = {{"predict", f.predict},
                            {"divergence", f.divergence},
                            {"pressure_operator", f.pressure_operator},
                            {"pressure_solve", f.pressure_solve},
                            {"correct", f.correct},
                            {"health", t.fluid - parts}};
      j["cfd_steps"] = sim->step() / cp->dem_steps();
      j["fluid_cells"] = cp->grid().cells();
    }
    nlohmann::json last = nlohmann::json::object();
    if (state.has_last_metrics)
      for (const auto& [name, value] : metrics_columns(state.last_metrics)) last[name] = value;
    j["final"] = last;
    manifest->touch("summary.json", "run");
    write_file_atomically((dir / "summary.json").string(), j.dump(2) + "\n");
    manifest->seal();
  };
  auto checkpoint = [&] {
    RunLoopState s = state;
    s.wall_seconds += wall();
    s.steps_timed += sim->step() - start_step;
    manifest->touch("checkpoint.bin", "run");
    save_checkpoint((dir / "checkpoint.bin").string(), c, *sim, s);
    manifest->seal();
  };

  if (!resume) outputs_at(0);
  if (frame_every) options.on_frame(*sim, double(sim->step()) * dt);
  // Steps between looks at the clock and the stop flag: about 200, whole coupling intervals.
  const int64_t chunk = std::max<int64_t>(1, 200 / coupling) * coupling;
  auto fail = [&](const std::exception& e) {
    try {
      summary(("failed: " + std::string(e.what())).c_str());
    } catch (const std::exception&) {
    }
    progress.finish();
  };
  while (sim->step() < total) {
    const int64_t step = sim->step();
    auto next_multiple = [&](int64_t every) { return every > 0 ? (step / every + 1) * every : total; };
    const int64_t next =
        std::min({total, next_multiple(metrics_every), next_multiple(snapshot_every), next_multiple(checkpoint_every),
                  next_multiple(slice_every), next_multiple(field_every), next_multiple(frame_every), step + chunk});
    try {
      sim->advance(next - step);
    } catch (const SimulationError& e) {
      fail(e);  // the last good checkpoint stays
      throw;
    } catch (const std::bad_alloc& e) {
      fail(std::runtime_error("out of memory"));
      throw;
    }
    outputs_at(next);
    if (frame_every && next % frame_every == 0) options.on_frame(*sim, double(next) * dt);
    if (next % checkpoint_every == 0 && next < total) checkpoint();
    progress.update(next, next - start_step, wall());
    if (options.stop.requested()) {
      checkpoint();
      summary("interrupted");
      progress.update(next, next - start_step, wall(), true);
      progress.finish();
      return RunStatus::interrupted;
    }
  }
  checkpoint();
  summary("completed");
  progress.update(sim->step(), sim->step() - start_step, wall(), true);
  progress.finish();
  return RunStatus::completed;
}

}  // namespace cohesim
