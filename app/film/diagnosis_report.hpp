// The files of a gap diagnosis (cohesim diagnose): DIR/diagnosis.json (where, which ranked, how_far,
// alike, skipped, verdict), DIR/report.md for a reader, and its plots: DIR/residuals.png (every observable's
// standardised residual before and after the leading candidate, against the ±2 band) and
// DIR/curves-<metric>.png (the measurement, the base prediction at its k, the leading candidate's, each with
// its sd band); for a clip, DIR/blob_map.png (app/film/blob_map.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/film/blob_map.hpp"
#include "app/film/experiment_reading.hpp"
#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_power.hpp"

namespace cohesim::app {

struct DiagnosisReport {
  std::string case_file;
  std::vector<std::string> against;  // the experiment, or each of its repeated drops
  const Experiment& experiment;
  const DiagnosisData& data;
  const DiagnosisResult& result;
  std::vector<std::string> skipped;  // "effect: why it is not a candidate here"
  // The user's own candidates (--candidate): name and the change of the case that is its strength 1.
  std::vector<std::pair<std::string, std::string>> user_candidates;
  // Physical signatures run again near their fit, which lay beyond the strengths read: "effect run again at ...".
  std::vector<std::string> read_again;
  // Physical signatures read again for the power table alone, where a detectable strength lay below the
  // strengths read: "effect read again at ...".
  std::vector<std::string> read_for_power;
  double signature_k = 0;
  int seeds = 0, signature_seeds = 0;
  const BlobMap* map = nullptr;  // a clip's: where the filmed and simulated silhouettes differ (DIR/blob_map.png)
};

// The power table as Markdown: each candidate's detectable strength beside its realistic range and the share of
// that range these data can tell, with a line on how to read it.
std::string power_markdown(const std::vector<PowerRow>& rows);

// The files of `cohesim diagnose --power`: DIR/power.md (the table, and what it was computed from) and
// DIR/power.json, written atomically. `what` is a line saying from which runs and at which k.
void write_power_report(const std::filesystem::path& out, const std::vector<PowerRow>& rows, const std::string& what);

// The plots are drawn before any file is written (InputError when no off-screen context can be made); each
// file is written atomically.
void write_diagnosis_report(const std::filesystem::path& out, const DiagnosisReport& report);

}  // namespace cohesim::app
