#include "fnpt/laplace_solver.h"

#include "fnpt/parallel.h"

#include <deal.II/base/graph_coloring.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <petscksp.h>
#include <suitesparse/cholmod.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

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

/// K_ij = int grad N_i . grad N_j over one cell of the current (mapped) geometry.
void cell_stiffness(const CellIterator &cell, StiffnessScratch &scratch, StiffnessCopy &copy)
{
  FEValues<2> &fev = scratch.fev;
  fev.reinit(cell);
  const unsigned int dpc = fev.get_fe().n_dofs_per_cell(), nq = fev.n_quadrature_points;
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
}
} // namespace

// ---------------------------------------------------------------------------------------------
// MPI/PETSc environment (fnpt/parallel.h).

namespace {
std::unique_ptr<Utilities::MPI::MPI_InitFinalize> mpi_session;
} // namespace

void ensure_parallel_environment()
{
  if (mpi_session) return;
  static int argc = 1;
  static char name[] = "hyflume";
  static char *argv_storage[] = {name, nullptr};
  static char **argv = argv_storage;
  // MPI_InitFinalize also starts PETSc. Thread limit numbers::invalid_unsigned_int: keep deal.II's
  // thread default (set_thread_limit below may lower it).
  mpi_session = std::make_unique<Utilities::MPI::MPI_InitFinalize>(argc, argv, numbers::invalid_unsigned_int);
  std::atexit([] { mpi_session.reset(); });
}

int mpi_rank() { return mpi_session ? static_cast<int>(Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)) : 0; }
int mpi_size() { return mpi_session ? static_cast<int>(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) : 1; }
int max_over_ranks(int value) { return mpi_size() > 1 ? Utilities::MPI::max(value, MPI_COMM_WORLD) : value; }

void set_thread_limit(unsigned int threads)
{
  if (threads > 0) MultithreadInfo::set_thread_limit(threads);
}
unsigned int thread_count() { return MultithreadInfo::n_threads(); }

// ---------------------------------------------------------------------------------------------
// PETSc backend: the rows [n r / P, n (r + 1) / P) of Ac on rank r of P, one KSP for both
// Laplace problems of a geometry. Direct: MUMPS Cholesky (PREONLY). Iterative: CG to 1e-12
// preconditioned by hypre BoomerAMG. With a refactorisation interval N > 1 the preconditioner
// (the MUMPS factorisation or the AMG hierarchy) is rebuilt at every N-th assembly only and CG
// runs on the current matrix in between (KSPSetReusePreconditioner).

namespace {
void petsc_check(PetscErrorCode ierr, const char *what)
{
  if (ierr != 0) throw std::runtime_error(std::string("PETSc error in ") + what + " (code " + std::to_string(ierr) + ")");
}
} // namespace

/// The KSP of both PETSc backends (replicated rows or distributed mesh): MUMPS Cholesky (PREONLY),
/// or CG to 1e-12 preconditioned by BoomerAMG or, between refactorisations, by the last MUMPS
/// factorisation.
struct PetscKsp
{
  KSP ksp = nullptr;
  bool iterative = false;
  PetscKsp(MPI_Comm comm, LinearSolverType type, unsigned int interval)
  {
    iterative = type == LinearSolverType::amg || interval > 1;
    petsc_check(KSPCreate(comm, &ksp), "KSPCreate");
    PC pc;
    petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
    if (type == LinearSolverType::amg)
      {
        petsc_check(PCSetType(pc, PCHYPRE), "PCSetType(hypre)");
        petsc_check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType(boomeramg)");
      }
    else
      {
        petsc_check(PCSetType(pc, PCCHOLESKY), "PCSetType(cholesky)");
        petsc_check(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType(mumps)");
      }
    petsc_check(KSPSetType(ksp, iterative ? KSPCG : KSPPREONLY), "KSPSetType");
    if (iterative)
      {
        // Relative to the right-hand side, as the UMFPACK-preconditioned CG: 1e-12.
        petsc_check(KSPSetTolerances(ksp, 1e-12, 1e-300, PETSC_DEFAULT, 1000), "KSPSetTolerances");
        petsc_check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
        petsc_check(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
      }
  }
  PetscKsp(const PetscKsp &) = delete;
  PetscKsp &operator=(const PetscKsp &) = delete;
  ~PetscKsp()
  {
    if (ksp) KSPDestroy(&ksp);
  }
  /// The operator for the next solves; rebuild: a new preconditioner (factorisation or AMG
  /// hierarchy) now, else keep the last one.
  void set_operator(Mat A, bool rebuild)
  {
    petsc_check(KSPSetOperators(ksp, A, A), "KSPSetOperators");
    petsc_check(KSPSetReusePreconditioner(ksp, rebuild ? PETSC_FALSE : PETSC_TRUE), "KSPSetReusePreconditioner");
    if (rebuild) petsc_check(KSPSetUp(ksp), "KSPSetUp (factorisation / AMG set-up)");
  }
  /// x <- A^-1 b (x is the initial guess when iterative); the iterations (0 for the direct solve).
  int solve(Vec b, Vec x)
  {
    petsc_check(KSPSolve(ksp, b, x), "KSPSolve");
    KSPConvergedReason reason;
    petsc_check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
    if (reason < 0)
      throw std::runtime_error("the PETSc Laplace solve did not converge (KSPConvergedReason " + std::to_string(reason) + ")");
    PetscInt its = 0;
    petsc_check(KSPGetIterationNumber(ksp, &its), "KSPGetIterationNumber");
    return iterative ? static_cast<int>(its) : 0;
  }
};

struct LaplaceSolver::Petsc
{
  MPI_Comm comm = MPI_COMM_WORLD;
  types::global_dof_index begin = 0, end = 0, n = 0;
  std::vector<int> counts, displacements; // rows per rank, first row per rank (MPI_Allgatherv)
  PETScWrappers::MPI::SparseMatrix A;
  PETScWrappers::MPI::Vector x, b;
  std::unique_ptr<PetscKsp> ksp;
  std::vector<types::global_dof_index> cols;
  std::vector<PetscScalar> vals;
  std::vector<double> gathered;

  Petsc(const SparsityPattern &pattern, LinearSolverType type, unsigned int interval)
  {
    n = pattern.n_rows();
    const int P = mpi_size(), r = mpi_rank();
    counts.resize(P);
    displacements.resize(P);
    for (int q = 0; q < P; ++q)
      {
        const auto b0 = n * q / P, b1 = n * (q + 1) / P;
        displacements[q] = static_cast<int>(b0);
        counts[q] = static_cast<int>(b1 - b0);
      }
    begin = n * r / P;
    end = n * (r + 1) / P;
    IndexSet owned(n);
    owned.add_range(begin, end);
    owned.compress();
    DynamicSparsityPattern dsp(n);
    for (types::global_dof_index row = 0; row < n; ++row)
      for (auto it = pattern.begin(row); it != pattern.end(row); ++it) dsp.add(row, it->column());
    A.reinit(owned, owned, dsp, comm);
    x.reinit(owned, comm);
    b.reinit(owned, comm);
    gathered.resize(n);
    ksp = std::make_unique<PetscKsp>(comm, type, interval);
  }

  /// Copies this rank's rows of Ac and hands them to the KSP; rebuild: a new preconditioner
  /// (factorisation or AMG hierarchy) now.
  void load(const SparseMatrix<double> &Ac, bool rebuild)
  {
    for (types::global_dof_index row = begin; row < end; ++row)
      {
        cols.clear();
        vals.clear();
        for (auto it = Ac.begin(row); it != Ac.end(row); ++it)
          {
            cols.push_back(it->column());
            vals.push_back(it->value());
          }
        A.set(row, cols, vals);
      }
    A.compress(VectorOperation::insert);
    ksp->set_operator(A, rebuild);
  }

  /// Solves Ac x = rhs (x starts from `guess` when iterative); the whole solution on every rank.
  /// Returns the iterations (0 for the direct solve).
  int solve(const Vector<double> &rhs, const Vector<double> &guess, Vector<double> &solution)
  {
    PetscScalar *pb, *px;
    petsc_check(VecGetArray(b, &pb), "VecGetArray");
    petsc_check(VecGetArray(x, &px), "VecGetArray");
    for (auto i = begin; i < end; ++i)
      {
        pb[i - begin] = rhs[i];
        px[i - begin] = guess.size() == n ? guess[i] : 0.0;
      }
    petsc_check(VecRestoreArray(b, &pb), "VecRestoreArray");
    petsc_check(VecRestoreArray(x, &px), "VecRestoreArray");
    const int its = ksp->solve(b, x);
    const PetscScalar *cx;
    petsc_check(VecGetArrayRead(x, &cx), "VecGetArrayRead");
    const int r = mpi_rank();
    MPI_Allgatherv(cx, counts[r], MPI_DOUBLE, gathered.data(), counts.data(), displacements.data(), MPI_DOUBLE, comm);
    petsc_check(VecRestoreArrayRead(x, &cx), "VecRestoreArrayRead");
    solution.reinit(n);
    for (types::global_dof_index i = 0; i < n; ++i) solution[i] = gathered[i];
    return its;
  }
};

// ---------------------------------------------------------------------------------------------
// Distributed-mesh backend (FlumeMesh::distributed()): each rank assembles its own cells into the
// unconstrained A, a distributed PETSc matrix on the DoFHandler's partition, and Ac is a copy of A
// with the Dirichlet rows and columns of the surface dofs replaced by the identity; the same KSP as
// the replicated backend. The caller's dealii::Vector objects (global
// length) hold this rank's relevant entries only: owned entries for the loads f, relevant
// (owned + ghost) entries for phi, enough to evaluate phi on this rank's cells.

struct LaplaceSolver::Distributed
{
  MPI_Comm comm = MPI_COMM_WORLD;
  const FlumeMesh &mesh;
  IndexSet owned, relevant;
  types::global_dof_index begin = 0, end = 0;
  std::vector<types::global_dof_index> relevant_list;
  std::vector<std::pair<std::size_t, types::global_dof_index>> owned_surface; // (column, dof)
  std::vector<PetscInt> surface_rows; // the owned surface dofs
  PETScWrappers::MPI::SparseMatrix A, Ac;
  PETScWrappers::MPI::Vector g, rhs, x, work, ghosted;
  PetscKsp ksp;
  std::vector<double> values;

  Distributed(const FlumeMesh &m, LinearSolverType type, unsigned int interval)
    : mesh(m), ksp(MPI_COMM_WORLD, type, interval)
  {
    const auto &dof = mesh.dof_handler();
    owned = dof.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof, relevant);
    if (owned.n_intervals() > 1) throw std::logic_error("distributed Laplace solver: owned dofs not contiguous");
    begin = owned.n_elements() ? *owned.begin() : 0;
    end = begin + owned.n_elements();
    for (auto d : relevant) relevant_list.push_back(d);
    const auto &surf = mesh.surface_dofs();
    for (std::size_t k = 0; k < surf.size(); ++k)
      if (surf[k] != numbers::invalid_dof_index && owned.is_element(surf[k]))
        {
          owned_surface.emplace_back(k, surf[k]);
          surface_rows.push_back(static_cast<PetscInt>(surf[k]));
        }
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof, dsp);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    A.reinit(owned, owned, dsp, comm);
    Ac.reinit(owned, owned, dsp, comm);
    IndexSet ghosts = relevant;
    ghosts.subtract_set(owned);
    for (auto *v : {&g, &rhs, &x, &work}) v->reinit(owned, comm);
    ghosted.reinit(owned, ghosts, comm);
  }

  /// A and Ac on this rank's cells (one thread: the ranks are the parallelism).
  void assemble(StiffnessScratch &scratch)
  {
    A = 0;
    StiffnessCopy copy;
    double bad_x = std::numeric_limits<double>::quiet_NaN();
    for (const auto &cell : mesh.dof_handler().active_cell_iterators())
      {
        if (!cell->is_locally_owned()) continue;
        cell_stiffness(cell, scratch, copy);
        if (!std::isnan(copy.bad_x)) bad_x = copy.bad_x;
        A.add(copy.dofs, copy.local);
      }
    A.compress(VectorOperation::add);
    // Ac: a copy of A (same pattern) with the Dirichlet rows and columns replaced by the identity
    // (PETSc MatZeroRowsColumns, each rank naming its own surface rows).
    petsc_check(MatCopy(A, Ac, SAME_NONZERO_PATTERN), "MatCopy");
    petsc_check(MatZeroRowsColumns(Ac, static_cast<PetscInt>(surface_rows.size()), surface_rows.data(), 1.0,
                                   nullptr, nullptr),
                "MatZeroRowsColumns");
    // Every rank learns of a folded cell anywhere, so that all stop together.
    const double worst = Utilities::MPI::max(std::isnan(bad_x) ? -1e300 : bad_x, comm);
    if (worst > -1e300) throw std::runtime_error("inverted or degenerate cell at x = " + std::to_string(worst) + " m");
  }

  /// p <- the owned entries of v.
  void to_petsc(const Vector<double> &v, PETScWrappers::MPI::Vector &p) const
  {
    PetscScalar *a;
    petsc_check(VecGetArray(p, &a), "VecGetArray");
    for (auto i = begin; i < end; ++i) a[i - begin] = v[i];
    petsc_check(VecRestoreArray(p, &a), "VecRestoreArray");
  }

  /// f: the Neumann load summed over the ranks' cells, owned entries only.
  void finish_load(Vector<double> &f)
  {
    std::vector<PetscScalar> add;
    std::vector<types::global_dof_index> idx;
    for (auto d : relevant_list)
      if (f[d] != 0) idx.push_back(d), add.push_back(f[d]);
    work = 0;
    work.add(idx, add);
    work.compress(VectorOperation::add);
    f = 0;
    const PetscScalar *a;
    petsc_check(VecGetArrayRead(work, &a), "VecGetArrayRead");
    for (auto i = begin; i < end; ++i) f[i] = a[i - begin];
    petsc_check(VecRestoreArrayRead(work, &a), "VecRestoreArrayRead");
  }

  /// phi with the surface values and the load f (owned entries); phi: relevant entries. The
  /// iterations of CG (0 for a direct solve).
  int solve(const std::vector<double> &surface_values, const Vector<double> &f, Vector<double> &phi)
  {
    g = 0;
    for (const auto &[k, d] : owned_surface) g(d) = surface_values[k];
    g.compress(VectorOperation::insert);
    A.vmult(rhs, g);
    to_petsc(f, work);
    rhs.sadd(-1.0, 1.0, work); // rhs = f - A g
    for (const auto &[k, d] : owned_surface) rhs(d) = 0;
    rhs.compress(VectorOperation::insert);
    int its = 0;
    if (rhs.l2_norm() == 0)
      x = 0; // exact: no Neumann load and phi~ = 0
    else
      {
        // Warm start (CG): the previous solution's interior part.
        if (ksp.iterative && phi.size() == mesh.dof_handler().n_dofs())
          {
            to_petsc(phi, x);
            for (const auto &[k, d] : owned_surface) x(d) = 0;
            x.compress(VectorOperation::insert);
          }
        else
          x = 0;
        its = ksp.solve(rhs, x);
      }
    x += g;
    ghosted = x;
    values.resize(relevant_list.size());
    ghosted.extract_subvector_to(relevant_list, values);
    phi.reinit(mesh.dof_handler().n_dofs());
    for (std::size_t i = 0; i < relevant_list.size(); ++i) phi[relevant_list[i]] = values[i];
    return its;
  }

  /// r_Gamma = (A phi - f) on the surface, whole on every rank (each column summed from its owner).
  void surface_flux(const Vector<double> &phi, const Vector<double> &f, std::vector<double> &r)
  {
    to_petsc(phi, x);
    A.vmult(work, x);
    r.assign(mesh.surface_dofs().size(), 0.0);
    const PetscScalar *a;
    petsc_check(VecGetArrayRead(work, &a), "VecGetArrayRead");
    for (const auto &[k, d] : owned_surface) r[k] = a[d - begin] - f[d];
    petsc_check(VecRestoreArrayRead(work, &a), "VecRestoreArrayRead");
    Utilities::MPI::sum(r, comm, r);
  }

  double dirichlet_energy(const Vector<double> &phi)
  {
    to_petsc(phi, x);
    return A.matrix_norm_square(x);
  }
};

// ---------------------------------------------------------------------------------------------
// CHOLMOD backend: Ac is symmetric positive definite (identity on the Dirichlet rows and
// columns) with a sparsity pattern fixed for the whole run, so the fill-reducing ordering and the
// symbolic factorisation are done once (cholmod_analyze) and every refactorisation is numeric only
// (cholmod_factorize), supernodal Cholesky (Chen, Davis, Hager & Rajamanickam 2008). The lower
// triangle is stored in compressed columns: column r of it is row r of the CSR matrix, columns >= r.

struct LaplaceSolver::Cholmod
{
  cholmod_common common;
  cholmod_sparse *A = nullptr;
  cholmod_factor *L = nullptr;
  cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;
  std::vector<std::size_t> slot; // CSC position of each kept CSR entry, in CSR iteration order
  std::size_t n = 0;

  explicit Cholmod(const SparsityPattern &pattern)
  {
    cholmod_start(&common);
    n = pattern.n_rows();
    // Columns of the lower triangle, rows sorted.
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> cols(n); // (row, CSR order index)
    std::size_t k = 0, kept = 0;
    for (std::size_t r = 0; r < n; ++r)
      for (auto it = pattern.begin(r); it != pattern.end(r); ++it)
        if (it->column() >= r) cols[r].push_back({it->column(), k++}), ++kept;
    A = cholmod_allocate_sparse(n, n, kept, /*sorted*/ 1, /*packed*/ 1, /*stype lower*/ -1, CHOLMOD_REAL, &common);
    if (!A) throw std::runtime_error("CHOLMOD: cannot allocate the matrix");
    auto *Ap = static_cast<int *>(A->p);
    auto *Ai = static_cast<int *>(A->i);
    slot.resize(kept);
    std::size_t pos = 0;
    for (std::size_t c = 0; c < n; ++c)
      {
        Ap[c] = static_cast<int>(pos);
        std::sort(cols[c].begin(), cols[c].end());
        for (const auto &[row, order] : cols[c])
          {
            Ai[pos] = static_cast<int>(row);
            slot[order] = pos++;
          }
      }
    Ap[n] = static_cast<int>(pos);
    common.supernodal = CHOLMOD_AUTO;
    L = cholmod_analyze(A, &common);
    if (!L || common.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD: symbolic analysis failed");
    B = cholmod_zeros(n, 1, CHOLMOD_REAL, &common);
  }
  ~Cholmod()
  {
    cholmod_free_dense(&B, &common);
    cholmod_free_dense(&X, &common);
    cholmod_free_dense(&Y, &common);
    cholmod_free_dense(&E, &common);
    cholmod_free_factor(&L, &common);
    cholmod_free_sparse(&A, &common);
    cholmod_finish(&common);
  }
  void factorize(const SparseMatrix<double> &Ac)
  {
    auto *Ax = static_cast<double *>(A->x);
    std::size_t k = 0;
    for (std::size_t r = 0; r < n; ++r)
      for (auto it = Ac.begin(r); it != Ac.end(r); ++it)
        if (it->column() >= r) Ax[slot[k++]] = it->value();
    cholmod_factorize(A, L, &common);
    if (common.status != CHOLMOD_OK)
      throw std::runtime_error(common.status == CHOLMOD_NOT_POSDEF
                                 ? "CHOLMOD: the Laplace matrix is not positive definite (folded mesh?)"
                                 : "CHOLMOD: numeric factorisation failed (status " + std::to_string(common.status) + ")");
  }
  void solve(Vector<double> &x)
  {
    auto *b = static_cast<double *>(B->x);
    for (std::size_t i = 0; i < n; ++i) b[i] = x[i];
    if (!cholmod_solve2(CHOLMOD_A, L, B, nullptr, &X, nullptr, &Y, &E, &common))
      throw std::runtime_error("CHOLMOD: solve failed");
    const auto *xs = static_cast<const double *>(X->x);
    for (std::size_t i = 0; i < n; ++i) x[i] = xs[i];
  }
};

namespace {
/// The current CHOLMOD or UMFPACK factorisation as a preconditioner for deal.II's SolverCG.
struct DirectPreconditioner
{
  std::function<void(Vector<double> &)> apply;
  void vmult(Vector<double> &dst, const Vector<double> &src) const
  {
    dst = src;
    apply(dst);
  }
};
} // namespace

void LaplaceSolver::direct_solve(Vector<double> &x) const
{
  if (cholmod_) cholmod_->solve(x);
  else umfpack_.solve(x);
}

LaplaceSolver::~LaplaceSolver() = default;

LaplaceSolver::LaplaceSolver(const FlumeMesh &mesh, unsigned int quadrature_points, unsigned int refactorization_interval,
                             LinearSolverType solver)
  : mesh_(mesh), n_q_(quadrature_points), refactorization_interval_(std::max(1u, refactorization_interval))
{
  if (mesh.distributed())
    {
      if (solver != LinearSolverType::mumps && solver != LinearSolverType::amg)
        throw std::invalid_argument("a distributed mesh needs FNPT/Mesh/Linear solver = mumps or amg");
      distributed_ = std::make_unique<Distributed>(mesh, solver, refactorization_interval_);
      return;
    }
  DynamicSparsityPattern dsp(mesh.dof_handler().n_dofs());
  DoFTools::make_sparsity_pattern(mesh.dof_handler(), dsp);
  sparsity_.copy_from(dsp);
  A_.reinit(sparsity_);
  Ac_.reinit(sparsity_);
  is_surface_.assign(mesh.dof_handler().n_dofs(), false);
  for (auto d : mesh.surface_dofs()) is_surface_[d] = true;
  if (solver == LinearSolverType::mumps || solver == LinearSolverType::amg)
    {
      ensure_parallel_environment();
      petsc_ = std::make_unique<Petsc>(sparsity_, solver, refactorization_interval_);
    }
  else if (mpi_size() > 1)
    throw std::invalid_argument("CHOLMOD and UMFPACK are serial: with mpirun choose FNPT/Mesh/Linear solver = mumps or amg");
  else if (solver == LinearSolverType::cholmod)
    cholmod_ = std::make_unique<Cholmod>(sparsity_);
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
  if (distributed_)
    {
      StiffnessScratch scratch(mesh_.mapping(), fe, quadrature);
      distributed_->assemble(scratch);
      timings_.assembly += seconds_since(t0);
      if (!factorized_ || ++assemblies_since_factorization_ >= refactorization_interval_) factorize();
      else
        {
          factorization_current_ = false;
          distributed_->ksp.set_operator(distributed_->Ac, false);
        }
      return;
    }
  A_ = 0;
  // Stiffness matrix K_ij = int grad N_i . grad N_j on the current (mapped) geometry, cell by cell
  // on all threads (deal.II WorkStream; the colours share no dof, so the additions to A run in
  // parallel too). The cell cost is small (~2 us), hence the large chunks.
  auto worker = [](const CellIterator &cell, StiffnessScratch &scratch, StiffnessCopy &copy) {
    cell_stiffness(cell, scratch, copy);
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
  else
    {
      factorization_current_ = false;
      if (petsc_)
        {
          // The current matrix for CG, the preconditioner of an earlier one.
          const auto t1 = std::chrono::steady_clock::now();
          petsc_->load(Ac_, false);
          timings_.assembly += seconds_since(t1);
        }
    }
}

void LaplaceSolver::factorize() const
{
  const auto t0 = std::chrono::steady_clock::now();
  if (distributed_) distributed_->ksp.set_operator(distributed_->Ac, true);
  else if (petsc_) petsc_->load(Ac_, true);
  else if (cholmod_) cholmod_->factorize(Ac_);
  else umfpack_.initialize(Ac_);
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
      if (!cell->is_locally_owned() || !cell->at_boundary()) continue;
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
  if (distributed_) distributed_->finish_load(f);
  timings_.assembly += seconds_since(t0);
}

void LaplaceSolver::solve(const std::vector<double> &surface_values, const Vector<double> &f,
                          Vector<double> &phi) const
{
  auto t0 = std::chrono::steady_clock::now();
  if (distributed_)
    {
      const int its = distributed_->solve(surface_values, f, phi);
      if (its > 0)
        {
          ++timings_.cg_solves;
          timings_.cg_iterations += its;
        }
      timings_.solve += seconds_since(t0);
      ++timings_.solves;
      return;
    }
  const auto &surf = mesh_.surface_dofs();
  Vector<double> lift(n_dofs());
  for (std::size_t k = 0; k < surf.size(); ++k) lift[surf[k]] = surface_values[k];
  Vector<double> rhs(n_dofs());
  A_.vmult(rhs, lift);
  rhs.sadd(-1.0, 1.0, f); // rhs = f - A g
  for (auto d : surf) rhs[d] = 0;
  if (petsc_)
    {
      // PETSc: MUMPS (direct, or CG preconditioned by an earlier factorisation) or CG + AMG,
      // warm-started from the previous solution's interior part.
      Vector<double> guess;
      if (rhs.l2_norm() == 0)
        {
          phi.reinit(n_dofs()); // exact: no Neumann load and phi~ = 0
          phi += lift;
          timings_.solve += seconds_since(t0);
          ++timings_.solves;
          return;
        }
      if (phi.size() == n_dofs())
        {
          guess = phi;
          guess -= lift;
          for (auto d : surf) guess[d] = 0;
        }
      const int its = petsc_->solve(rhs, guess, phi);
      if (its > 0)
        {
          ++timings_.cg_solves;
          timings_.cg_iterations += its;
        }
    }
  else if (factorization_current_)
    {
      direct_solve(rhs);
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
          const DirectPreconditioner preconditioner{[this](Vector<double> &v) { direct_solve(v); }};
          cg.solve(Ac_, x, rhs, preconditioner);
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
          direct_solve(phi);
        }
    }
  phi += lift;
  timings_.solve += seconds_since(t0);
  ++timings_.solves;
}

void LaplaceSolver::surface_flux(const Vector<double> &phi, const Vector<double> &f, std::vector<double> &r) const
{
  if (distributed_)
    {
      distributed_->surface_flux(phi, f, r);
      return;
    }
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

double LaplaceSolver::dirichlet_energy(const Vector<double> &phi) const
{
  return distributed_ ? distributed_->dirichlet_energy(phi) : A_.matrix_norm_square(phi);
}

} // namespace hyflume::fnpt
