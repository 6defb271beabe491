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

/// Once the solver has taken the checkpoint's state at time t: refuses an end time not after t,
/// and a probes.csv in `dir` without this case's columns, or any of `other_csv` (file name in
/// `dir`, header) missing or with another header (InputError). Returns the notes on the resumed
/// run (run.json "notes" and the log): a checkpoint written by another program version, and a
/// resumed run without checkpoints of its own.
std::vector<std::string> check_resume(const CaseFile &cf, const Checkpoint &ck, const std::string &dir,
                         const std::vector<std::string> &probe_names, double t,
                         const std::vector<std::pair<std::string, std::string>> &other_csv = {});
/// The refusal of a checkpoint in `dir` whose state does not fit the case (`what`: why).
InputError checkpoint_misfit(const std::string &dir, const std::string &what);

/// While a run steps, Ctrl-C and SIGTERM (a batch scheduler's, `kill`'s) only note the signal:
/// the run stops after its step, closes its outputs and writes its checkpoint (exit code 128 +
/// the signal). The previous handlers come back when the guard goes.
class StopSignals
{
public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals &) = delete;
  StopSignals &operator=(const StopSignals &) = delete;
  /// The signal caught so far (SIGINT, SIGTERM), 0 none.
  int caught() const;
  /// What run.json and the log say of a run stopped by `signal` at time t.
  static std::string message(int signal, double t);

private:
  void (*previous_int_)(int), (*previous_term_)(int);
};

/// The next time a run writes at (probes, snapshots, checkpoints: the multiples of `interval`,
/// summed up as the run goes): `next` moves past t + eps. A resumed run calls it with its start
/// time and gets the times the stopped run had. Nothing happens for an interval of 0.
inline void advance_past(double &next, double interval, double t, double eps)
{
  if (interval > 0)
    while (next <= t + eps) next += interval;
}

} // namespace hyflume::app
