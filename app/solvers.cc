// The solvers the program knows. A new solver adds one row here, its declarations and reader
// (a *_case.cc file), a runner, and a branch in run_case() (run_case.cc).
#include "app/parameters_internal.h"

#include <sstream>

namespace hyflume::app {

namespace internal {

namespace {
std::any read_sph(dealii::ParameterHandler &prm, const std::string &file, RunSettings &s)
{
  return read_sph_config(prm, file, s);
}

std::string sph_derived(const std::any &config)
{
  const auto &c = std::any_cast<const sph::SphConfig &>(config);
  std::ostringstream os;
  os << "sound speed c0 = " << c.sound_speed << " m/s, smoothing length h = " << c.smoothing_length()
     << " m, kernel support = " << c.support_radius() << " m, wall layers = " << c.layers()
     << ", CFL = " << c.effective_cfl();
  return os.str();
}
std::any read_fnpt(dealii::ParameterHandler &prm, const std::string &file, RunSettings &s)
{
  return read_fnpt_config(prm, file, s);
}

std::string fnpt_derived(const std::any &config)
{
  const auto &c = std::any_cast<const fnpt::FnptConfig &>(config);
  const unsigned p = c.fe_degree;
  const std::size_t dofs = std::size_t(c.cells_x * p + 1) * (c.cells_z * p + 1);
  const double dx_node = c.length / (c.cells_x * p);
  std::ostringstream os;
  os << c.cells_x << " x " << c.cells_z << " Q" << p << " cells, " << dofs << " dofs, " << c.cells_x * p + 1
     << " surface nodes " << dx_node << " m apart; dt = " << c.time_step << " s (reference period "
     << c.reference_period << " s: " << c.reference_period / c.time_step << " steps, ";
  os << (c.integrator == fnpt::TimeIntegrator::abm4 ? "ABM4 bound " : "RK4 bound ")
     << fnpt::stability_bound(dx_node, c.gravity, c.integrator) << " s)";
  if (c.reference_wave_speed > 0 && c.reference_period > 0)
    os << ", " << c.reference_wave_speed * c.reference_period / dx_node << " surface nodes per wavelength";
  static const char *solver_names[] = {"CHOLMOD", "UMFPACK", "MUMPS (PETSc)", "CG + BoomerAMG (PETSc)"};
  os << "; Laplace solver " << solver_names[static_cast<int>(c.linear_solver)];
  if (c.refactorization_interval > 1) os << ", refactorised every " << c.refactorization_interval << " stages";
  if (c.distributed_mesh) os << " on a distributed mesh (parallel::distributed::Triangulation)";
  for (const auto &zone : c.relaxation) os << "; " << zone.description;
  return os.str();
}
} // namespace

const std::vector<SolverHooks> &solver_hooks()
{
  static const std::vector<SolverHooks> hooks = {
    {"sph", "standalone delta-SPH", declare_sph_parameters, read_sph, sph_derived},
    {"fnpt", "FNPT potential-flow wave tank (deal.II FEM)", declare_fnpt_parameters, read_fnpt, fnpt_derived},
  };
  return hooks;
}

const SolverHooks *find_solver(const std::string &name)
{
  for (const auto &h : solver_hooks())
    if (name == h.name) return &h;
  return nullptr;
}

} // namespace internal

} // namespace hyflume::app
