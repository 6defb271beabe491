// The checkpoint of a run (Time/Checkpoint interval; `hyflume run ... --resume`): the solver's
// state by name (sph::Simulation::checkpoint(), or the FNPT tank's and its breaking monitor's),
// the runner's own sums, and the run's resolved parameters, in one HDF5 file (checkpoint.h5 in the
// output folder), written to a temporary file and renamed, so that a run killed while writing
// keeps its previous checkpoint. The checks a resumed run must pass are here too, one set for
// both solvers.
#pragma once

#include "app/case_file.h"
#include "app/sph_runner.h" // RunOptions

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hyflume::app {

struct Checkpoint
{
  std::vector<std::pair<std::string, std::vector<double>>> arrays; // by name (per particle, per surface node, ...)
  std::vector<std::pair<std::string, double>> scalars;             // integers stored as doubles (exact)
  std::vector<std::pair<std::string, std::string>> texts;
  std::string parameters; // the run's resolved parameters, as the JSON text of run.json's "parameters"
  std::string version;    // of the program that wrote it (a resumed run notes a different one)
};

inline constexpr const char *checkpoint_file_name = "checkpoint.h5";

/// Writes the checkpoint to `directory`/checkpoint.h5 (via checkpoint.h5.tmp). Throws std::runtime_error.
void write_checkpoint(const std::string &directory, const Checkpoint &c);
/// Reads a checkpoint file. Throws InputError naming the file if it is missing or not a checkpoint.
Checkpoint read_checkpoint(const std::string &path);

/// Before anything is written to the output folder `dir`. With --resume: its checkpoint, read and
/// checked against the case (every parameter the same but Time/End time, Time/Checkpoint interval
/// and Output/Directory). Without: nothing, after refusing a folder that holds a checkpoint (a
/// forgotten --resume must not overwrite a long run). Throws InputError.
std::optional<Checkpoint> checkpoint_to_resume(const CaseFile &cf, const RunOptions &opt, const std::string &dir);

/// Once the solver has taken the checkpoint's state at time t: refuses an end time not after t
/// and a probes.csv in `dir` without this case's columns (InputError). Returns the note for the
/// log when the checkpoint was written by another program version (empty if not).
std::string check_resume(const CaseFile &cf, const Checkpoint &ck, const std::string &dir,
                         const std::vector<std::string> &probe_names, double t);

} // namespace hyflume::app
