// Field snapshots of the FNPT tank for ParaView: one HDF5 file per snapshot
// (snapshots/fnpt_NNNNNN.h5: nodes, cells, phi, phi_t, velocity, pressure) and an XDMF index
// (fields.xdmf, a temporal collection of quadrilateral grids). The patches are built by deal.II's
// DataOut on the sigma-mapped geometry with p subdivisions per cell (design notes §2.2); the mesh
// is written with every snapshot because it moves. The index is rewritten after each snapshot, so
// a run that stops leaves a readable series. Plain header (no deal.II).
#pragma once

#include <string>
#include <vector>

namespace hyflume::fnpt {

class NumericalWaveTank;

class FieldWriter
{
public:
  /// Writes under `directory` (which must exist, with a snapshots/ sub-folder or not).
  explicit FieldWriter(const std::string &directory);
  void write(const NumericalWaveTank &tank);
  /// A snapshot of the series a resumed run takes over (its files stay as they are).
  struct Entry
  {
    double time;
    std::string file; // relative to the directory: snapshots/fnpt_NNNNNN.h5
    std::size_t nodes, cells;
  };
  /// Continues a series with these snapshots written before (the resumed run's next one is
  /// numbered after them) and rewrites the index.
  void continue_series(std::vector<Entry> kept);
  std::size_t count() const { return entries_.size(); }
  static constexpr const char *index_name = "fields.xdmf";

private:
  void write_index() const;
  std::string dir_;
  std::vector<Entry> entries_;
};

} // namespace hyflume::fnpt
