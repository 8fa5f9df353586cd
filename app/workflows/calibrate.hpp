// The calibrate workflow as a library call: the cohesion energy density k from an experiment, by running the
// case on a grid of k with several seeds (app/study/ensemble.hpp: cached, resumable, on a local pool or over
// MPI ranks) and setting the runs against the measurement (app/study/calibration.hpp: the paper's
// correlation method and a likelihood with the seed-to-seed spread and the measurement noise).
//
//   OUT/calibration.json  k_best, k_interval [low, high] (90%), the method, every run used
//   OUT/runs.csv          one row per run: index, tag, k, seed, hash, its observables
//   OUT/misfit.png        the misfit against k and the posterior; OUT/curves.png the runs' curves, band, data
//   OUT/plan.csv          (plan) the runs to make, one per index, and OUT/members/NNNN.toml their cases
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "app/study/calibration.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/workflow_control.hpp"

namespace cohesim::app {

struct CalibrateOptions {
  std::string case_file, against, k_grid = "2000:8000:500", metrics, out, cache;
  std::vector<std::string> sets;
  int seeds = 3, seed_base = 1, workers = 0, threads = 0, only = -1;
  double noise = 0.005;          // m/s, a table's measurement sd
  double every_frame_until = 0;  // s: a clip read at every frame up to it
  bool plan = false;             // only write the plan of runs, for an external driver
};

// The options as `cohesim calibrate` takes them, on `sub`.
void add_calibrate_options(CLI::App& sub, CalibrateOptions& o);

struct CalibrateOutcome {
  enum class Kind { planned, one_run, calibrated } kind = Kind::planned;
  bool root = true;  // false on ranks other than 0, which only ran their share
  std::filesystem::path out;
  size_t runs = 0, grid_points = 0;  // planned or used
  int seeds = 0;
  CalibrationResult result;  // calibrated
  int only = -1;             // one_run: its index, tag, whether it was cached, and where it is
  std::string only_tag, only_dir;
  bool only_cached = false;
};

// Runs the calibration on every rank of `world` (a collective) and writes its files on rank 0. InputError for
// bad options or a failed run, Interrupted when control.stop was asked for.
CalibrateOutcome run_calibration(const CalibrateOptions& o, const MpiWorld& world, const WorkflowControl& control = {});

// What `cohesim calibrate` prints, one line each.
std::vector<std::string> calibration_summary(const CalibrateOutcome& outcome);

}  // namespace cohesim::app
