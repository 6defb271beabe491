// Particle snapshots: one HDF5 file per snapshot (snapshots/particles_NNNNNN.h5) and an XDMF
// index (particles.xdmf, a temporal collection of poly-vertex grids) that ParaView opens directly.
// The index is rewritten after each snapshot, so a run that stops leaves a readable series.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hyflume::app {

struct ParticleSnapshot
{
  double time = 0;
  std::vector<double> x, z, u, w, p, rho;
  std::vector<std::int32_t> kind;
  std::vector<std::uint32_t> id;
};

/// Removes what an earlier run of either solver left in the output folder `dir` (one that holds a
/// run.json: a hyflume run's folder; any other folder is left as it is) and a new run does not
/// rewrite: the snapshot files (snapshots/particles_*.h5, snapshots/fnpt_*.h5), their indices
/// (particles.xdmf, fields.xdmf) and the FNPT steps.csv. They would otherwise mix with the new
/// run's (a resumed run would take them over, ParaView and the scripts would show them).
/// probes.csv and run.json are rewritten and log.txt is appended to; other files stay. Call it
/// before the new run writes anything.
void remove_earlier_run_outputs(const std::string &dir);

/// A snapshot file of a series that a resumed run takes over.
struct KeptSnapshot
{
  double time;
  std::string file;              // relative to the output folder: snapshots/<prefix>NNNNNN.h5
  std::vector<std::size_t> rows; // the first dimension of each dataset asked for
};
/// The snapshots `dir`/snapshots/<prefix>NNNNNN.h5 of a run resumed at time t, in the order they
/// were written: those up to t are kept (their "time" attribute and the rows of each of
/// `datasets`); those after t, and every file from the first unreadable one on, are removed.
/// Serves the particle snapshots and the FNPT field snapshots alike.
std::vector<KeptSnapshot> keep_snapshots_until(const std::string &dir, const std::string &prefix, double t,
                                               const std::vector<std::string> &datasets);

class SnapshotWriter
{
public:
  explicit SnapshotWriter(const std::string &directory);
  void write(const ParticleSnapshot &s);
  /// Continues the series of a run resumed at time t: takes over its snapshots up to t and
  /// deletes those after (written by the stopped run after its checkpoint).
  void continue_series(double t);
  std::size_t count() const { return entries_.size(); }

private:
  void write_index() const;
  struct Entry { double time; std::string file; std::size_t n; };
  std::string dir_;
  std::vector<Entry> entries_;
};

} // namespace hyflume::app
