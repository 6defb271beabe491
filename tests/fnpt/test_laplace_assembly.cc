// The Laplace solver's assembly from the nodal positions (fnpt/laplace_solver.cc: CellStiffness,
// SideFaceLoad) against deal.II's FEValues and FEFaceValues on the mesh's mapping (a
// MappingQCache of the FE_Q(p) displacement), an independent computation of the same integrals:
// the stiffness matrix and the Neumann loads of the wavemaker and the far wall, for Q1 to Q4, on
// a curved free surface over a sloping bed and with a moving paddle's compressed columns. Also the
// CHOLMOD solve (pre-permuted, natural ordering) against UMFPACK, the folded-cell error, and the
// mesh's mapping (which the field output uses) on one thread.
#include "fnpt/flume_mesh.h"
#include "fnpt/laplace_solver.h"

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace hyflume::fnpt;
using namespace dealii;

namespace {
FnptConfig flume(unsigned int degree, unsigned int cells_x = 12, unsigned int cells_z = 3)
{
  FnptConfig c;
  c.length = 6;
  c.depth = 1;
  c.bathymetry = {{0.0, 1.0}, {2.0, 1.0}, {5.0, 0.6}}; // a 1:7.5 slope
  c.fe_degree = degree;
  c.cells_x = cells_x;
  c.cells_z = cells_z;
  return c;
}

/// A steep, uneven surface: eta up to 0.15 m, slopes up to about 0.3.
std::vector<double> wavy_surface(const FlumeMesh &mesh)
{
  std::vector<double> eta;
  for (double x : mesh.surface().x()) eta.push_back(0.1 * std::sin(1.3 * x) + 0.05 * std::cos(3.1 * x + 0.4));
  return eta;
}

/// K_ij = int grad N_i . grad N_j by FEValues on the mapping (the assembly before stop 26).
SparseMatrix<double> fevalues_stiffness(const FlumeMesh &mesh, const SparsityPattern &pattern, unsigned int n_q)
{
  SparseMatrix<double> K(pattern);
  FEValues<2> fev(mesh.mapping(), mesh.fe(), QGauss<2>(n_q), update_gradients | update_JxW_values);
  const unsigned int dpc = mesh.fe().n_dofs_per_cell();
  FullMatrix<double> local(dpc, dpc);
  std::vector<types::global_dof_index> dofs(dpc);
  for (const auto &cell : mesh.dof_handler().active_cell_iterators())
    {
      fev.reinit(cell);
      local = 0;
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q)
        for (unsigned int i = 0; i < dpc; ++i)
          for (unsigned int j = 0; j < dpc; ++j) local(i, j) += fev.shape_grad(i, q) * fev.shape_grad(j, q) * fev.JxW(q);
      cell->get_dof_indices(dofs);
      K.add(dofs, local);
    }
  return K;
}

/// f_i = int N_i g ds over boundary `id` by FEFaceValues on the mapping.
Vector<double> fefacevalues_load(const FlumeMesh &mesh, unsigned int id, const std::function<double(double)> &g,
                                 unsigned int n_q)
{
  Vector<double> f(mesh.dof_handler().n_dofs());
  FEFaceValues<2> fv(mesh.mapping(), mesh.fe(), QGauss<1>(n_q), update_values | update_quadrature_points | update_JxW_values);
  std::vector<types::global_dof_index> dofs(mesh.fe().n_dofs_per_cell());
  for (const auto &cell : mesh.dof_handler().active_cell_iterators())
    for (const unsigned int face : cell->face_indices())
      if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == id)
        {
          fv.reinit(cell, face);
          cell->get_dof_indices(dofs);
          for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
            for (unsigned int i = 0; i < dofs.size(); ++i)
              f[dofs[i]] += fv.shape_value(i, q) * g(fv.quadrature_point(q)[1]) * fv.JxW(q);
        }
  return f;
}

double largest_difference(const SparseMatrix<double> &a, const SparseMatrix<double> &b, double &largest)
{
  double diff = 0;
  largest = 0;
  for (types::global_dof_index r = 0; r < a.m(); ++r)
    for (auto it = a.begin(r); it != a.end(r); ++it)
      {
        diff = std::max(diff, std::abs(it->value() - b(r, it->column())));
        largest = std::max(largest, std::abs(it->value()));
      }
  return diff;
}

void check_geometry(FlumeMesh &mesh, unsigned int n_q, const char *what)
{
  LaplaceSolver solver(mesh, n_q);
  solver.assemble_and_factorize();
  SparsityPattern pattern;
  pattern.copy_from(solver.matrix().get_sparsity_pattern());
  const SparseMatrix<double> reference = fevalues_stiffness(mesh, pattern, n_q);
  double largest = 0;
  const double diff = largest_difference(solver.matrix(), reference, largest);
  // Both computations round the nodal coordinates, |x| up to L, against cells dx wide: the
  // Jacobians carry relative errors of about eps L / dx, and so do the entries.
  const double round_off = std::numeric_limits<double>::epsilon() * mesh.length() / (mesh.length() / mesh.cells_x());
  EXPECT_LT(diff, 32 * round_off * largest) << what << ": stiffness differs from FEValues by " << diff
                                            << " (largest entry " << largest << ", eps L/dx = " << round_off << ")";
  // Symmetric to the last bit (Cholesky and CG need it).
  for (types::global_dof_index r = 0; r < solver.matrix().m(); ++r)
    for (auto it = solver.matrix().begin(r); it != solver.matrix().end(r); ++it)
      ASSERT_EQ(it->value(), solver.matrix()(it->column(), r)) << what << ": not symmetric at " << r;

  const auto paddle = [](double z) { return 0.3 + 0.2 * z; };
  const auto wall = [](double z) { return std::cos(2.0 * z); };
  Vector<double> f;
  solver.neumann_load(paddle, wall, f);
  Vector<double> ref = fefacevalues_load(mesh, boundary::wavemaker, paddle, n_q);
  ref += fefacevalues_load(mesh, boundary::far_wall, wall, n_q);
  ASSERT_GT(ref.linfty_norm(), 0.01);
  Vector<double> d = f;
  d -= ref;
  EXPECT_LT(d.linfty_norm(), 1e-13 * ref.linfty_norm()) << what << ": Neumann load differs from FEFaceValues";
}
} // namespace

TEST(FnptAssembly, StiffnessAndLoadsMatchFEValuesOnCurvedCellsForQ1ToQ4)
{
  for (unsigned int p = 1; p <= 4; ++p)
    {
      const FnptConfig c = flume(p);
      FlumeMesh mesh(c);
      mesh.move(wavy_surface(mesh));
      for (unsigned int extra : {0u, 1u, 2u})
        check_geometry(mesh, p + 1 + extra, ("Q" + std::to_string(p) + ", extra " + std::to_string(extra)).c_str());
    }
}

TEST(FnptAssembly, StiffnessAndLoadsMatchFEValuesWithAMovedPaddle)
{
  const FnptConfig c = flume(2);
  FlumeMesh mesh(c);
  mesh.set_paddle(0.25, 3.0); // the columns within 3 m compressed toward the far wall, over the slope
  mesh.move(wavy_surface(mesh));
  check_geometry(mesh, 4, "moved paddle");
}

TEST(FnptAssembly, ThreadsGiveTheSameMatrixBitForBit)
{
  // 1200 cells, 300 per colour: several chunks of 64 cells per colour run at once on two threads
  // (a 75 m flume, so that the cells stay about square).
  FnptConfig c = flume(2, 300, 4);
  c.length = 75;
  FlumeMesh mesh(c);
  mesh.move(wavy_surface(mesh));
  MultithreadInfo::set_thread_limit(1);
  LaplaceSolver one(mesh, 4);
  one.assemble_and_factorize();
  MultithreadInfo::set_thread_limit(2);
  if (MultithreadInfo::n_threads() < 2)
    {
      MultithreadInfo::set_thread_limit();
      GTEST_SKIP() << "one thread only (DEAL_II_NUM_THREADS=1 or one core): nothing to compare";
    }
  LaplaceSolver two(mesh, 4);
  two.assemble_and_factorize();
  MultithreadInfo::set_thread_limit();
  for (types::global_dof_index r = 0; r < one.matrix().m(); ++r)
    for (auto it = one.matrix().begin(r); it != one.matrix().end(r); ++it)
      ASSERT_EQ(it->value(), two.matrix()(r, it->column())) << "row " << r;
  check_geometry(mesh, 4, "300 x 4 cells");
}

/// phi from both solvers of the same problem, and the checks that make it the Laplace solution:
/// phi = the surface values on the surface, (A phi - f) = 0 on the other rows.
void check_solvers(const FlumeMesh &mesh, const char *what)
{
  LaplaceSolver cholmod(mesh, mesh.degree() + 2, 1, LinearSolverType::cholmod),
    umfpack(mesh, mesh.degree() + 2, 1, LinearSolverType::umfpack);
  cholmod.assemble_and_factorize();
  umfpack.assemble_and_factorize();
  std::vector<double> surface;
  for (double x : mesh.surface().x()) surface.push_back(std::sin(x));
  Vector<double> f;
  cholmod.neumann_load([](double z) { return 1 + z; }, {}, f);
  Vector<double> a, b;
  cholmod.solve(surface, f, a);
  umfpack.solve(surface, f, b);
  Vector<double> d = a;
  d -= b;
  EXPECT_LT(d.linfty_norm(), 1e-11 * a.linfty_norm()) << what;
  EXPECT_GT(a.linfty_norm(), 0.5) << what;
  const auto &surf = mesh.surface_dofs();
  std::vector<bool> on_surface(a.size(), false);
  for (std::size_t k = 0; k < surf.size(); ++k)
    {
      on_surface[surf[k]] = true;
      EXPECT_EQ(a[surf[k]], surface[k]) << what << ": surface node " << k;
    }
  Vector<double> residual(a.size());
  cholmod.matrix().vmult(residual, a);
  residual -= f;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!on_surface[i]) worst = std::max(worst, std::abs(residual[i]));
  EXPECT_LT(worst, 1e-11 * f.linfty_norm()) << what << ": A phi - f off the surface";
}

TEST(FnptAssembly, CholmodSolvesAsUmfpack)
{
  // A shallow strip, and 32 layers (where CHOLMOD_AUTO would have chosen a supernodal factor).
  for (const auto &[nx, nz] : {std::pair{12u, 3u}, std::pair{48u, 32u}})
    {
      const FnptConfig c = flume(2, nx, nz);
      FlumeMesh mesh(c);
      mesh.move(wavy_surface(mesh));
      check_solvers(mesh, ("Q2, " + std::to_string(nx) + " x " + std::to_string(nz)).c_str());
    }
}

TEST(FnptAssembly, AFoldedCellIsReportedWithItsPlace)
{
  const FnptConfig c = flume(2);
  FlumeMesh mesh(c);
  std::vector<double> eta(mesh.surface().x().size(), 0.0);
  const std::size_t k = eta.size() / 2; // a surface node driven below the bed
  eta[k] = -1.5;
  mesh.move(eta);
  LaplaceSolver solver(mesh, 4);
  try
    {
      solver.assemble_and_factorize();
      FAIL() << "no error on a folded cell";
    }
  catch (const std::runtime_error &e)
    {
      const std::string what = e.what(), prefix = "inverted or degenerate cell at x = ";
      ASSERT_NE(what.find(prefix), std::string::npos) << what;
      // The node driven below the bed is at x = 3 m; the folded cells are on either side of it.
      EXPECT_NEAR(std::stod(what.substr(what.find(prefix) + prefix.size())), 3.0, 0.5) << what;
    }
}

// deal.II 9.4's FEValues on one thread took a MappingQCache of degree 1 for the reference mesh's
// own Q1 mapping and reused the previous cell's Jacobians on cells that are translations of it in
// the reference mesh (deal.II pull request 14822, fixed in 9.5): until stop 26 a Q1 flume on one
// thread was assembled with the first cell's Jacobian in every run of such cells (its field
// snapshots, evaluated by FEValues on the same mapping, most likely had wrong velocities too). The
// mapping now has degree 2 at least.
TEST(FnptAssembly, TheMappingOfAQ1MeshIsExactOnOneThread)
{
  MultithreadInfo::set_thread_limit(1);
  const FnptConfig c = flume(1);
  FlumeMesh mesh(c);
  mesh.move(wavy_surface(mesh));
  FEValues<2> fev(mesh.mapping(), mesh.fe(), QGauss<2>(2), update_JxW_values);
  double worst = 0;
  for (unsigned int index = 0; index < mesh.cells_x() * mesh.cells_z(); ++index)
    {
      fev.reinit(mesh.cell(index));
      double area = 0;
      for (unsigned int q = 0; q < fev.n_quadrature_points; ++q) area += fev.JxW(q);
      // The bilinear cell's area (shoelace over its corners; FE_Q(1) numbers them
      // lexicographically: (0,0), (1,0), (0,1), (1,1)).
      const auto &dofs = mesh.cell_dofs(index);
      const unsigned int ring[4] = {0, 1, 3, 2};
      double shoelace = 0;
      for (unsigned int k = 0; k < 4; ++k)
        {
          const auto a = dofs[ring[k]], b = dofs[ring[(k + 1) % 4]];
          shoelace += mesh.dof_x(a) * mesh.dof_z()[b] - mesh.dof_x(b) * mesh.dof_z()[a];
        }
      worst = std::max(worst, std::abs(area - 0.5 * shoelace) / (0.5 * shoelace));
    }
  MultithreadInfo::set_thread_limit();
  EXPECT_LT(worst, 1e-12) << "FEValues on the mapping misreads the cell areas by up to " << worst;
}
