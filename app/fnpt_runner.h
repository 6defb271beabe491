// Runs an FNPT case with its outputs (probes, field snapshots, run.json, log) and its failure and
// breaking handling, like the SPH runner.
#pragma once

#include "app/case_file.h"
#include "app/sph_runner.h" // RunOptions

namespace hyflume::app {

/// Returns the process exit code: 0 done, 3 numerical failure or predicted breaking (where and
/// when are in run.json). Throws InputError (exit 2) for set-ups refused before the computation.
int run_fnpt_case(const CaseFile &cf, const RunOptions &options);
/// Builds the tank as `run` does (refused with InputError where `run` would refuse it) and returns
/// the line `hyflume check` prints about it.
std::string check_fnpt_setup(const CaseFile &cf);

} // namespace hyflume::app
