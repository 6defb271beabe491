#include "fnpt/laplace_solver.h"

#include "fnpt/parallel.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/parallel.h>
#include <deal.II/dofs/dof_tools.h>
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
#include <numeric>
#include <stdexcept>
#include <string>

namespace hyflume::fnpt {

using namespace dealii;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The value array of a SparseMatrix. deal.II stores the entries in the order of their global
/// index in the sparsity pattern (SparsityPattern::operator()(i, j), Accessor::global_index());
/// entry 0 is the diagonal of row 0, which a square pattern stores first.
const double *value_array(const SparseMatrix<double> &m) { return &m(0, 0); }
double *value_array(SparseMatrix<double> &m) { return &m(0, 0); }

/// Nodes per cell of the elements the kernels below take: Q1 to Q4 (the case file's range).
constexpr unsigned int max_dofs_per_cell = 25;

/// dpc, checked to be that of Q1 to Q4.
unsigned int checked_dofs_per_cell(const FiniteElement<2> &fe)
{
  const unsigned int dpc = fe.n_dofs_per_cell();
  if (dpc != 4 && dpc != 9 && dpc != 16 && dpc != max_dofs_per_cell)
    throw std::invalid_argument("FNPT Laplace solver: element degree 1 to 4 only");
  return dpc;
}

/// The error of a cell whose det J is not positive (or NaN) somewhere: the mesh folded.
[[noreturn]] void throw_folded_cell(double x)
{
  throw std::runtime_error("inverted or degenerate cell at x = " + std::to_string(x) + " m");
}

/// The stiffness matrix K_ij = int grad N_i . grad N_j of one cell of the sigma mesh, from the
/// positions of its nodes.
///
/// A cell's geometry is the FE_Q(p) interpolation of its nodes' positions
/// (x_col, -h + sigma (eta + h)) (flume_mesh.h): the same geometry as the mesh's mapping (a
/// MappingQCache of the FE_Q(p) displacement) and FlumeMesh::evaluate. With the reference
/// gradients of the shape functions tabulated once at the Gauss points,
///     J(q) = sum_k X_k (x) grad^N_k(q),     B_k(q) = sqrt(w_q det J(q)) J(q)^-T grad^N_k(q),
///     K_ij = sum_q B_i(q) . B_j(q),
/// which is what FEValues on the mapped cell computes, sum_q w_q det J G_i . G_j with
/// G = J^-T grad^N (ctest FnptAssembly.*), without its per-cell set-up (the mapping's Jacobians
/// through the generic transform, the cell-similarity check). Splitting the weight as
/// sqrt(w det J) on both factors makes K symmetric to the last bit however the products are
/// rounded, and lets the compiler vectorise the rows of K (docs/performance.md, stop 26).
class CellStiffness
{
public:
  CellStiffness(const FiniteElement<2> &fe, unsigned int n_q_1d)
    : dpc_(checked_dofs_per_cell(fe))
  {
    const QGauss<2> quadrature(n_q_1d);
    nq_ = quadrature.size();
    w_ = quadrature.get_weights();
    grad_xi_.resize(nq_ * dpc_);
    grad_eta_.resize(nq_ * dpc_);
    for (unsigned int q = 0; q < nq_; ++q)
      for (unsigned int k = 0; k < dpc_; ++k)
        {
          const Tensor<1, 2> g = fe.shape_grad(k, quadrature.point(q));
          grad_xi_[q * dpc_ + k] = g[0];
          grad_eta_[q * dpc_ + k] = g[1];
        }
  }
  unsigned int dofs_per_cell() const { return dpc_; }
  /// Size of the `scratch` that compute() needs.
  std::size_t scratch_size() const { return 2 * dpc_ + 2 * std::size_t(nq_) * dpc_; }

  /// K (dpc x dpc, row major) of the cell-table entry `index`; false where det J is not positive
  /// (or NaN) at a quadrature point: the cell is folded.
  bool compute(const FlumeMesh &mesh, unsigned int index, double *K, double *scratch) const
  {
    switch (dpc_) // Q1 to Q4: the row length known to the compiler
      {
        case 4: return compute<4>(mesh, index, K, scratch);
        case 9: return compute<9>(mesh, index, K, scratch);
        case 16: return compute<16>(mesh, index, K, scratch);
        case 25: return compute<25>(mesh, index, K, scratch);
        default: throw std::logic_error("CellStiffness: element degree 1 to 4 only"); // checked above
      }
  }

private:
  unsigned int dpc_, nq_ = 0;
  std::vector<double> w_, grad_xi_, grad_eta_; // [q], [q * dpc + k]

  template <unsigned int dpc>
  bool compute(const FlumeMesh &mesh, unsigned int index, double *K, double *scratch) const
  {
    double *X = scratch, *Z = scratch + dpc, *Bx = scratch + 2 * dpc, *Bz = Bx + nq_ * dpc;
    mesh.cell_node_positions(index, X, Z);
    bool positive = true;
    for (unsigned int q = 0; q < nq_; ++q)
      {
        const double *gx = &grad_xi_[q * dpc], *ge = &grad_eta_[q * dpc];
        double j00 = 0, j01 = 0, j10 = 0, j11 = 0; // J[a][b] = d x_a / d xi_b
        for (unsigned int k = 0; k < dpc; ++k)
          {
            j00 += X[k] * gx[k];
            j01 += X[k] * ge[k];
            j10 += Z[k] * gx[k];
            j11 += Z[k] * ge[k];
          }
        const double det = j00 * j11 - j01 * j10;
        positive = positive && det > 0;
        const double r = std::sqrt(w_[q] * det) / det; // J^-T = [[j11, -j10], [-j01, j00]] / det
        double *bx = Bx + q * dpc, *bz = Bz + q * dpc;
        for (unsigned int k = 0; k < dpc; ++k)
          {
            bx[k] = (j11 * gx[k] - j10 * ge[k]) * r;
            bz[k] = (j00 * ge[k] - j01 * gx[k]) * r;
          }
      }
    // Row by row, the row summed in registers over the quadrature points.
    for (unsigned int i = 0; i < dpc; ++i)
      {
        double row[dpc] = {};
        for (unsigned int q = 0; q < nq_; ++q)
          {
            const double *__restrict bx = Bx + q * dpc, *__restrict bz = Bz + q * dpc;
            const double bxi = bx[i], bzi = bz[i];
            for (unsigned int j = 0; j < dpc; ++j) row[j] += bxi * bx[j] + bzi * bz[j];
          }
        std::copy(row, row + dpc, K + i * dpc);
      }
    return positive;
  }
};

/// The Neumann load f_i += int N_i g(z) ds over the side face x = x_col of a cell in the first
/// (wavemaker, reference xi = 0) or last (far wall, xi = 1) column, from the positions of its
/// nodes as CellStiffness: the face is the curve X(zeta) = sum_k X_k N_k(xi, zeta), ds = |X'| dzeta,
/// with Gauss points in zeta (what FEFaceValues on the mapped face computes).
class SideFaceLoad
{
public:
  SideFaceLoad(const FiniteElement<2> &fe, unsigned int n_q)
    : dpc_(checked_dofs_per_cell(fe))
  {
    const QGauss<1> quadrature(n_q);
    w_ = quadrature.get_weights();
    for (unsigned int side = 0; side < 2; ++side)
      {
        value_[side].resize(n_q * dpc_);
        grad_[side].resize(n_q * dpc_);
        for (unsigned int q = 0; q < n_q; ++q)
          for (unsigned int k = 0; k < dpc_; ++k)
            {
              const Point<2> unit(side, quadrature.point(q)[0]);
              value_[side][q * dpc_ + k] = fe.shape_value(k, unit);
              grad_[side][q * dpc_ + k] = fe.shape_grad(k, unit)[1];
            }
      }
  }
  /// side 0: the face xi = 0 (x = 0, the wavemaker), 1: xi = 1 (x = L, the far wall).
  void add(const FlumeMesh &mesh, unsigned int index, unsigned int side, const std::function<double(double)> &g,
           Vector<double> &f) const
  {
    const auto &dofs = mesh.cell_dofs(index);
    double X[max_dofs_per_cell], Z[max_dofs_per_cell];
    mesh.cell_node_positions(index, X, Z);
    for (unsigned int q = 0; q < w_.size(); ++q)
      {
        const double *N = &value_[side][q * dpc_], *dN = &grad_[side][q * dpc_];
        double zq = 0, dx = 0, dz = 0;
        for (unsigned int k = 0; k < dpc_; ++k)
          {
            zq += Z[k] * N[k];
            dx += X[k] * dN[k];
            dz += Z[k] * dN[k];
          }
        const double gq = g(zq) * std::sqrt(dx * dx + dz * dz) * w_[q];
        for (unsigned int k = 0; k < dpc_; ++k) f[dofs[k]] += N[k] * gq;
      }
  }

private:
  unsigned int dpc_;
  std::vector<double> w_, value_[2], grad_[2]; // [q], [side][q * dpc + k]
};

/// Centre x of a cell (for the message on a folded cell).
double cell_centre_x(const FlumeMesh &mesh, unsigned int index)
{
  double X[max_dofs_per_cell], Z[max_dofs_per_cell];
  mesh.cell_node_positions(index, X, Z);
  const std::size_t n = mesh.cell_dofs(index).size();
  return std::accumulate(X, X + n, 0.0) / n;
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
  // hyflume ends with quick_exit after an output failure (app/main.cc): MPI is finalised then too.
  std::at_quick_exit([] { mpi_session.reset(); });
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
  void assemble(const CellStiffness &kernel)
  {
    A = 0;
    const unsigned int dpc = kernel.dofs_per_cell();
    FullMatrix<double> local(dpc, dpc);
    std::vector<double> scratch(kernel.scratch_size());
    double bad_x = std::numeric_limits<double>::quiet_NaN();
    for (unsigned int index = 0; index < mesh.cells_x() * mesh.cells_z(); ++index)
      {
        if (!mesh.owns_cell(index)) continue;
        if (!kernel.compute(mesh, index, &local(0, 0), scratch.data())) bad_x = cell_centre_x(mesh, index);
        A.add(mesh.cell_dofs(index), local);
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
    if (worst > -1e300) throw_folded_cell(worst);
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
// (cholmod_factorize; Davis & Hager 1999, Chen, Davis, Hager & Rajamanickam 2008), always the
// simplicial LDL^T: with Debian's reference BLAS the supernodal LL^T, which CHOLMOD_AUTO would pick
// from 32 layers on (Q2), was slower at every depth measured: 13 times at 4 layers, 4.8 / 3.0 /
// 1.9 times at 16 / 32 / 64 layers (docs/performance.md, stop 26).
// CHOLMOD is handed the upper triangle of the matrix already permuted, P Ac P^T with the ordering P
// of a first analysis, and analyses that with the natural ordering: then cholmod_factorize uses
// the matrix as given, where with its own ordering it would permute and transpose it at every
// factorisation (cholmod_factorize.c; 6 % of an FNPT step). The solves permute b and x themselves.

struct LaplaceSolver::Cholmod
{
  cholmod_common common;
  cholmod_sparse *A = nullptr; // the upper triangle of P Ac P^T, compressed columns
  cholmod_factor *L = nullptr;
  cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;
  std::vector<std::size_t> source; // for each CSC position of A, the global index of its entry of Ac
  std::vector<int> perm;           // row i of P Ac P^T is row perm[i] of Ac
  std::size_t n = 0;

  /// The upper triangle of the pattern, its rows and columns permuted by pinv (identity if empty),
  /// in compressed columns with sorted rows; fills `source`.
  cholmod_sparse *upper_triangle(const SparsityPattern &pattern, const std::vector<int> &pinv)
  {
    const auto to = [&](std::size_t i) { return pinv.empty() ? i : static_cast<std::size_t>(pinv[i]); };
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> cols(n); // (row, global index in Ac)
    std::size_t kept = 0;
    for (std::size_t r = 0; r < n; ++r)
      for (auto it = pattern.begin(r); it != pattern.end(r); ++it)
        if (it->column() >= r)
          {
            // Each pair {r, c} once (the upper half of the symmetric CSR rows), at its position
            // in the upper triangle of the permuted matrix: column max, row min.
            const std::size_t i = to(r), j = to(it->column());
            cols[std::max(i, j)].push_back({std::min(i, j), it->global_index()});
            ++kept;
          }
    cholmod_sparse *M = cholmod_allocate_sparse(n, n, kept, /*sorted*/ 1, /*packed*/ 1, /*stype upper*/ 1,
                                                CHOLMOD_REAL, &common);
    if (!M) throw std::runtime_error("CHOLMOD: cannot allocate the matrix");
    auto *Mp = static_cast<int *>(M->p);
    auto *Mi = static_cast<int *>(M->i);
    source.resize(kept);
    std::size_t pos = 0;
    for (std::size_t c = 0; c < n; ++c)
      {
        Mp[c] = static_cast<int>(pos);
        std::sort(cols[c].begin(), cols[c].end());
        for (const auto &[row, global] : cols[c])
          {
            Mi[pos] = static_cast<int>(row);
            source[pos++] = global;
          }
      }
    Mp[n] = static_cast<int>(pos);
    return M;
  }

  explicit Cholmod(const SparsityPattern &pattern)
  {
    cholmod_start(&common);
    n = pattern.n_rows();
    common.supernodal = CHOLMOD_SIMPLICIAL;
    // The fill-reducing ordering (CHOLMOD's default choice, postordered) from the pattern.
    cholmod_sparse *A0 = upper_triangle(pattern, {});
    cholmod_factor *L0 = cholmod_analyze(A0, &common);
    cholmod_free_sparse(&A0, &common);
    if (!L0 || common.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD: symbolic analysis failed");
    const auto *P = static_cast<const int *>(L0->Perm);
    perm.assign(P, P + n);
    cholmod_free_factor(&L0, &common);
    std::vector<int> pinv(n);
    for (std::size_t i = 0; i < n; ++i) pinv[perm[i]] = static_cast<int>(i);
    // The permuted matrix, analysed as it stands (already postordered).
    A = upper_triangle(pattern, pinv);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = 0;
    L = cholmod_analyze(A, &common);
    if (!L || common.status < CHOLMOD_OK || L->ordering != CHOLMOD_NATURAL || L->is_super)
      throw std::runtime_error("CHOLMOD: symbolic analysis of the permuted matrix failed");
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
    const double *values = value_array(Ac);
    for (std::size_t pos = 0; pos < source.size(); ++pos) Ax[pos] = values[source[pos]];
    cholmod_factorize(A, L, &common);
    // The simplicial LDL^T reports CHOLMOD_NOT_POSDEF only on an exactly zero pivot, so D > 0 is
    // checked here (the first entry of each column of the factor is its D).
    bool positive = common.status == CHOLMOD_OK;
    const auto *Lp = static_cast<const int *>(L->p);
    const auto *Lx = static_cast<const double *>(L->x);
    for (std::size_t k = 0; positive && k < n; ++k) positive = Lx[Lp[k]] > 0;
    if (!positive)
      throw std::runtime_error(common.status == CHOLMOD_OK || common.status == CHOLMOD_NOT_POSDEF
                                 ? "CHOLMOD: the Laplace matrix is not positive definite (folded mesh?)"
                                 : "CHOLMOD: numeric factorisation failed (status " + std::to_string(common.status) + ")");
  }
  void solve(Vector<double> &x)
  {
    // (P Ac P^T) (P x) = P b.
    auto *b = static_cast<double *>(B->x);
    for (std::size_t i = 0; i < n; ++i) b[i] = x[perm[i]];
    if (!cholmod_solve2(CHOLMOD_A, L, B, nullptr, &X, nullptr, &Y, &E, &common))
      throw std::runtime_error("CHOLMOD: solve failed");
    const auto *xs = static_cast<const double *>(X->x);
    for (std::size_t i = 0; i < n; ++i) x[perm[i]] = xs[i];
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

// ---------------------------------------------------------------------------------------------
// The stiffness assembly. Replicated mesh: the cells in four colours by the parities of their
// column and layer (cells of one colour share no dof, for Q_p of any degree), each colour on all
// threads (deal.II parallel::apply_to_subranges), and every cell's entries added straight into
// A's value array at slots found once, so no two threads add to the same entry and no
// column is searched. Distributed mesh: the kernel only (Distributed::assemble).

struct LaplaceSolver::Assembly
{
  CellStiffness kernel;
  SideFaceLoad side_load;
  std::vector<std::vector<unsigned int>> colours; // cell-table indices
  std::vector<unsigned int> slots;               // [(cell dpc + i) dpc + j]: A's value index of (dof_i, dof_j)
  std::vector<std::size_t> unmasked;             // A's value indices off the Dirichlet rows and columns

  Assembly(CellStiffness k, SideFaceLoad l) : kernel(std::move(k)), side_load(std::move(l)) {}

  Assembly(const FlumeMesh &mesh, const SparsityPattern &pattern, CellStiffness k, SideFaceLoad l)
    : kernel(std::move(k)), side_load(std::move(l))
  {
    const unsigned int dpc = kernel.dofs_per_cell(), nx = mesh.cells_x(), nz = mesh.cells_z();
    colours.resize(4);
    slots.resize(std::size_t(nx) * nz * dpc * dpc);
    for (unsigned int j = 0; j < nz; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int index = mesh.cell_index(i, j);
          colours[2 * (j % 2) + i % 2].push_back(index);
          const auto &dofs = mesh.cell_dofs(index);
          for (unsigned int a = 0; a < dpc; ++a)
            for (unsigned int b = 0; b < dpc; ++b)
              {
                const auto slot = pattern(dofs[a], dofs[b]);
                if (slot == SparsityPattern::invalid_entry || slot > std::numeric_limits<unsigned int>::max())
                  throw std::logic_error("LaplaceSolver: a cell's entry outside the sparsity pattern");
                slots[(std::size_t(index) * dpc + a) * dpc + b] = static_cast<unsigned int>(slot);
              }
        }
    std::vector<bool> surface(pattern.n_rows(), false);
    for (auto d : mesh.surface_dofs()) surface[d] = true;
    for (types::global_dof_index r = 0; r < pattern.n_rows(); ++r)
      for (auto it = pattern.begin(r); it != pattern.end(r); ++it)
        if (!surface[r] && !surface[it->column()]) unmasked.push_back(it->global_index());
  }

  /// A += every cell's stiffness matrix (A: the value array of the matrix on `pattern`); throws
  /// on a folded cell.
  void assemble(const FlumeMesh &mesh, double *A) const
  {
    const unsigned int dpc = kernel.dofs_per_cell();
    std::atomic<bool> folded{false};
    std::atomic<double> folded_x{0.0};
    for (const auto &colour : colours)
      parallel::apply_to_subranges(
        0u, static_cast<unsigned int>(colour.size()),
        [&](unsigned int begin, unsigned int end) {
          std::vector<double> K(dpc * dpc), scratch(kernel.scratch_size());
          for (unsigned int c = begin; c < end; ++c)
            {
              const unsigned int index = colour[c];
              if (!kernel.compute(mesh, index, K.data(), scratch.data()))
                {
                  folded_x = cell_centre_x(mesh, index);
                  folded = true;
                }
              const unsigned int *slot = &slots[std::size_t(index) * dpc * dpc];
              for (unsigned int e = 0; e < dpc * dpc; ++e) A[slot[e]] += K[e];
            }
        },
        64);
    if (folded) throw_folded_cell(folded_x.load());
  }
};

LaplaceSolver::~LaplaceSolver() = default;

LaplaceSolver::LaplaceSolver(const FlumeMesh &mesh, unsigned int quadrature_points, unsigned int refactorization_interval,
                             LinearSolverType solver)
  : mesh_(mesh), refactorization_interval_(std::max(1u, refactorization_interval))
{
  if (mesh.distributed())
    {
      if (solver != LinearSolverType::mumps && solver != LinearSolverType::amg)
        throw std::invalid_argument("a distributed mesh needs FNPT/Mesh/Linear solver = mumps or amg");
      distributed_ = std::make_unique<Distributed>(mesh, solver, refactorization_interval_);
      assembly_ = std::make_unique<Assembly>(CellStiffness(mesh.fe(), quadrature_points),
                                             SideFaceLoad(mesh.fe(), quadrature_points));
      return;
    }
  DynamicSparsityPattern dsp(mesh.dof_handler().n_dofs());
  DoFTools::make_sparsity_pattern(mesh.dof_handler(), dsp);
  sparsity_.copy_from(dsp);
  A_.reinit(sparsity_);
  Ac_.reinit(sparsity_);
  if (solver == LinearSolverType::mumps || solver == LinearSolverType::amg)
    {
      ensure_parallel_environment();
      petsc_ = std::make_unique<Petsc>(sparsity_, solver, refactorization_interval_);
    }
  else if (mpi_size() > 1)
    throw std::invalid_argument("CHOLMOD and UMFPACK are serial: with mpirun choose FNPT/Mesh/Linear solver = mumps or amg");
  else if (solver == LinearSolverType::cholmod)
    cholmod_ = std::make_unique<Cholmod>(sparsity_);
  assembly_ = std::make_unique<Assembly>(mesh, sparsity_, CellStiffness(mesh.fe(), quadrature_points),
                                         SideFaceLoad(mesh.fe(), quadrature_points));
  // Ac's Dirichlet rows and columns: the identity, set once (the assembly copies the rest).
  for (auto d : mesh.surface_dofs()) Ac_.set(d, d, 1.0);
}

void LaplaceSolver::assemble_and_factorize()
{
  auto t0 = std::chrono::steady_clock::now();
  if (distributed_)
    {
      distributed_->assemble(assembly_->kernel);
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
  assembly_->assemble(mesh_, value_array(A_));
  // Ac: A outside the Dirichlet (surface) rows and columns, which hold the identity.
  const double *a = value_array(A_);
  double *ac = value_array(Ac_);
  for (const auto k : assembly_->unmasked) ac[k] = a[k];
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
  // The wavemaker is the face xi = 0 of the first column's cells, the far wall the face xi = 1
  // of the last column's (boundary ids 0 and 1 of the colorized mesh, flume_mesh.h).
  const unsigned int last = mesh_.cells_x() - 1;
  for (unsigned int j = 0; j < mesh_.cells_z(); ++j)
    {
      if (wavemaker && mesh_.owns_cell(mesh_.cell_index(0, j)))
        assembly_->side_load.add(mesh_, mesh_.cell_index(0, j), 0, wavemaker, f);
      if (far_wall && mesh_.owns_cell(mesh_.cell_index(last, j)))
        assembly_->side_load.add(mesh_, mesh_.cell_index(last, j), 1, far_wall, f);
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
  if (distributed_) return distributed_->dirichlet_energy(phi);
  // phi . (A phi) summed in order: deal.II's SparseMatrix::matrix_norm_square sums the rows'
  // parts in the order the threads finish them, so on two threads the energy (probes.csv) came
  // out different in the last bits from run to run, and a resumed run did not repeat it bit for
  // bit (ctest FnptCheckpoint.ARestoredTankContinuesBitForBit on two threads). vmult computes each
  // row on its own, whatever the threads.
  Vector<double> Aphi(phi.size());
  A_.vmult(Aphi, phi);
  double e = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) e += phi[i] * Aphi[i];
  return e;
}

} // namespace hyflume::fnpt
