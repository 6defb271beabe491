// The checkpoint of an SPH run (Time/Checkpoint interval; `hyflume run ... --resume`): the state
// of sph::Simulation::checkpoint() and the run's resolved parameters, in one HDF5 file
// (checkpoint.h5 in the output folder), written to a temporary file and renamed, so that a run
// killed while writing keeps its previous checkpoint.
#pragma once

#include "sph/simulation.h"

#include <string>

namespace hyflume::app {

struct Checkpoint
{
  sph::SimulationState state;
  std::string parameters; // the run's resolved parameters, as the JSON text of run.json's "parameters"
  std::string version;    // of the program that wrote it (a resumed run notes a different one)
};

inline constexpr const char *checkpoint_file_name = "checkpoint.h5";

/// Writes the checkpoint to `directory`/checkpoint.h5 (via checkpoint.h5.tmp). Throws std::runtime_error.
void write_checkpoint(const std::string &directory, const Checkpoint &c);
/// Reads a checkpoint file. Throws InputError naming the file if it is missing or not a checkpoint.
Checkpoint read_checkpoint(const std::string &path);

} // namespace hyflume::app
