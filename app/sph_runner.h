// Runs an SPH case with its outputs (probes, snapshots, run.json, log) and failure handling.
#pragma once

#include "app/case_file.h"

#include <string>

namespace hyflume::app {

struct RunOptions
{
  std::string output_directory; // from --out; overrides the case file
  int threads = 0;              // 0: OpenMP default
  bool terminal = false;        // draw a live progress bar
  bool resume = false;          // continue from the output folder's checkpoint.h5
};

/// Returns the process exit code: 0 done, 3 numerical failure. Throws InputError (exit 2) for
/// set-ups refused before the computation starts.
int run_sph_case(const CaseFile &cf, const RunOptions &options);
/// Builds the initial state as `run` does (refused with InputError where `run` would refuse it)
/// and returns the line `hyflume check` prints about it.
std::string check_sph_setup(const CaseFile &cf);

/// Runs a case with the solver its file names (Case/Solver).
int run_case(const CaseFile &cf, const RunOptions &options);
/// The set-up check of the case's solver (check_sph_setup, check_fnpt_setup).
std::string check_case_setup(const CaseFile &cf);

} // namespace hyflume::app
