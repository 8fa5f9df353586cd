// Running the cohesim binary from tests: its exit status and output, and a scratch folder per test.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/file_util.hpp"

namespace cohesim::test {

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

// A shell command line, its stdout and stderr together.
inline Result run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int st = ::pclose(pipe);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// The app in a virtual X server. Under the sanitizers its leak check is off: Mesa's GL driver, loaded by GLX,
// is unloaded at exit with its allocations held, and their stacks end in a module no longer there.
#ifdef COHESIM_SANITIZE
inline const std::string kXvfbGui = "ASAN_OPTIONS=detect_leaks=0 xvfb-run -a " + std::string(COHESIM_BINARY) + " gui ";
#else
inline const std::string kXvfbGui = "xvfb-run -a " + std::string(COHESIM_BINARY) + " gui ";
#endif

// mpirun as root on one machine. Under the sanitizers its ranks run without the leak check: Open MPI's
// components, loaded and unloaded at run time, keep allocations whose stacks end in modules no longer there.
#ifdef COHESIM_SANITIZE
inline const std::string kMpirun =
    "env ASAN_OPTIONS=detect_leaks=0 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe ";
#else
inline const std::string kMpirun =
    "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe ";
#endif

inline Result run_cli(const std::string& args) { return run_command(std::string(COHESIM_BINARY) + " " + args); }

// A JSON file the command wrote (diagnosis.json, calibration.json, ...).
inline nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(cohesim::read_file(file.string()));
}

struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& name)
      : dir(std::filesystem::temp_directory_path() / ("cohesim-cli-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

}  // namespace cohesim::test
