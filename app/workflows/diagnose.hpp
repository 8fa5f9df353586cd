// The diagnose workflow as a library call: where a case and an experiment disagree, which effect the case
// leaves out explains it, and how far the gap shrinks with it (app/study/diagnosis.hpp has the statistics).
// Repeated drops of the case (`against` given more than once) are diagnosed as their mean, whose packing
// scatter is the drops' over their number (repeated_drops).
//
// The runs: the base case on a grid of k with several seeds (as calibrate), then for each physical candidate
// the same seeds at the grid k nearest the calibrated one with the effect on at its default strength (paired
// signatures), all through the run cache (app/study/ensemble.hpp): the signatures depend on the base case
// only, so every experiment diagnosed against it reuses them. Measurement candidates need no runs: the base
// runs at that k are read again as the experiment would have read them (app/film/measurement_model.hpp).
//
//   OUT/diagnosis.json, OUT/report.md and its plots (app/film/diagnosis_report.hpp)
//
// With `power`, only what the experiment could tell, before the base ensemble is spent: the base at one grid
// k (--signature-k, or the grid's middle point) and its two neighbours, the signatures there, and each
// candidate's detectable strength for an experiment with these observables and noise read at that k (the
// base's own seed mean stands in for the measurement, whose values are not read). OUT/power.md and
// OUT/power.json. Every run is one the full diagnosis on the same grid makes too.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_power.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/workflow_control.hpp"

namespace cohesim::app {

struct DiagnoseOptions {
  std::string case_file, effects = "all", k_grid = "2000:8000:1000", metrics, out, cache;
  std::vector<double> signature_strengths = {1.0};     // fractions of each physical effect's default strength
  std::vector<std::string> against, sets, candidates;  // one per drop; --set; --candidate
  int seeds = 3, signature_seeds = 0, seed_base = 1, workers = 0, threads = 0;  // signature_seeds 0: seeds
  int extend_k = 2;  // grid points the k grid may grow by at either end (0: the grid as given)
  double noise = 0.005, alpha = 0.01, signature_k = 0, every_frame_until = 0;
  bool power = false;  // the power table only
};

// The options as `cohesim diagnose` takes them, on `sub` (the command line's subcommand, or the app's parser).
void add_diagnose_options(CLI::App& sub, DiagnoseOptions& o);

// The options from an argument line (the desktop app's), checked as the command line checks them (InputError).
DiagnoseOptions parse_diagnose_arguments(const std::string& arguments);

struct DiagnoseOutcome {
  bool root = true;  // false on ranks other than 0, which only ran their share
  std::filesystem::path out;
  DiagnosisResult result;
  std::vector<double> grid;
  size_t observables = 0;
  bool power_only = false;      // --power: `power` is the outcome, `result` its null diagnosis at power_k
  std::vector<PowerRow> power;  // the power table (also of a full diagnosis)
  double power_k = 0;
};

// Runs the diagnosis on every rank of `world` (a collective) and writes its files on rank 0. InputError for
// bad options or a failed run, Interrupted when control.stop was asked for.
DiagnoseOutcome run_diagnosis(const DiagnoseOptions& o, const MpiWorld& world, const WorkflowControl& control = {});

// What `cohesim diagnose` prints: the verdict, the leading candidate, what was not ruled out, a warning when
// k sits at the grid's end, and the output folder; one line each.
std::vector<std::string> diagnosis_summary(const DiagnoseOutcome& outcome);

}  // namespace cohesim::app
