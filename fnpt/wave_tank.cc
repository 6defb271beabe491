#include "fnpt/wave_tank_impl.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/lapack_full_matrix.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace hyflume::fnpt {

using namespace dealii;

namespace {
std::string fmt(double v)
{
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}
} // namespace

NumericalWaveTank::Impl::Impl(const FnptConfig &c, std::shared_ptr<const waves::PaddleMotion> paddle)
  : cfg(c)
  , mesh(c)
  , laplace(mesh, c.fe_degree + 1 + c.quadrature_extra, c.refactorization_interval, c.linear_solver)
  , wavemaker(c.wavemaker, std::move(paddle), c.depth_at(0.0))
  , damping(c.damping)
  , dt(c.time_step)
{
  if (cfg.wavemaker.type != WavemakerType::none && !wavemaker.active())
    throw std::invalid_argument("a wavemaker is configured but no paddle motion was given");
  if (!(dt > 0)) throw std::invalid_argument("the time step must be positive");
  if (cfg.wavemaker.geometry == PaddleGeometry::moving)
    {
      if (cfg.wavemaker.type != WavemakerType::piston)
        throw std::invalid_argument("the moving-paddle geometry is implemented for a piston only");
      cfg.wavemaker.mapping_length = cfg.wavemaker.effective_mapping_length(cfg.depth_at(0.0));
      moving_paddle = true;
    }
  const auto &x = mesh.surface().x();
  const std::size_t n = x.size();
  nu.resize(n);
  for (std::size_t j = 0; j < n; ++j) nu[j] = damping.coefficient(x[j]);
  for (const RelaxationZoneConfig &z : cfg.relaxation)
    {
      if (!(z.length > 0) || z.start < 0 || z.start + z.length > cfg.length * (1 + 1e-12))
        throw std::invalid_argument("relaxation zone [" + fmt(z.start) + ", " + fmt(z.start + z.length) +
                                    "] m is not inside the flume [0, " + fmt(cfg.length) + "] m");
      RelaxationNodes r;
      for (std::size_t j = 0; j < n; ++j)
        {
          // s: 0 at the inner edge, 1 at the end the zone leans on.
          const double s = z.at_far_end ? (x[j] - z.start) / z.length : (z.start + z.length - x[j]) / z.length;
          if (s <= 0 || s > 1 + 1e-12) continue;
          r.node.push_back(j);
          r.weight.push_back(std::expm1(std::pow(std::min(s, 1.0), 3.5)) / std::expm1(1.0));
        }
      relaxation.push_back(std::move(r));
    }
  eta.assign(n, 0.0);
  phis.assign(n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    {
      if (cfg.initial_elevation) eta[j] = cfg.initial_elevation(x[j]);
      if (cfg.initial_potential) phis[j] = cfg.initial_potential(x[j]);
      if (cfg.tank_motion.enabled) phis[j] -= cfg.tank_motion.velocity0 * x[j];
    }
}

void NumericalWaveTank::Impl::finish_step(double t_new)
{
  t = t_new;
  ++steps;
  relax(t);
  evaluated = false;
  phi_t_current = false;
  if (cfg.filter_interval > 0 && steps % cfg.filter_interval == 0)
    {
      mesh.surface().smooth_lhc(eta, true);
      mesh.surface().smooth_lhc(phis, false);
    }
}

void NumericalWaveTank::Impl::relax(double time)
{
  const auto &x = mesh.surface().x();
  for (std::size_t z = 0; z < relaxation.size(); ++z)
    {
      const auto &target = cfg.relaxation[z].target;
      const RelaxationNodes &r = relaxation[z];
      for (std::size_t i = 0; i < r.node.size(); ++i)
        {
          const std::size_t j = r.node[i];
          double eta_target = 0, phis_target = 0;
          if (target) target(x[j], time, eta_target, phis_target);
          const double w = r.weight[i];
          eta[j] += w * (eta_target - eta[j]);
          phis[j] += w * (phis_target - phis[j]);
        }
    }
}

void NumericalWaveTank::Impl::fail(const std::string &what, double x) const
{
  throw NumericalFailure(what + " at t = " + fmt(t) + " s (step " + std::to_string(steps) + "), x = " + fmt(x) + " m",
                         t, steps, x);
}

double NumericalWaveTank::Impl::tank_acceleration_at(double time) const
{
  return cfg.tank_motion.enabled && cfg.tank_motion.acceleration ? cfg.tank_motion.acceleration(time) : 0.0;
}

void NumericalWaveTank::Impl::evaluate(double time, const std::vector<double> &eta_s,
                                       const std::vector<double> &phis_s)
{
  const auto t0 = std::chrono::steady_clock::now();
  // Moving paddle: put the columns where the paddle is at `time` (rebuilds Mx, Cx on them).
  if (moving_paddle)
    {
      try
        {
          mesh.set_paddle(wavemaker.position(time), cfg.wavemaker.mapping_length);
        }
      catch (const std::runtime_error &e)
        {
          fail(e.what(), 0.0);
        }
    }
  const auto &surf = mesh.surface();
  const auto &x = surf.x();
  const auto &h = mesh.column_depth();
  const std::size_t n = x.size();
  const double g = cfg.gravity, h0 = mesh.reference_depth();
  for (std::size_t j = 0; j < n; ++j)
    {
      if (!std::isfinite(eta_s[j]) || !std::isfinite(phis_s[j])) fail("non-finite free surface", x[j]);
      if ((eta_s[j] + h[j]) / h0 < cfg.monitor.min_depth_ratio)
        fail("water column nearly dry (depth " + fmt(eta_s[j] + h[j]) + " m, below " +
               fmt(cfg.monitor.min_depth_ratio) + " h0)",
             x[j]);
    }
  mesh.move(eta_s);
  try
    {
      laplace.assemble_and_factorize();
    }
  catch (const std::runtime_error &e)
    {
      fail(std::string("Laplace problem: ") + e.what(), 0.5 * mesh.length());
    }
  catch (const ExceptionBase &e)
    {
      fail(std::string("UMFPACK factorisation failed: ") + e.what(), 0.5 * mesh.length());
    }
  std::function<double(double)> paddle;
  if (wavemaker.active()) paddle = [this, time](double z) { return wavemaker.normal_velocity(z, time); };
  laplace.neumann_load(paddle, {}, f);
  laplace.solve(phis_s, f, phi);
  laplace.surface_flux(phi, f, r);

  // Consistent-flux kinematic condition Mx eta_t = r_Gamma and the 1D derivatives.
  eta_t = r;
  surf.solve_mass(eta_t);
  eta_x = surf.derivative(eta_s);
  phis_x = surf.derivative(phis_s);
  u.resize(n);
  w.resize(n);
  rate_eta.resize(n);
  rate_phis.resize(n);
  eval_time = time;
  tank_acceleration = tank_acceleration_at(time);
  for (std::size_t j = 0; j < n; ++j)
    {
      const double ex = eta_x[j], px = phis_x[j], s = 1 + ex * ex;
      w[j] = (eta_t[j] + ex * px) / s;
      u[j] = px - ex * w[j];
      rate_eta[j] = eta_t[j] - nu[j] * eta_s[j];
      rate_phis[j] = -g * eta_s[j] - nu[j] * phis_s[j] - tank_acceleration * x[j];
    }
  if (moving_paddle)
    {
      // ALE rates of the nodal values on columns moving with x_j' = U (1 - x_j,ref/L_m)_+
      // (design notes §1.2): d eta_j/dt = eta_t + x_j' eta_x, d phi~_j/dt = phi~_t + x_j' phi~_x,
      // with eta_t, phi~_t the rates at a fixed x (semi-Eulerian conditions above).
      const double U = wavemaker.velocity(time), Lm = cfg.wavemaker.mapping_length;
      const auto &xr = mesh.reference_x();
      for (std::size_t j = 0; j < n && xr[j] < Lm; ++j)
        {
          const double xdot = U * (1.0 - xr[j] / Lm);
          rate_eta[j] += xdot * eta_x[j];
          rate_phis[j] += xdot * phis_x[j];
        }
    }
  // Nonlinear part of the dynamic condition, N = -phi~_x^2/2 + w^2 (1 + eta_x^2)/2.
  if (cfg.galerkin_dynamic_condition)
    {
      // Galerkin: Mx phi~_t = int N_i N dx with the interpolants and their exact derivatives at
      // 2p + 1 Gauss points per element (over-integration against aliasing; Engsig-Karup,
      // Eskilsson & Bigoni 2016), consistent with the weak kinematic condition.
      surf.at_quadrature(eta_s, q_eta, q_eta_x);
      surf.at_quadrature(phis_s, q_phis, q_phis_x);
      surf.at_quadrature(eta_t, q_eta_t, q_dummy);
      q_f.resize(q_eta.size());
      for (std::size_t q = 0; q < q_f.size(); ++q)
        {
          const double ex = q_eta_x[q], px = q_phis_x[q], s = 1 + ex * ex;
          const double wq = (q_eta_t[q] + ex * px) / s;
          q_f[q] = -0.5 * px * px + 0.5 * wq * wq * s;
        }
      surf.quadrature_load(q_f, load);
      surf.solve_mass(load);
      for (std::size_t j = 0; j < n; ++j) rate_phis[j] += load[j];
    }
  else
    for (std::size_t j = 0; j < n; ++j)
      rate_phis[j] += -0.5 * phis_x[j] * phis_x[j] + 0.5 * w[j] * w[j] * (1 + eta_x[j] * eta_x[j]);
  for (std::size_t j = 0; j < n; ++j)
    if (!std::isfinite(rate_eta[j]) || !std::isfinite(rate_phis[j])) fail("non-finite free-surface rates", x[j]);
  phi_t_current = false;
  seconds_rhs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void NumericalWaveTank::Impl::ensure_evaluated()
{
  if (evaluated) return;
  evaluate(t, eta, phis);
  evaluated = true;
}

void NumericalWaveTank::Impl::ensure_phi_t()
{
  ensure_evaluated();
  if (phi_t_current) return;
  // Acceleration potential (design notes §1.9): Bernoulli on the surface, the paddle's
  // acceleration on the wavemaker, the same factorisation.
  const auto &x = mesh.surface().x();
  std::vector<double> dirichlet(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    dirichlet[j] = -cfg.gravity * eta[j] - 0.5 * (u[j] * u[j] + w[j] * w[j]) - nu[j] * phis[j] -
                   tank_acceleration * x[j];
  std::function<double(double)> paddle;
  const double time = t;
  if (wavemaker.active()) paddle = [this, time](double z) { return wavemaker.normal_acceleration(z, time); };
  laplace.neumann_load(paddle, {}, f_t);
  laplace.solve(dirichlet, f_t, phi_t);
  phi_t_current = true;
}

void NumericalWaveTank::Impl::sample(const std::vector<double> &eta_s, const std::vector<double> &eta_t_s,
                                     const Vector<double> &phi_s, const Vector<double> &phi_t_s, double a_tank,
                                     const double *x, const double *z, std::size_t n, PointSample *out) const
{
  // Per point: phi, phi_t and their gradients, evaluated where the point's cell is owned (every
  // cell here, unless the mesh is distributed).
  std::vector<double> raw(6 * n, 0.0);
  std::vector<CellPoint> cps(n);
  for (std::size_t i = 0; i < n; ++i)
    {
      cps[i] = mesh.locate(x[i], z[i], eta_s);
      if (!mesh.owns_cell(cps[i].cell)) continue;
      double values[2];
      Tensor<1, 2> grads[2];
      mesh.evaluate(cps[i], eta_s, phi_s, phi_t_s, values, grads);
      double *r = &raw[6 * i];
      r[0] = values[0], r[1] = values[1];
      r[2] = grads[0][0], r[3] = grads[0][1], r[4] = grads[1][0], r[5] = grads[1][1];
    }
  // Distributed mesh: the owners' values, others' zeros, summed in one reduction for the batch
  // (every rank samples the same points in the same order: the call is collective).
  if (mesh.distributed() && n > 0)
    Utilities::MPI::sum(ArrayView<const double>(raw), MPI_COMM_WORLD, ArrayView<double>(raw));
  for (std::size_t i = 0; i < n; ++i)
    {
      const CellPoint &cp = cps[i];
      const double *r = &raw[6 * i];
      PointSample &s = out[i];
      s = PointSample();
      s.above_surface = cp.above_surface;
      s.below_bed = cp.below_bed;
      s.outside = cp.outside_x;
      const double xc = std::clamp(x[i], mesh.surface().x().front(), mesh.length());
      s.field.eta = mesh.surface().interpolate(eta_s, xc);
      s.eta_t = mesh.surface().interpolate(eta_t_s, xc);
      s.field.u = r[2];
      s.field.w = r[3];
      s.field.ut = r[4];
      s.field.wt = r[5];
      const double zc = std::min(z[i], s.field.eta);
      s.field.p = cp.above_surface ? 0.0
                                   : -cfg.density * (r[1] + 0.5 * (r[2] * r[2] + r[3] * r[3]) + cfg.gravity * zc +
                                                     a_tank * xc);
    }
}

// ------------------------------------------------------------------------------------------

NumericalWaveTank::NumericalWaveTank(const FnptConfig &config, std::shared_ptr<const waves::PaddleMotion> paddle)
  : impl_(std::make_unique<Impl>(config, std::move(paddle)))
{
}

NumericalWaveTank::~NumericalWaveTank() = default;

const FnptConfig &NumericalWaveTank::config() const { return impl_->cfg; }
const NumericalWaveTank::Impl &NumericalWaveTank::impl() const { return *impl_; }

void NumericalWaveTank::step()
{
  Impl &d = *impl_;
  d.ensure_evaluated();
  const double t = d.t, dt = d.dt;
  const std::size_t n = d.eta.size();
  const std::vector<double> eta0 = d.eta, phis0 = d.phis;
  const bool abm4 = d.cfg.integrator == TimeIntegrator::abm4 && d.history_eta.size() == 3;
  // ABM4 remembers f_n, the rates at this step's start (RK4 steps too: they start ABM4).
  auto remember = [&d](const std::vector<double> &fe, const std::vector<double> &fp) {
    if (d.cfg.integrator != TimeIntegrator::abm4) return;
    d.history_eta.insert(d.history_eta.begin(), fe);
    d.history_phis.insert(d.history_phis.begin(), fp);
    if (d.history_eta.size() > 3) d.history_eta.pop_back(), d.history_phis.pop_back();
  };
  if (abm4)
    {
      // Adams-Bashforth-Moulton, PECE (Hairer, Norsett & Wanner 1993, §III.1): predictor
      // y* = y_n + dt/24 (55 f_n - 59 f_n-1 + 37 f_n-2 - 9 f_n-3), evaluation f* = f(t + dt, y*),
      // corrector y_n+1 = y_n + dt/24 (9 f* + 19 f_n - 5 f_n-1 + f_n-2); the next step's start
      // evaluates f_n+1 (the second solve of the step).
      const std::vector<double> fe = d.rate_eta, fp = d.rate_phis;
      const auto &he = d.history_eta, &hp = d.history_phis;
      std::vector<double> ye(n), yp(n);
      for (std::size_t j = 0; j < n; ++j)
        {
          ye[j] = eta0[j] + dt / 24.0 * (55 * fe[j] - 59 * he[0][j] + 37 * he[1][j] - 9 * he[2][j]);
          yp[j] = phis0[j] + dt / 24.0 * (55 * fp[j] - 59 * hp[0][j] + 37 * hp[1][j] - 9 * hp[2][j]);
        }
      d.evaluated = false;
      d.evaluate(t + dt, ye, yp);
      for (std::size_t j = 0; j < n; ++j)
        {
          d.eta[j] = eta0[j] + dt / 24.0 * (9 * d.rate_eta[j] + 19 * fe[j] - 5 * he[0][j] + he[1][j]);
          d.phis[j] = phis0[j] + dt / 24.0 * (9 * d.rate_phis[j] + 19 * fp[j] - 5 * hp[0][j] + hp[1][j]);
        }
      remember(fe, fp);
      d.finish_step(t + dt);
      return;
    }
  remember(d.rate_eta, d.rate_phis);
  std::vector<double> sum_eta = d.rate_eta, sum_phis = d.rate_phis; // k1
  std::vector<double> ye(n), yp(n);
  const double stage_dt[3] = {0.5 * dt, 0.5 * dt, dt};
  const double weight[3] = {2.0, 2.0, 1.0};
  for (int s = 0; s < 3; ++s)
    {
      for (std::size_t j = 0; j < n; ++j)
        {
          ye[j] = eta0[j] + stage_dt[s] * d.rate_eta[j];
          yp[j] = phis0[j] + stage_dt[s] * d.rate_phis[j];
        }
      d.evaluated = false;
      d.evaluate(t + stage_dt[s], ye, yp);
      for (std::size_t j = 0; j < n; ++j)
        {
          sum_eta[j] += weight[s] * d.rate_eta[j];
          sum_phis[j] += weight[s] * d.rate_phis[j];
        }
    }
  for (std::size_t j = 0; j < n; ++j)
    {
      d.eta[j] = eta0[j] + dt / 6.0 * sum_eta[j];
      d.phis[j] = phis0[j] + dt / 6.0 * sum_phis[j];
    }
  d.finish_step(t + dt);
}

void NumericalWaveTank::Impl::forget_evaluation()
{
  evaluated = phi_t_current = false;
  phi.reinit(0); // the warm starts of CG (stale factorisation, AMG): none, as in a new tank
  phi_t.reinit(0);
  laplace.discard_factorization(); // max_dtn_eigenvalue() may have left one of the still water
}

SavedState NumericalWaveTank::checkpoint()
{
  Impl &d = *impl_;
  d.forget_evaluation();
  SavedState s;
  s.scalars = {{"time", d.t}, {"steps", static_cast<double>(d.steps)}, {"time_step", d.dt},
               {"history", static_cast<double>(d.history_eta.size())}};
  s.arrays = {{"eta", d.eta}, {"phis", d.phis}};
  for (std::size_t k = 0; k < d.history_eta.size(); ++k)
    {
      s.arrays.emplace_back("history_eta_" + std::to_string(k), d.history_eta[k]);
      s.arrays.emplace_back("history_phis_" + std::to_string(k), d.history_phis[k]);
    }
  return s;
}

void NumericalWaveTank::restore(const SavedState &s)
{
  Impl &d = *impl_;
  if (s.scalar("time_step") != d.dt)
    throw std::invalid_argument("the checkpoint's time step " + fmt(s.scalar("time_step")) + " s is not this tank's " +
                                fmt(d.dt) + " s");
  auto sized = [&](const std::string &name) -> const std::vector<double> & {
    const auto &v = s.array(name);
    if (v.size() != d.eta.size())
      throw std::invalid_argument("the checkpoint's array '" + name + "' has " + std::to_string(v.size()) +
                                  " values for this tank's " + std::to_string(d.eta.size()) + " surface nodes");
    return v;
  };
  const double history = s.scalar("history");
  if (!(history >= 0 && history <= 3 && history == std::floor(history)))
    throw std::invalid_argument("the checkpoint's ABM4 history length " + fmt(history) + " is not 0 to 3");
  d.eta = sized("eta");
  d.phis = sized("phis");
  d.history_eta.clear();
  d.history_phis.clear();
  for (std::size_t k = 0; k < static_cast<std::size_t>(history); ++k)
    {
      d.history_eta.push_back(sized("history_eta_" + std::to_string(k)));
      d.history_phis.push_back(sized("history_phis_" + std::to_string(k)));
    }
  const double time = s.scalar("time"), steps = s.scalar("steps");
  if (!(std::isfinite(time) && steps >= 0 && steps < 1e15 && steps == std::floor(steps)))
    throw std::invalid_argument("the checkpoint's time " + fmt(time) + " s or step count " + fmt(steps) +
                                " is not a finite time and a whole number of steps");
  d.t = time;
  d.steps = static_cast<std::size_t>(steps);
  d.forget_evaluation();
}

double NumericalWaveTank::time() const { return impl_->t; }
std::size_t NumericalWaveTank::steps() const { return impl_->steps; }
double NumericalWaveTank::time_step() const { return impl_->dt; }
std::size_t NumericalWaveTank::n_dofs() const { return impl_->laplace.n_dofs(); }
std::size_t NumericalWaveTank::n_surface_nodes() const { return impl_->eta.size(); }
std::size_t NumericalWaveTank::n_cells() const { return impl_->mesh.triangulation().n_global_active_cells(); }
std::vector<std::size_t> NumericalWaveTank::owned_cells_per_rank() const
{
  const auto &tria = impl_->mesh.triangulation();
  if (!impl_->mesh.distributed()) return {tria.n_active_cells()};
  std::size_t owned = 0;
  for (const auto &cell : tria.active_cell_iterators()) owned += cell->is_locally_owned();
  return Utilities::MPI::all_gather(MPI_COMM_WORLD, owned);
}
std::vector<std::size_t> NumericalWaveTank::held_cells_per_rank() const
{
  const auto &tria = impl_->mesh.triangulation();
  if (!impl_->mesh.distributed()) return {tria.n_active_cells()};
  return Utilities::MPI::all_gather(MPI_COMM_WORLD, std::size_t(tria.n_active_cells()));
}
const std::vector<double> &NumericalWaveTank::x() const { return impl_->mesh.surface().x(); }
const std::vector<double> &NumericalWaveTank::eta() const { return impl_->eta; }
const std::vector<double> &NumericalWaveTank::surface_potential() const { return impl_->phis; }

void NumericalWaveTank::set_state(const std::vector<double> &eta, const std::vector<double> &phis)
{
  if (eta.size() != impl_->eta.size() || phis.size() != impl_->phis.size())
    throw std::invalid_argument("set_state: wrong number of surface nodes");
  impl_->eta = eta;
  impl_->phis = phis;
  impl_->history_eta.clear(); // a new state: ABM4 restarts with RK4
  impl_->history_phis.clear();
  impl_->evaluated = false;
  impl_->phi_t_current = false;
}

const std::vector<double> &NumericalWaveTank::eta_t() const
{
  impl_->ensure_evaluated();
  return impl_->eta_t;
}
const std::vector<double> &NumericalWaveTank::eta_x() const
{
  impl_->ensure_evaluated();
  return impl_->eta_x;
}
const std::vector<double> &NumericalWaveTank::surface_u() const
{
  impl_->ensure_evaluated();
  return impl_->u;
}
const std::vector<double> &NumericalWaveTank::surface_w() const
{
  impl_->ensure_evaluated();
  return impl_->w;
}
const std::vector<double> &NumericalWaveTank::still_water_depth() const { return impl_->mesh.column_depth(); }

double NumericalWaveTank::elevation(double x) const { return impl_->mesh.surface().interpolate(impl_->eta, x); }
double NumericalWaveTank::volume() const { return impl_->mesh.surface().integral(impl_->eta); }
double NumericalWaveTank::still_water_volume() const
{
  return impl_->mesh.surface().integral(impl_->mesh.column_depth());
}

EnergyBudget NumericalWaveTank::energy() const
{
  Impl &d = *impl_;
  d.ensure_evaluated();
  EnergyBudget e;
  e.kinetic = 0.5 * d.cfg.density * d.laplace.dirichlet_energy(d.phi);
  e.potential = 0.5 * d.cfg.density * d.cfg.gravity * d.mesh.surface().mass_product(d.eta, d.eta);
  return e;
}

double NumericalWaveTank::min_jacobian(double &x) const { return impl_->mesh.min_jacobian(impl_->eta, x); }
double NumericalWaveTank::paddle_position() const { return impl_->wavemaker.position(impl_->t); }

PointSample NumericalWaveTank::sample(double x, double z) const
{
  Impl &d = *impl_;
  d.ensure_phi_t();
  PointSample s;
  d.sample(d.eta, d.eta_t, d.phi, d.phi_t, d.tank_acceleration, &x, &z, 1, &s);
  return s;
}

std::shared_ptr<const FieldFrame> NumericalWaveTank::capture_frame() const
{
  Impl &d = *impl_;
  d.ensure_phi_t();
  auto f = std::make_shared<FieldFrame>();
  f->time = d.t;
  f->tank_acceleration = d.tank_acceleration;
  f->eta = d.eta;
  f->eta_t = d.eta_t;
  f->phi = d.phi;
  f->phi_t = d.phi_t;
  return f;
}

double NumericalWaveTank::frame_time(const FieldFrame &frame) { return frame.time; }

PointSample NumericalWaveTank::sample(const FieldFrame &fr, double x, double z) const
{
  PointSample s;
  impl_->sample(fr.eta, fr.eta_t, fr.phi, fr.phi_t, fr.tank_acceleration, &x, &z, 1, &s);
  return s;
}

void NumericalWaveTank::sample(const FieldFrame &fr, const double *x, const double *z, std::size_t n,
                               PointSample *out) const
{
  impl_->sample(fr.eta, fr.eta_t, fr.phi, fr.phi_t, fr.tank_acceleration, x, z, n, out);
}

std::vector<double> NumericalWaveTank::dtn_eigenvalues() const
{
  Impl &d = *impl_;
  d.ensure_evaluated();
  const std::size_t n = d.eta.size();
  const Vector<double> zero(d.laplace.n_dofs());
  LAPACKFullMatrix<double> G(n, n), M(n, n);
  Vector<double> phi;
  std::vector<double> unit(n, 0.0), r;
  for (std::size_t k = 0; k < n; ++k)
    {
      unit[k] = 1.0;
      d.laplace.solve(unit, zero, phi);
      d.laplace.surface_flux(phi, zero, r);
      const auto m = d.mesh.surface().mass_times(unit);
      for (std::size_t i = 0; i < n; ++i)
        {
          G(i, k) = r[i];
          M(i, k) = m[i];
        }
      unit[k] = 0.0;
    }
  // Symmetrise the round-off.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k) G(i, k) = G(k, i) = 0.5 * (G(i, k) + G(k, i));
  std::vector<Vector<double>> vectors(n, Vector<double>(n));
  G.compute_generalized_eigenvalues_symmetric(M, vectors);
  std::vector<double> lambda(n);
  for (std::size_t i = 0; i < n; ++i) lambda[i] = G.eigenvalue(i).real();
  std::sort(lambda.begin(), lambda.end());
  return lambda;
}

double NumericalWaveTank::max_dtn_eigenvalue(unsigned int iterations) const
{
  Impl &d = *impl_;
  d.ensure_evaluated();
  const std::size_t n = d.eta.size();
  const Vector<double> zero(d.laplace.n_dofs());
  Vector<double> phi;
  std::vector<double> v(n), r;
  for (std::size_t j = 0; j < n; ++j) v[j] = (j % 2 ? -1.0 : 1.0) * (1.0 + 0.1 * std::sin(0.37 * j));
  double lambda = 0;
  for (unsigned int it = 0; it < iterations; ++it)
    {
      d.laplace.solve(v, zero, phi);
      d.laplace.surface_flux(phi, zero, r); // G v
      double vGv = 0;
      for (std::size_t j = 0; j < n; ++j) vGv += v[j] * r[j];
      lambda = vGv / d.mesh.surface().mass_product(v, v);
      d.mesh.surface().solve_mass(r); // Mx^-1 G v
      double norm = 0;
      for (double a : r) norm = std::max(norm, std::abs(a));
      for (std::size_t j = 0; j < n; ++j) v[j] = r[j] / norm;
    }
  return lambda;
}

TankTimings NumericalWaveTank::timings() const
{
  const auto &s = impl_->laplace.timings();
  TankTimings t;
  t.assembly = s.assembly;
  t.factorization = s.factorization;
  t.solve = s.solve;
  t.factorizations = s.factorizations;
  t.cg_solves = s.cg_solves;
  t.cg_iterations = s.cg_iterations;
  t.solves = s.solves;
  t.total_rhs = impl_->seconds_rhs;
  return t;
}

} // namespace hyflume::fnpt
