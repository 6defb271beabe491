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
  std::size_t count() const { return entries_.size(); }
  static constexpr const char *index_name = "fields.xdmf";

private:
  void write_index() const;
  struct Entry
  {
    double time;
    std::string file;
    std::size_t nodes, cells;
  };
  std::string dir_;
  std::vector<Entry> entries_;
};

} // namespace hyflume::fnpt
