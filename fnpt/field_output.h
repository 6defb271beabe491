// Field snapshots of the FNPT tank for ParaView: the nodes and quadrilateral cells of the patches
// deal.II's DataOut builds on the sigma-mapped geometry with p subdivisions per cell (design notes
// §2.2), and phi, phi_t, the velocity and the Bernoulli pressure on the nodes. The mesh comes with
// every snapshot because it moves. The app writes them as a snapshot series (HDF5 files and an
// XDMF index, app/snapshot_writer.h). Plain header (no deal.II).
#pragma once

#include <cstdint>
#include <vector>

namespace hyflume::fnpt {

class NumericalWaveTank;

struct FieldSnapshot
{
  double time = 0;
  std::vector<double> nodes;        // (x, z) per node
  std::vector<std::uint32_t> cells; // four node indices per cell, counter-clockwise
  std::vector<double> phi, phi_t;   // per node [m^2/s], [m^2/s^2]
  std::vector<double> velocity;     // (u, w, 0) per node [m/s]
  std::vector<double> pressure;     // per node [Pa]
  /// False on the MPI ranks above 0 of a distributed mesh: rank 0 holds the gathered snapshot.
  bool complete = true;
  std::size_t n_nodes() const { return nodes.size() / 2; }
  std::size_t n_cells() const { return cells.size() / 4; }
};

/// The fields of the tank at its current time (collective on a distributed mesh).
FieldSnapshot field_snapshot(const NumericalWaveTank &tank);

} // namespace hyflume::fnpt
