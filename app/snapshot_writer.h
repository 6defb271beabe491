// Snapshot series of either solver: one HDF5 file per snapshot (snapshots/<prefix>NNNNNN.h5, the
// datasets of its points, cells and fields and the attribute "time") and an XDMF index (a temporal
// collection of grids) that ParaView opens directly. The SPH particles are a poly-vertex grid
// (snapshots/particles_*.h5, particles.xdmf); the FNPT fields a quadrilateral mesh written with
// every snapshot, since it moves (snapshots/fnpt_*.h5, fields.xdmf). The index is rewritten after
// each snapshot (atomically: a full disk leaves the last complete one), so a run that stops leaves
// a readable series.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hyflume::app {

/// What every snapshot of a series holds: the names of its datasets and how ParaView reads them.
struct SnapshotLayout
{
  enum class Number { float64, int32, uint32 };
  struct Field
  {
    std::string name;        // dataset and ParaView attribute
    Number number;
    unsigned components = 1; // 1: a scalar (a 1-D dataset), 3: a vector (n x 3)
  };
  std::string file_prefix;   // "particles_": snapshots/particles_000000.h5, ...
  std::string index_name;    // "particles.xdmf"
  std::string grid_name;     // the XDMF grid's name
  std::string points = "position"; // dataset of the points, n x 2 (x, z)
  bool quadrilaterals = false;     // cells: a dataset "cells" of m x 4 point indices; else every point a vertex
  std::vector<Field> fields;       // on the points
};

/// One snapshot: `points` x 2 coordinates, the cells (quadrilaterals only: `cells` x 4 indices) and,
/// in the layout's order, each field's values (points x components numbers of its type).
struct SnapshotFrame
{
  double time = 0;
  std::size_t points = 0, cells = 0;
  const double *xz = nullptr;
  const std::uint32_t *quads = nullptr;
  std::vector<const void *> fields;
};

/// Removes what an earlier run of either solver left in the output folder `dir` (one that holds a
/// run.json: a hyflume run's folder; any other folder is left as it is) and a new run does not
/// rewrite: the snapshot files (snapshots/particles_*.h5, snapshots/fnpt_*.h5), their indices
/// (particles.xdmf, fields.xdmf) and the FNPT steps.csv. They would otherwise mix with the new
/// run's (a resumed run would take them over, ParaView and the scripts would show them).
/// probes.csv and run.json are rewritten and log.txt is appended to; other files stay. Call it
/// before the new run writes anything.
void remove_earlier_run_outputs(const std::string &dir);

class SnapshotWriter
{
public:
  /// Writes under `directory` (created with its snapshots/ sub-folder if missing).
  SnapshotWriter(const std::string &directory, SnapshotLayout layout);
  void write(const SnapshotFrame &frame);
  /// Continues the series of a run resumed at time t: takes over its snapshots up to t, in the
  /// order they were written (their "time" attribute and sizes), and deletes those after t and
  /// every file from the first unreadable one on (written by the stopped run after its
  /// checkpoint, or cut short by its end); rewrites the index.
  void continue_series(double t);
  std::size_t count() const { return entries_.size(); }
  const SnapshotLayout &layout() const { return layout_; }

private:
  void write_index() const;
  struct Entry
  {
    double time;
    std::string file; // relative to the directory: snapshots/<prefix>NNNNNN.h5
    std::size_t points, cells;
  };
  std::string dir_;
  SnapshotLayout layout_;
  std::vector<Entry> entries_;
};

} // namespace hyflume::app
