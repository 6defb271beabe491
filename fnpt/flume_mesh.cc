#include "fnpt/flume_mesh.h"

#include "fnpt/parallel.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hyflume::fnpt {

using namespace dealii;

FlumeMesh::FlumeMesh(const FnptConfig &c)
  : h0_(c.max_depth())
  , length_(c.length)
  , nx_(c.cells_x)
  , nz_(c.cells_z)
  , distributed_(c.distributed_mesh)
  , fe_(c.fe_degree)
  , fe_disp_(FE_Q<2>(c.fe_degree), 2)
{
  if (nx_ < 1 || nz_ < 1 || c.fe_degree < 1) throw std::invalid_argument("FlumeMesh: empty mesh");
  // Layer interfaces of the reference column.
  layer_z_.resize(nz_ + 1);
  for (unsigned int j = 0; j <= nz_; ++j)
    {
      const double s = double(j) / nz_;
      const double sigma = c.layers == LayerDistribution::surface_clustered ? std::sin(0.5 * M_PI * s) : s;
      layer_z_[j] = -h0_ + sigma * h0_;
    }
  layer_z_.front() = -h0_;
  layer_z_.back() = 0.0;
  // The reference mesh: nx x nz cells directly, or (distributed) a coarse mesh of
  // (nx / 2^r) x (nz / 2^r) trees refined r times (r as large as nx and nz allow), so that p4est
  // partitions fine cells and no rank stores the whole mesh (deal.II keeps every coarse cell on
  // every rank). Bisection puts the fine layer interfaces halfway between the coarse ones; for
  // non-uniform layers the vertices are then moved onto the exact interfaces layer_z_, which gives
  // the same reference mesh as the serial one.
  unsigned int levels = 0;
  if (distributed_)
    {
      ensure_parallel_environment();
      tria_ = std::make_unique<parallel::distributed::Triangulation<2>>(MPI_COMM_WORLD);
      while (nx_ % (2u << levels) == 0 && nz_ % (2u << levels) == 0) ++levels;
    }
  else
    tria_ = std::make_unique<Triangulation<2>>();
  const unsigned int coarse_x = nx_ >> levels, coarse_z = nz_ >> levels;
  std::vector<std::vector<double>> steps(2);
  steps[0].assign(coarse_x, length_ / coarse_x);
  for (unsigned int j = 0; j < coarse_z; ++j)
    steps[1].push_back(layer_z_[(j + 1) << levels] - layer_z_[j << levels]);
  GridGenerator::subdivided_hyper_rectangle(*tria_, steps, Point<2>(0, -h0_), Point<2>(length_, 0), true);
  if (levels > 0)
    {
      tria_->refine_global(levels);
      if (c.layers != LayerDistribution::uniform)
        GridTools::transform(
          [this, levels](const Point<2> &p) {
            // The coarse layer J holding p, the bisection index inside it, the exact interface.
            const unsigned int per = 1u << levels, coarse = nz_ / per;
            unsigned int J = 0;
            while (J + 1 < coarse && p[1] > layer_z_[(J + 1) * per] + 1e-12 * h0_) ++J;
            const double z0 = layer_z_[J * per], z1 = layer_z_[(J + 1) * per];
            const auto k = static_cast<unsigned int>(std::lround((p[1] - z0) / (z1 - z0) * per));
            return Point<2>(p[0], layer_z_[J * per + std::min(k, per)]);
          },
          *tria_);
    }

  dof_.reinit(*tria_);
  dof_disp_.reinit(*tria_);
  dof_.distribute_dofs(fe_);
  dof_disp_.distribute_dofs(fe_disp_);
  displacement_.reinit(dof_disp_.n_dofs());

  // Reference position of every scalar dof (of this rank's cells and ghosts), from the affine
  // reference cells.
  const auto n = dof_.n_dofs();
  const auto &unit = fe_.get_unit_support_points();
  const unsigned int dpc = fe_.n_dofs_per_cell();
  std::vector<double> dof_x(n, std::numeric_limits<double>::quiet_NaN());
  dof_zref_.assign(n, 0.0);
  disp_z_dof_.assign(n, numbers::invalid_dof_index);
  disp_x_dof_.assign(n, numbers::invalid_dof_index);
  const std::size_t n_cells = std::size_t(nx_) * nz_;
  cells_.resize(n_cells);
  cell_dofs_.resize(n_cells);
  cell_owned_.assign(n_cells, 0);
  const double dx = length_ / nx_;
  std::vector<types::global_dof_index> local(dpc), local_disp(fe_disp_.n_dofs_per_cell());
  auto cell_disp = dof_disp_.begin_active();
  for (auto cell = dof_.begin_active(); cell != dof_.end(); ++cell, ++cell_disp)
    {
      if (cell->is_artificial()) continue;
      const Point<2> v0 = cell->vertex(0), v3 = cell->vertex(3);
      const Point<2> centre = cell->center();
      const unsigned int i = std::min<unsigned int>(nx_ - 1, static_cast<unsigned int>(centre[0] / dx));
      const unsigned int j = static_cast<unsigned int>(
        std::upper_bound(layer_z_.begin(), layer_z_.end(), centre[1]) - layer_z_.begin() - 1);
      const unsigned int index = cell_index(i, std::min(j, nz_ - 1));
      cells_[index] = cell;
      cell_owned_[index] = cell->is_locally_owned();
      cell->get_dof_indices(local);
      cell_dofs_[index] = local;
      for (unsigned int k = 0; k < dpc; ++k)
        {
          dof_x[local[k]] = v0[0] + unit[k][0] * (v3[0] - v0[0]);
          dof_zref_[local[k]] = v0[1] + unit[k][1] * (v3[1] - v0[1]);
        }
      cell_disp->get_dof_indices(local_disp);
      for (unsigned int k = 0; k < fe_disp_.n_dofs_per_cell(); ++k)
        {
          const auto ci = fe_disp_.system_to_component_index(k);
          if (ci.first == 1) disp_z_dof_[local[ci.second]] = local_disp[k];
          if (ci.first == 0) disp_x_dof_[local[ci.second]] = local_disp[k];
        }
    }
  for (types::global_dof_index d = 0; d < n; ++d)
    if (!std::isnan(dof_x[d])) relevant_dofs_.push_back(d);

  // Columns: the distinct x of the dofs (of all ranks: each contributes those it sees).
  std::vector<double> xs;
  for (auto d : relevant_dofs_) xs.push_back(dof_x[d]);
  if (distributed_)
    {
      std::vector<double> all;
      for (const auto &part : Utilities::MPI::all_gather(MPI_COMM_WORLD, xs)) all.insert(all.end(), part.begin(), part.end());
      xs = std::move(all);
    }
  std::sort(xs.begin(), xs.end());
  const double tol = 1e-9 * dx;
  std::vector<double> columns;
  for (double x : xs)
    if (columns.empty() || x > columns.back() + tol) columns.push_back(x);
  if (columns.size() != nx_ * fe_.degree + 1) throw std::logic_error("FlumeMesh: unexpected column count");
  dof_column_.assign(n, 0);
  dof_sigma_.assign(n, 0.0);
  surface_dofs_.assign(columns.size(), numbers::invalid_dof_index);
  for (auto d : relevant_dofs_)
    {
      const auto it = std::lower_bound(columns.begin(), columns.end(), dof_x[d] - tol);
      dof_column_[d] = static_cast<unsigned int>(it - columns.begin());
      dof_sigma_[d] = (dof_zref_[d] + h0_) / h0_;
      if (std::abs(dof_zref_[d]) < 1e-9 * h0_) surface_dofs_[dof_column_[d]] = d;
    }
  if (!distributed_)
    for (auto d : surface_dofs_)
      if (d == numbers::invalid_dof_index) throw std::logic_error("FlumeMesh: column without surface dof");
  // Exact end points (the far wall at L).
  columns.front() = 0.0;
  columns.back() = length_;
  surface_ = std::make_unique<SurfaceOperators>(columns, fe_.degree);
  reference_x_ = columns;
  depth_ = [c](double x) { return c.depth_at(x); };
  column_depth_.resize(columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) column_depth_[k] = c.depth_at(columns[k]);

  // Degree 2 at least: deal.II 9.4's FEValues, when it runs on one thread, takes a MappingQCache
  // of degree 1 for the triangulation's own Q1 mapping and reuses the Jacobians of the previous
  // cell on cells that are translations of it in the reference mesh (deal.II pull request 14822,
  // fixed in 9.5; ctest FnptAssembly.TheMappingOfAQ1MeshIsExactOnOneThread). A Q2 mapping carries
  // the bilinear geometry of Q1 exactly and never takes that shortcut.
  mapping_ = std::make_unique<MappingQCache<2>>(std::max(2u, fe_.degree));
  move(std::vector<double>(columns.size(), 0.0));
}

FlumeMesh::~FlumeMesh() = default;

void FlumeMesh::move(const std::vector<double> &eta)
{
  dof_z_.resize(dof_.n_dofs());
  for (const auto d : relevant_dofs_)
    {
      const unsigned int col = dof_column_[d];
      const double h = column_depth_[col];
      const double z = -h + dof_sigma_[d] * (eta[col] + h);
      dof_z_[d] = z;
      displacement_[disp_z_dof_[d]] = z - dof_zref_[d];
      // x displacement of the column: 0 unless a moving paddle has shifted it (set_paddle).
      displacement_[disp_x_dof_[d]] = surface_->x()[col] - reference_x_[col];
    }
  mapping_current_ = false;
}

const Mapping<2> &FlumeMesh::mapping() const
{
  if (!mapping_current_)
    {
      mapping_->initialize(q1_, dof_disp_, displacement_, true);
      mapping_current_ = true;
    }
  return *mapping_;
}

void FlumeMesh::set_paddle(double X, double mapping_length)
{
  if (X == paddle_x_) return;
  if (!(mapping_length > 0) || mapping_length > length_ || X >= 0.8 * mapping_length)
    throw std::runtime_error("moving paddle: displacement " + std::to_string(X) + " m against a mapping length of " +
                             std::to_string(mapping_length) + " m (need 0 < L_m <= L and X < 0.8 L_m)");
  paddle_x_ = X;
  // Linear decay of the paddle displacement over [0, L_m] (design notes §1.3); every column
  // moves rigidly, so the cells stay straight-sided in x.
  std::vector<double> x(reference_x_);
  for (auto &xj : x) xj += X * std::max(0.0, 1.0 - xj / mapping_length);
  x.back() = length_;
  *surface_ = SurfaceOperators(std::move(x), fe_.degree);
  for (std::size_t k = 0; k < column_depth_.size(); ++k) column_depth_[k] = depth_(surface_->x()[k]);
}

double FlumeMesh::min_jacobian(const std::vector<double> &eta, double &x_at) const
{
  const unsigned int p = fe_.degree;
  double N[16];
  double best = 1e300;
  x_at = 0;
  for (std::size_t e = 0; e < surface_->n_elements(); ++e)
    for (unsigned int s = 0; s <= 2 * p; ++s)
      {
        const double xi = double(s) / (2 * p);
        surface_->basis(e, xi, N);
        double col = 0;
        for (unsigned int k = 0; k <= p; ++k) col += N[k] * (eta[e * p + k] + column_depth_[e * p + k]);
        // A moving paddle also compresses the columns in x (set_paddle): det J carries the ratio
        // of the current to the rest width of the element (1 - X/L_m inside the mapping length).
        const double stretch = (surface_->x()[e * p + p] - surface_->x()[e * p]) /
                               (reference_x_[e * p + p] - reference_x_[e * p]);
        if (stretch * col / h0_ < best)
          {
            best = stretch * col / h0_;
            x_at = surface_->x()[e * p] + xi * (surface_->x()[e * p + p] - surface_->x()[e * p]);
          }
      }
  return best;
}

CellPoint FlumeMesh::locate(double x, double z, const std::vector<double> &eta) const
{
  CellPoint cp;
  const double x0 = surface_->x().front(); // the paddle face (0 unless it moves with the mesh)
  if (x < x0 || x > length_)
    {
      cp.outside_x = true;
      x = std::clamp(x, x0, length_);
    }
  std::size_t e;
  double xi;
  surface_->locate(x, e, xi);
  const unsigned int p = fe_.degree;
  double N[16];
  surface_->basis(e, xi, N);
  double eta_h = 0, h_h = 0;
  for (unsigned int k = 0; k <= p; ++k)
    {
      eta_h += N[k] * eta[e * p + k];
      h_h += N[k] * column_depth_[e * p + k];
    }
  if (z > eta_h)
    {
      cp.above_surface = true;
      z = eta_h;
    }
  if (z < -h_h)
    {
      cp.below_bed = true;
      z = -h_h;
    }
  const double sigma = (z + h_h) / (eta_h + h_h);
  const double zref = -h0_ + sigma * h0_;
  unsigned int j = static_cast<unsigned int>(std::upper_bound(layer_z_.begin(), layer_z_.end(), zref) -
                                             layer_z_.begin());
  j = std::clamp<unsigned int>(j, 1, nz_) - 1;
  cp.column = static_cast<unsigned int>(e);
  cp.layer = j;
  cp.cell = cell_index(cp.column, j);
  cp.unit = Point<2>(xi, std::clamp((zref - layer_z_[j]) / (layer_z_[j + 1] - layer_z_[j]), 0.0, 1.0));
  return cp;
}

namespace {
/// Inverse transpose of the geometry Jacobian at the unit point, from the nodal positions.
template <class Positions>
Tensor<2, 2> inverse_transpose_jacobian(const FE_Q<2> &fe, const Point<2> &unit, const Positions &pos,
                                        std::vector<Tensor<1, 2>> &unit_grads)
{
  const unsigned int dpc = fe.n_dofs_per_cell();
  unit_grads.resize(dpc);
  Tensor<2, 2> J; // J[a][b] = d x_a / d xi_b
  for (unsigned int k = 0; k < dpc; ++k)
    {
      unit_grads[k] = fe.shape_grad(k, unit);
      const Point<2> X = pos(k);
      for (unsigned int a = 0; a < 2; ++a)
        for (unsigned int b = 0; b < 2; ++b) J[a][b] += X[a] * unit_grads[k][b];
    }
  return transpose(invert(J));
}
} // namespace

void FlumeMesh::evaluate(const CellPoint &cp, const std::vector<double> &eta, const Vector<double> &v,
                         double &value, Tensor<1, 2> &gradient) const
{
  double values[2];
  Tensor<1, 2> grads[2];
  evaluate(cp, eta, v, v, values, grads);
  value = values[0];
  gradient = grads[0];
}

void FlumeMesh::evaluate(const CellPoint &cp, const std::vector<double> &eta, const Vector<double> &v1,
                         const Vector<double> &v2, double value[2], Tensor<1, 2> gradient[2]) const
{
  const auto &dofs = cell_dofs_[cp.cell];
  const auto pos = [&](unsigned int k) {
    const auto d = dofs[k];
    const unsigned int col = dof_column_[d];
    const double h = column_depth_[col];
    return Point<2>(surface_->x()[col], -h + dof_sigma_[d] * (eta[col] + h));
  };
  thread_local std::vector<Tensor<1, 2>> grads;
  const Tensor<2, 2> JinvT = inverse_transpose_jacobian(fe_, cp.unit, pos, grads);
  Tensor<1, 2> g1, g2;
  double a = 0, b = 0;
  for (unsigned int k = 0; k < dofs.size(); ++k)
    {
      const double N = fe_.shape_value(k, cp.unit);
      a += N * v1[dofs[k]];
      b += N * v2[dofs[k]];
      g1 += v1[dofs[k]] * grads[k];
      g2 += v2[dofs[k]] * grads[k];
    }
  value[0] = a;
  value[1] = b;
  gradient[0] = JinvT * g1;
  gradient[1] = JinvT * g2;
}

} // namespace hyflume::fnpt
