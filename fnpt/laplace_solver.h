// The Laplace problem for the velocity potential on the current (sigma-mapped) geometry, and the
// consistent normal flux on the free surface (design notes §1.2, §2.3).
//
//   Delta phi = 0 in Omega(t),  phi = phi~ on the free surface (Dirichlet),
//   d phi/dn = g_N on the walls, the bed and the wavemaker (Neumann, in the load f).
//
// The stiffness matrix A_ij = int grad N_i . grad N_j is assembled unconstrained on a fixed
// sparsity pattern; the Dirichlet rows and columns of a copy Ac are replaced by the identity
// and Ac (symmetric positive definite) is factorised once per geometry: CHOLMOD sparse
// Cholesky with one symbolic analysis per run (default), UMFPACK through deal.II, or PETSc (MUMPS
// Cholesky, or CG with BoomerAMG) on the MPI ranks' rows (FnptConfig::linear_solver). A
// Dirichlet solve is a lifting: phi = g + Ac^-1 (f - A g) with g the surface values. The same
// factorisation serves phi and the acceleration potential phi_t (same Dirichlet/Neumann
// partition). The weak normal flux r = A phi - f restricted to the surface dofs,
// r_i = int_Gamma N_i phi_n ds, is what the kinematic condition needs (design notes pitfall 6:
// r must come from the unconstrained A).
//
// On a distributed mesh (FlumeMesh::distributed()) each rank assembles A on its own cells into a
// distributed PETSc matrix, Ac is its copy with the Dirichlet rows and columns replaced by the
// identity, and the same PETSc KSP solves; the dealii::Vector arguments
// keep the global length but hold this rank's entries only (owned for the loads, owned and ghost
// for phi), and surface_flux() and dirichlet_energy() return the global results on every rank.
// All calls are collective.
#pragma once

#include "fnpt/flume_mesh.h"

#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/vector.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <functional>
#include <memory>
#include <vector>

namespace hyflume::fnpt {

struct SolverTimings
{
  double assembly = 0, factorization = 0, solve = 0; // [s] accumulated
  std::size_t factorizations = 0, solves = 0;
  std::size_t cg_solves = 0, cg_iterations = 0; // solves by CG with a stale factorisation
};

class LaplaceSolver
{
public:
  /// `quadrature_points`: Gauss points per direction (p + 2 over-integrates the curved cells).
  /// `refactorization_interval` N: factorise Ac at every N-th assembly only (1: every one).
  /// `solver`: CHOLMOD or UMFPACK (serial), or PETSc (MUMPS or CG + BoomerAMG) on the rows of
  /// this MPI rank.
  LaplaceSolver(const FlumeMesh &mesh, unsigned int quadrature_points, unsigned int refactorization_interval = 1,
                LinearSolverType solver = LinearSolverType::cholmod);
  ~LaplaceSolver();

  /// Assembles A on the mesh's current geometry (its nodal positions after the last move()) and
  /// factorises Ac (or, between refactorisations, keeps the last factorisation as the
  /// preconditioner of CG).
  void assemble_and_factorize();

  /// Neumann load f_i = int N_i g ds on the wavemaker (x = 0) and the far wall (x = L), with
  /// g(z) the outward normal derivative d phi/dn there; empty functions mean g = 0.
  void neumann_load(const std::function<double(double z)> &wavemaker, const std::function<double(double z)> &far_wall,
                    dealii::Vector<double> &f) const;

  /// Forgets the factorisation: the next assembly factorises, as a new solver's first does.
  void discard_factorization()
  {
    factorized_ = false;
    factorization_current_ = false;
  }
  /// phi with phi = surface_values on the free surface and the Neumann load f.
  void solve(const std::vector<double> &surface_values, const dealii::Vector<double> &f,
             dealii::Vector<double> &phi) const;

  /// r_Gamma = (A phi - f) on the surface dofs, ordered by x.
  void surface_flux(const dealii::Vector<double> &phi, const dealii::Vector<double> &f, std::vector<double> &r) const;

  /// phi^T A phi = int |grad phi|^2 (twice the kinetic energy over rho).
  double dirichlet_energy(const dealii::Vector<double> &phi) const;

  std::size_t n_dofs() const { return mesh_.dof_handler().n_dofs(); }
  const SolverTimings &timings() const { return timings_; }
  const dealii::SparseMatrix<double> &matrix() const { return A_; }

private:
  const FlumeMesh &mesh_;
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> A_, Ac_;
  // The stiffness kernel and, on a replicated mesh, the coloured cells and A's value slots of
  // their entries (laplace_solver.cc).
  struct Assembly;
  std::unique_ptr<Assembly> assembly_;
  // The factorisation is a cache of Ac: solve() may refresh it when CG stalls.
  mutable dealii::SparseDirectUMFPACK umfpack_;
  unsigned int refactorization_interval_ = 1;
  mutable unsigned int assemblies_since_factorization_ = 0;
  mutable bool factorization_current_ = false; // umfpack_ holds the factorisation of the current Ac
  mutable bool factorized_ = false;
  mutable SolverTimings timings_;
  void factorize() const;
  // PETSc backend (laplace_solver.cc): distributed copy of Ac, its KSP, the MPI layout.
  struct Petsc;
  std::unique_ptr<Petsc> petsc_;
  // CHOLMOD backend (laplace_solver.cc): the upper triangle of P Ac P^T in compressed columns,
  // its symbolic analysis (once) and numeric factor.
  struct Cholmod;
  std::unique_ptr<Cholmod> cholmod_;
  // Distributed-mesh backend (laplace_solver.cc): PETSc A and Ac assembled on this rank's cells.
  struct Distributed;
  std::unique_ptr<Distributed> distributed_;
  /// x <- Ac^-1 x with the current factorisation (CHOLMOD or UMFPACK).
  void direct_solve(dealii::Vector<double> &x) const;
};

} // namespace hyflume::fnpt
