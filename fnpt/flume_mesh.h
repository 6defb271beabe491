// The flume's mesh and its sigma map (design notes §1.4, §2.2).
//
// A structured quad mesh of the reference rectangle [0, L] x [-h0, 0] (nx x nz cells,
// GridGenerator::subdivided_hyper_rectangle, colorized: boundary 0 = wavemaker x = 0,
// 1 = far wall x = L, 2 = bed, 3 = free surface) is mapped in the vertical onto the water column
//     z = -h(x) + sigma (eta(x, t) + h(x)),   sigma = (z_ref + h0)/h0 in [0, 1]
// (the sigma transformation of Cai et al. 1998, Turnbull et al. 2003, OceanWave3D). x does not
// move (semi-Eulerian form), except near a moving piston (set_paddle), where whole columns shift
// in x with the paddle and the 1D surface mesh is rebuilt on them. A cell's geometry is the FE_Q(p)
// interpolation of its nodes' positions, which the Laplace solver and evaluate() compute with
// directly (cell_node_positions); for deal.II's FEValues (the field output) the same map is an
// FE_Q(p) displacement field handed to a MappingQCache of degree max(2, p) (mapping());
// det J = (eta_h + h_h)/h0 column by column.
//
// Because z is linear in z_ref inside each cell, the map inverts in closed form: the
// SigmaLocator finds the cell and unit point of any (x, z) in O(1) (design notes §2.5).
//
// Distributed (FnptConfig::distributed_mesh): the same reference mesh as a
// parallel::distributed::Triangulation (p4est), built as a coarse mesh refined r times (r as large
// as nx and nz allow, uniform layers; r = 0 for surface-clustered layers), so each MPI rank stores
// only its own cells and one ghost layer. The per-dof tables are sized by the global dof count but
// filled for this rank's relevant dofs only (relevant_dofs()); cell-table entries and surface dofs
// of other ranks' cells are absent (owns_cell(), surface_dofs() = invalid_dof_index). The columns
// and the 1D surface are whole on every rank.
#pragma once

#include "fnpt/config.h"
#include "fnpt/surface_operators.h"

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <memory>
#include <vector>

namespace hyflume::fnpt {

namespace boundary {
constexpr unsigned int wavemaker = 0, far_wall = 1, bed = 2, free_surface = 3;
}

/// A point located in the sigma mesh: the cell (column i, layer j, and its index in the cell
/// table) and the unit-cell coordinates.
struct CellPoint
{
  unsigned int column = 0, layer = 0, cell = 0;
  dealii::Point<2> unit;
  bool above_surface = false; // the point was above eta_h(x): moved down onto it
  bool below_bed = false;     // the point was below the bed: moved up onto it
  bool outside_x = false;     // x outside [0, L]: clamped
};

class FlumeMesh
{
public:
  explicit FlumeMesh(const FnptConfig &config);
  ~FlumeMesh();

  const dealii::Triangulation<2> &triangulation() const { return *tria_; }
  /// The mesh is a parallel::distributed::Triangulation (each rank holds its own cells).
  bool distributed() const { return distributed_; }
  /// Dofs whose tables (column, sigma, z) are known here: all of them, or the locally relevant
  /// ones of a distributed mesh.
  const std::vector<dealii::types::global_dof_index> &relevant_dofs() const { return relevant_dofs_; }
  /// The cell-table entry `index` is a cell of this rank (always, unless distributed).
  bool owns_cell(unsigned int index) const { return cell_owned_[index] != 0; }
  const dealii::FE_Q<2> &fe() const { return fe_; }
  const dealii::DoFHandler<2> &dof_handler() const { return dof_; }
  const dealii::FESystem<2> &displacement_fe() const { return fe_disp_; }
  const dealii::DoFHandler<2> &displacement_dof_handler() const { return dof_disp_; }
  /// The mapping of the current geometry (after the last move()), brought up to date when asked
  /// for: the solver computes its cells from the nodal positions (laplace_solver.cc), so only
  /// the field output needs it. Not thread-safe (it may update the cache), and collective on a
  /// distributed mesh (the update reads ghost values): call it on every rank.
  const dealii::Mapping<2> &mapping() const;
  const dealii::Vector<double> &displacement() const { return displacement_; }

  unsigned int degree() const { return fe_.degree; }
  unsigned int cells_x() const { return nx_; }
  unsigned int cells_z() const { return nz_; }
  double reference_depth() const { return h0_; }
  double length() const { return length_; }

  /// Surface dofs ordered by x; surface node j sits on column j (invalid_dof_index where a
  /// distributed mesh does not hold the column here).
  const std::vector<dealii::types::global_dof_index> &surface_dofs() const { return surface_dofs_; }
  const SurfaceOperators &surface() const { return *surface_; }
  /// Still-water depth h at each column (surface node).
  const std::vector<double> &column_depth() const { return column_depth_; }

  /// Column (surface node) and sigma of each scalar dof.
  unsigned int column_of(dealii::types::global_dof_index dof) const { return dof_column_[dof]; }
  double sigma_of(dealii::types::global_dof_index dof) const { return dof_sigma_[dof]; }

  /// Maps the mesh onto the water column under eta (nodal values at the surface nodes).
  void move(const std::vector<double> &eta);

  /// Moving-paddle geometry (design notes §1.3, `moving`): the columns follow
  ///     x_j(t) = x_j,ref + X (1 - x_j,ref / L_m)_+
  /// so the wavemaker face sits at x = X and the columns beyond L_m stay put. Rebuilds the
  /// surface operators (Mx, Cx on the new x_j) and the column depths h(x_j); the next move()
  /// carries the x displacement into the mapping. Piston only (vertical columns). The columns'
  /// x (dof_x, cell_node_positions) change at once, their z at the next move(): call move()
  /// after set_paddle() before anything reads the geometry.
  void set_paddle(double X, double mapping_length);
  double paddle_position() const { return paddle_x_; }
  /// Reference (rest) x of the surface nodes.
  const std::vector<double> &reference_x() const { return reference_x_; }
  /// Current physical z of each scalar dof (set by move()).
  const std::vector<double> &dof_z() const { return dof_z_; }
  double dof_x(dealii::types::global_dof_index dof) const { return surface_->x()[dof_column_[dof]]; }
  /// The positions (x, z) of the nodes of the cell-table entry `index` (cell_dofs order), in the
  /// current geometry.
  void cell_node_positions(unsigned int index, double *x, double *z) const
  {
    const auto &dofs = cell_dofs_[index];
    for (std::size_t k = 0; k < dofs.size(); ++k)
      {
        x[k] = dof_x(dofs[k]);
        z[k] = dof_z_[dofs[k]];
      }
  }

  /// Smallest det J over the mesh for surface elevation eta (analytic for the sigma map:
  /// (eta_h + h_h)(x)/h0, sampled at 2p + 1 points per column of cells, times the x compression
  /// of the columns by a moving paddle), and where it is.
  double min_jacobian(const std::vector<double> &eta, double &x_at) const;

  /// The O(1) sigma locator for the geometry under eta.
  CellPoint locate(double x, double z, const std::vector<double> &eta) const;
  /// Active cell of the scalar DoFHandler for the cell table index.
  const dealii::DoFHandler<2>::active_cell_iterator &cell(unsigned int index) const { return cells_[index]; }
  unsigned int cell_index(unsigned int column, unsigned int layer) const { return layer * nx_ + column; }
  const std::vector<dealii::types::global_dof_index> &cell_dofs(unsigned int index) const { return cell_dofs_[index]; }

  /// Value and gradient of the FE field `v` at a located point for the geometry under eta,
  /// using the same degree-p geometry as the mapping (positions x_k = (x_col, -h + sigma (eta + h))
  /// at the cell's nodes; design notes §2.5).
  void evaluate(const CellPoint &cp, const std::vector<double> &eta, const dealii::Vector<double> &v,
                double &value, dealii::Tensor<1, 2> &gradient) const;
  /// The same for two fields sharing the point (phi and phi_t).
  void evaluate(const CellPoint &cp, const std::vector<double> &eta, const dealii::Vector<double> &v1,
                const dealii::Vector<double> &v2, double value[2], dealii::Tensor<1, 2> gradient[2]) const;

private:
  double h0_, length_;
  unsigned int nx_, nz_;
  bool distributed_ = false;
  std::unique_ptr<dealii::Triangulation<2>> tria_;
  dealii::FE_Q<2> fe_;
  dealii::FESystem<2> fe_disp_;
  dealii::DoFHandler<2> dof_, dof_disp_;
  dealii::MappingQ1<2> q1_;
  std::unique_ptr<dealii::MappingQCache<2>> mapping_;
  mutable bool mapping_current_ = false; // mapping_ is that of displacement_
  dealii::Vector<double> displacement_;

  std::vector<double> layer_z_;  // reference z_ref of the layer interfaces, bottom to top (nz + 1)
  std::vector<unsigned int> dof_column_;
  std::vector<double> dof_sigma_, dof_zref_, dof_z_;
  std::vector<dealii::types::global_dof_index> disp_z_dof_; // per scalar dof: its z-displacement dof
  std::vector<dealii::types::global_dof_index> disp_x_dof_; // per scalar dof: its x-displacement dof
  std::vector<double> reference_x_;                         // rest x of the columns
  std::function<double(double)> depth_;                     // still-water depth h(x)
  double paddle_x_ = 0;
  std::vector<dealii::types::global_dof_index> surface_dofs_;
  std::vector<double> column_depth_;
  std::unique_ptr<SurfaceOperators> surface_;
  std::vector<dealii::types::global_dof_index> relevant_dofs_;
  std::vector<char> cell_owned_;
  std::vector<dealii::DoFHandler<2>::active_cell_iterator> cells_;
  std::vector<std::vector<dealii::types::global_dof_index>> cell_dofs_;
};

} // namespace hyflume::fnpt
