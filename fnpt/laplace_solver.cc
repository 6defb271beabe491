#include "fnpt/laplace_solver.h"

#include <deal.II/base/graph_coloring.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <limits>

namespace hyflume::fnpt {

using namespace dealii;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

using CellIterator = DoFHandler<2>::active_cell_iterator;

/// Per-thread FEValues for the stiffness assembly (WorkStream scratch data).
struct StiffnessScratch
{
  StiffnessScratch(const Mapping<2> &mapping, const FiniteElement<2> &fe, const Quadrature<2> &quadrature)
    : fev(mapping, fe, quadrature, update_gradients | update_JxW_values)
  {}
  StiffnessScratch(const StiffnessScratch &o)
    : fev(o.fev.get_mapping(), o.fev.get_fe(), o.fev.get_quadrature(), o.fev.get_update_flags())
  {}
  FEValues<2> fev;
};

/// One cell's stiffness matrix and dofs (WorkStream copy data); bad_x: centre of a cell whose
/// Jacobian is not positive (the mesh folded), NaN if none.
struct StiffnessCopy
{
  FullMatrix<double> local;
  std::vector<types::global_dof_index> dofs;
  double bad_x = std::numeric_limits<double>::quiet_NaN();
};
} // namespace

LaplaceSolver::LaplaceSolver(const FlumeMesh &mesh, unsigned int quadrature_points, unsigned int refactorization_interval)
  : mesh_(mesh), n_q_(quadrature_points), refactorization_interval_(std::max(1u, refactorization_interval))
{
  DynamicSparsityPattern dsp(mesh.dof_handler().n_dofs());
  DoFTools::make_sparsity_pattern(mesh.dof_handler(), dsp);
  sparsity_.copy_from(dsp);
  A_.reinit(sparsity_);
  Ac_.reinit(sparsity_);
  is_surface_.assign(mesh.dof_handler().n_dofs(), false);
  for (auto d : mesh.surface_dofs()) is_surface_[d] = true;
  colours_ = GraphColoring::make_graph_coloring(
    mesh.dof_handler().begin_active(), CellIterator(mesh.dof_handler().end()),
    std::function<std::vector<types::global_dof_index>(const CellIterator &)>([](const CellIterator &cell) {
      std::vector<types::global_dof_index> dofs(cell->get_fe().n_dofs_per_cell());
      cell->get_dof_indices(dofs);
      return dofs;
    }));
}

void LaplaceSolver::assemble_and_factorize()
{
  auto t0 = std::chrono::steady_clock::now();
  const auto &fe = mesh_.fe();
  const QGauss<2> quadrature(n_q_);
  const unsigned int dpc = fe.n_dofs_per_cell(), nq = quadrature.size();
  A_ = 0;
  // Stiffness matrix K_ij = int grad N_i . grad N_j on the current (mapped) geometry, cell by cell
  // on all threads (deal.II WorkStream; the colours share no dof, so the additions to A run in
  // parallel too). The cell cost is small (~2 us), hence the large chunks.
  auto worker = [&](const CellIterator &cell, StiffnessScratch &scratch, StiffnessCopy &copy) {
    FEValues<2> &fev = scratch.fev;
    fev.reinit(cell);
    copy.local.reinit(dpc, dpc);
    copy.dofs.resize(dpc);
    copy.bad_x = std::numeric_limits<double>::quiet_NaN();
    for (unsigned int q = 0; q < nq; ++q)
      {
        const double jxw = fev.JxW(q);
        if (!(jxw > 0)) copy.bad_x = cell->center()[0];
        for (unsigned int i = 0; i < dpc; ++i)
          {
            const Tensor<1, 2> gi = fev.shape_grad(i, q) * jxw;
            for (unsigned int j = 0; j <= i; ++j) copy.local(i, j) += gi * fev.shape_grad(j, q);
          }
      }
    for (unsigned int i = 0; i < dpc; ++i)
      for (unsigned int j = i + 1; j < dpc; ++j) copy.local(i, j) = copy.local(j, i);
    cell->get_dof_indices(copy.dofs);
  };
  std::atomic<bool> folded{false};
  std::atomic<double> folded_x{0.0};
  auto copier = [&](const StiffnessCopy &copy) {
    if (!std::isnan(copy.bad_x))
      {
        folded_x = copy.bad_x;
        folded = true;
      }
    A_.add(copy.dofs, copy.local);
  };
  WorkStream::run(colours_, worker, copier, StiffnessScratch(mesh_.mapping(), fe, quadrature), StiffnessCopy(),
                  2 * MultithreadInfo::n_threads(), 64);
  if (folded)
    throw std::runtime_error("inverted or degenerate cell at x = " + std::to_string(folded_x.load()) + " m");
  // Ac: identity rows and columns on the Dirichlet (surface) dofs.
  Ac_.copy_from(A_);
  for (types::global_dof_index r = 0; r < Ac_.m(); ++r)
    for (auto it = Ac_.begin(r); it != Ac_.end(r); ++it)
      if (is_surface_[r] || is_surface_[it->column()]) it->value() = (it->column() == r) ? 1.0 : 0.0;
  timings_.assembly += seconds_since(t0);

  if (!factorized_ || ++assemblies_since_factorization_ >= refactorization_interval_) factorize();
  else factorization_current_ = false;
}

void LaplaceSolver::factorize() const
{
  const auto t0 = std::chrono::steady_clock::now();
  umfpack_.initialize(Ac_);
  timings_.factorization += seconds_since(t0);
  ++timings_.factorizations;
  factorized_ = factorization_current_ = true;
  assemblies_since_factorization_ = 0;
}

void LaplaceSolver::neumann_load(const std::function<double(double)> &wavemaker,
                                 const std::function<double(double)> &far_wall, Vector<double> &f) const
{
  auto t0 = std::chrono::steady_clock::now();
  f.reinit(n_dofs());
  if (!wavemaker && !far_wall) return;
  const auto &fe = mesh_.fe();
  const QGauss<1> quadrature(n_q_);
  FEFaceValues<2> fv(mesh_.mapping(), fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto &cell : mesh_.dof_handler().active_cell_iterators())
    {
      if (!cell->at_boundary()) continue;
      for (const unsigned int face : cell->face_indices())
        {
          if (!cell->face(face)->at_boundary()) continue;
          const auto id = cell->face(face)->boundary_id();
          const std::function<double(double)> *g = nullptr;
          if (id == boundary::wavemaker && wavemaker) g = &wavemaker;
          if (id == boundary::far_wall && far_wall) g = &far_wall;
          if (!g) continue;
          fv.reinit(cell, face);
          cell->get_dof_indices(dofs);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double gq = (*g)(fv.quadrature_point(q)[1]) * fv.JxW(q);
              for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i) f[dofs[i]] += fv.shape_value(i, q) * gq;
            }
        }
    }
  timings_.assembly += seconds_since(t0);
}

void LaplaceSolver::solve(const std::vector<double> &surface_values, const Vector<double> &f,
                          Vector<double> &phi) const
{
  auto t0 = std::chrono::steady_clock::now();
  const auto &surf = mesh_.surface_dofs();
  Vector<double> lift(n_dofs());
  for (std::size_t k = 0; k < surf.size(); ++k) lift[surf[k]] = surface_values[k];
  Vector<double> rhs(n_dofs());
  A_.vmult(rhs, lift);
  rhs.sadd(-1.0, 1.0, f); // rhs = f - A g
  for (auto d : surf) rhs[d] = 0;
  if (factorization_current_)
    {
      umfpack_.solve(rhs);
      phi = rhs;
    }
  else if (rhs.l2_norm() == 0)
    phi.reinit(n_dofs()); // exact: no Neumann load and phi~ = 0
  else
    {
      // Ac is symmetric positive definite (identity on the Dirichlet rows and columns), and so
      // is the stale factorisation of an Ac a few stages old: preconditioned CG (Saad 2003 §9.2)
      // with the exact inverse of a nearby matrix converges in a few iterations.
      // Initial guess: the previous solution in `phi` (the last stage's phi, or phi_t), whose
      // interior part changes little from one stage to the next.
      Vector<double> x(n_dofs());
      if (phi.size() == n_dofs())
        {
          x = phi;
          x -= lift;
          for (auto d : surf) x[d] = 0;
        }
      SolverControl control(100, 1e-12 * rhs.l2_norm(), false, false);
      SolverCG<Vector<double>> cg(control);
      try
        {
          cg.solve(Ac_, x, rhs, umfpack_);
          phi = x;
          ++timings_.cg_solves;
          timings_.cg_iterations += control.last_step();
        }
      catch (const SolverControl::NoConvergence &)
        {
          // The geometry moved too far for the old factorisation: refactorise now.
          timings_.solve += seconds_since(t0);
          factorize();
          t0 = std::chrono::steady_clock::now();
          phi = rhs;
          umfpack_.solve(phi);
        }
    }
  phi += lift;
  timings_.solve += seconds_since(t0);
  ++timings_.solves;
}

void LaplaceSolver::surface_flux(const Vector<double> &phi, const Vector<double> &f, std::vector<double> &r) const
{
  const auto &surf = mesh_.surface_dofs();
  r.resize(surf.size());
  for (std::size_t k = 0; k < surf.size(); ++k)
    {
      const auto row = surf[k];
      double s = -f[row];
      for (auto it = A_.begin(row); it != A_.end(row); ++it) s += it->value() * phi[it->column()];
      r[k] = s;
    }
}

double LaplaceSolver::dirichlet_energy(const Vector<double> &phi) const { return A_.matrix_norm_square(phi); }

} // namespace hyflume::fnpt
