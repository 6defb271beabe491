// The MPI environment of the FNPT solver (fnpt/laplace_solver.cc holds the implementation, so
// that this header stays free of MPI and deal.II). The PETSc linear solvers (MUMPS, BoomerAMG)
// distribute the rows of the Laplace matrix over the ranks of `mpirun -np N hyflume run ...`; with
// FnptConfig::distributed_mesh the mesh and the assembly are distributed too (FlumeMesh). The free
// surface is replicated, and only rank 0 writes output.
#pragma once

namespace hyflume::fnpt {

/// Starts MPI and PETSc once for the process (idempotent; finalised at exit).
void ensure_parallel_environment();

/// Rank and size in MPI_COMM_WORLD (0 and 1 before ensure_parallel_environment()).
int mpi_rank();
int mpi_size();
/// The largest of `value` over the ranks (the value itself on one rank). Collective: every rank
/// calls it at the same point, e.g. to stop every rank after the same step when a signal reached
/// some of them first.
int max_over_ranks(int value);

/// Threads of deal.II's task-parallel work (the stiffness assembly, vector operations);
/// 0: leave the default (all cores, or DEAL_II_NUM_THREADS).
void set_thread_limit(unsigned int threads);
unsigned int thread_count();

} // namespace hyflume::fnpt
