#include "sph/simulation.h"

#include "sph/geometry.h"
#include "sph/kernels.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace hyflume::sph {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
/// Adds the lifetime of the object to a counter.
struct ScopedTimer
{
  explicit ScopedTimer(double &acc) : acc_(acc), t0_(Clock::now()) {}
  ~ScopedTimer() { acc_ += seconds_since(t0_); }
  double &acc_;
  Clock::time_point t0_;
};
/// A vector (vx, vz) mirrored across the walls of a tank turned by theta (c = cos, s = sin) that the
/// ghost mirror bits m name: its component along the tank's x axis reversed for a side wall, along
/// its z axis for the bottom or lid (both for a corner ghost; both as well for a no-slip reversal).
void mirror_in_tank_axes(std::uint8_t m, double c, double s, double &vx, double &vz)
{
  double t = c * vx + s * vz, n = -s * vx + c * vz;
  if (m & (mirror_left | mirror_right)) t = -t;
  if (m & (mirror_bottom | mirror_top)) n = -n;
  vx = c * t - s * n;
  vz = s * t + c * n;
}
} // namespace

KernelType kernel_type_from_string(const std::string &name)
{
  if (name == "wendland_c2") return KernelType::wendland_c2;
  if (name == "cubic_spline") return KernelType::cubic_spline;
  if (name == "gaussian") return KernelType::gaussian;
  throw std::invalid_argument("unknown kernel '" + name + "'");
}

std::string to_string(KernelType type)
{
  switch (type)
    {
      case KernelType::wendland_c2: return "wendland_c2";
      case KernelType::cubic_spline: return "cubic_spline";
      case KernelType::gaussian: return "gaussian";
    }
  return "?";
}

Simulation::Simulation(const SphConfig &config)
  : config_(config), scheme_(config), box_(domain_box(config)), open_top_(!config.tank_closed_top),
    wall_thickness_(config.layers() * config.dp)
{
  if (!(config.dp > 0) || !(config.sound_speed > 0))
    throw std::invalid_argument("particle spacing and sound speed must be positive");
  ps_ = build_particles(config_, scheme_.eos());
  if (ps_.n_fluid == 0) throw std::invalid_argument("the fluid region holds no particle");
  ps_.lambda.assign(ps_.size(), 1.0); // no particle is splash before the first gradient sweep
  // Rigid bodies: 0 the tank, 1 the wavemaker paddle (pivot: the face at the bottom, or the hinge).
  bodies_.push_back({config_.tank_pivot_x, config_.tank_pivot_z, config_.tank_motion, {}, {}});
  if (config_.wavemaker.type != WavemakerType::none)
    bodies_.push_back({config_.wavemaker.x0,
                       config_.wavemaker.type == WavemakerType::flap ? config_.wavemaker.hinge_z : 0.0,
                       config_.wavemaker.motion, {}, {}});
  move_walls(0.0);
  list_radius_ = scheme_.support_radius() * (1.0 + config_.skin);
  grid_.setup(box_, list_radius_, grid_reach);
  grid_.set_max_displacement(config_.skin * scheme_.support_radius());
  rebuild_neighbours();
  // Rates of the initial state, needed by the first half step of the symplectic scheme.
  evaluate_full_rates();
  stats_.force_evaluations = 0;
  stats_.particle_force_evaluations = 0;
  stats_.pair_interactions = 0;
  check_health();
}

void Simulation::rebuild_neighbours()
{
  const auto t0 = Clock::now();
  if (config_.wall_model == WallModel::ghost) regenerate_ghosts();
  const std::size_t outside = grid_.sort(ps_.x, ps_.z, perm_);
  // Particles outside the grid's box sit in its edge cells. Above an open tank that is splash in
  // flight (it falls back); anywhere else it has escaped, which check_health reports.
  if (outside > 0) check_health();

  ps_.reorder(perm_);
  index_neighbours();
  ++stats_.neighbour_rebuilds;
  stats_.seconds_neighbour += seconds_since(t0);
}

void Simulation::index_neighbours()
{
  grid_.index_sorted(ps_.x, ps_.z);
  if (config_.wall_model == WallModel::ghost)
    {
      // Sources by id: fluid ids are the original indices, below every ghost id.
      // (Sized by the largest id: spilled fluid may have left gaps below the ghost ids.)
      std::uint32_t max_id = 0;
      for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.kind[i] == ParticleKind::fluid) max_id = std::max(max_id, ps_.id[i]);
      std::vector<std::uint32_t> index_of(static_cast<std::size_t>(max_id) + 1, 0);
      for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.kind[i] == ParticleKind::fluid) index_of[ps_.id[i]] = static_cast<std::uint32_t>(i);
      ghosts_.clear();
      ghost_source_.assign(ps_.size(), 0);
      for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.ghost_of[i] >= 0)
          {
            ghosts_.push_back(static_cast<std::uint32_t>(i));
            ghost_source_[i] = index_of[static_cast<std::size_t>(ps_.ghost_of[i])];
          }
    }

  wall_nl_.build(ps_, grid_, list_radius_, NeighbourList::Around::wall);
  mirror_nl_.build(ps_, grid_, list_radius_, NeighbourList::Around::wall_mirror);

  ps_.x0 = ps_.x;
  ps_.z0 = ps_.z;
}

namespace {
/// The per-particle state that lives across steps: what ParticleSet::reorder moves (the other
/// fields are recomputed from it before use), by name, as doubles.
template <class F>
void for_each_state_array(ParticleSet &ps, F &&f)
{
  f("x", ps.x); f("z", ps.z); f("u", ps.u); f("w", ps.w); f("rho", ps.rho); f("mass", ps.mass);
  f("fluid", ps.fluid); f("xs", ps.xs); f("zs", ps.zs); f("x_rest", ps.x_rest); f("z_rest", ps.z_rest);
  f("xs_rest", ps.xs_rest); f("zs_rest", ps.zs_rest); f("drho", ps.drho); f("xsph_u", ps.xsph_u);
  f("xsph_w", ps.xsph_w); f("lambda", ps.lambda); f("wall_u", ps.wall_u); f("wall_w", ps.wall_w);
  f("wall_ax", ps.wall_ax); f("wall_az", ps.wall_az); f("kind", ps.kind); f("id", ps.id);
  f("body", ps.body); f("ghost_of", ps.ghost_of); f("ghost_mirror", ps.ghost_mirror);
}
} // namespace

template <class F>
void Simulation::for_each_state_scalar(F &&f)
{
  RunStatistics &r = stats_;
  f("time", time_); f("dt", dt_); f("max_speed", max_speed_); f("max_accel", max_accel_);
  f("last_max_shift", last_max_shift_); f("max_wall_speed", max_wall_speed_); f("damping_loss", damping_loss_);
  f("steps", r.steps); f("particle_steps", r.particle_steps); f("force_evaluations", r.force_evaluations);
  f("particle_force_evaluations", r.particle_force_evaluations); f("pair_interactions", r.pair_interactions);
  f("neighbour_rebuilds", r.neighbour_rebuilds); f("wall_reflections", r.wall_reflections);
  f("shifting_beyond_limit", r.shifting_beyond_limit); f("splash_floorings", r.splash_floorings);
  f("spilled_particles", r.spilled_particles); f("spilled_mass", r.spilled_mass);
}

SimulationState Simulation::checkpoint()
{
  // The sort is counted as a rebuild, but its time is not the step's (it is the run's, outside it).
  const double step_seconds = stats_.seconds_neighbour;
  rebuild_neighbours();
  stats_.seconds_neighbour = step_seconds;
  SimulationState st;
  for_each_state_array(ps_, [&](const char *name, const auto &v) {
    st.arrays.emplace_back(name, std::vector<double>(v.size()));
    std::transform(v.begin(), v.end(), st.arrays.back().second.begin(),
                   [](auto a) { return static_cast<double>(a); });
  });
  for_each_state_scalar([&](const char *name, const auto &v) { st.scalars.emplace_back(name, static_cast<double>(v)); });
  return st;
}

void Simulation::restore(const SimulationState &st)
{
  auto scalar = [&](const std::string &name) {
    for (const auto &[n, v] : st.scalars)
      if (n == name) return v;
    throw std::invalid_argument("the checkpoint has no value '" + name + "'");
  };
  std::size_t n = 0;
  for (const auto &[name, v] : st.arrays)
    if (name == "x") n = v.size();
  if (n == 0) throw std::invalid_argument("the checkpoint holds no particles");
  ps_.resize(n);
  for_each_state_array(ps_, [&](const char *name, auto &v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    const auto it = std::find_if(st.arrays.begin(), st.arrays.end(), [&](const auto &a) { return a.first == name; });
    if (it == st.arrays.end()) throw std::invalid_argument(std::string("the checkpoint has no array '") + name + "'");
    if (it->second.size() != n)
      throw std::invalid_argument(std::string("the checkpoint's array '") + name + "' has " +
                                  std::to_string(it->second.size()) + " values for " + std::to_string(n) + " particles");
    std::transform(it->second.begin(), it->second.end(), v.begin(), [](double a) { return static_cast<T>(a); });
  });
  ps_.count_kinds();
  for (std::size_t i = 0; i < n; ++i)
    if (ps_.body[i] >= static_cast<std::int32_t>(bodies_.size()))
      throw std::invalid_argument("the checkpoint's walls belong to moving bodies this case does not have");
  stats_ = RunStatistics{}; // the wall-time sums start afresh
  for_each_state_scalar([&](const char *name, auto &v) { v = static_cast<std::decay_t<decltype(v)>>(scalar(name)); });
  spill_pending_ = false;
  // The bodies at the checkpoint's time (their walls are placed as the step placed them), then
  // the lists of the checkpoint, which was taken right after a sort: no sort here, so the order
  // and the lists are those the checkpointed run continued with.
  move_walls(time_);
  index_neighbours();
}

void Simulation::ensure_neighbours(double dt)
{
  // The grid and the wall lists were set up at the sort for R (1 + skin). They stay complete
  // (tests/sph/test_neighbour_search.cc, CompleteWhileParticlesMoveWithinTheSkin) while
  //  - every particle has moved at most skin R since the sort: a fluid sweep takes its candidates
  //    from the cells around the particle's current cell, which reach R (1 + skin) beyond it and
  //    hold the particles by their cells at the sort (CellGrid::for_each_candidate_range), and
  //  - a wall particle and a fluid particle have moved at most skin R together: the wall
  //    particle's list holds the fluid within R (1 + skin) of where it was at the sort.
  // Ghost particles move with their fluid sources and count as fluid here. Checked with the
  // motion this step can add.
  const std::size_t n = ps_.size();
  double fluid2 = 0, wall2 = 0;
#pragma omp parallel for schedule(static) reduction(max : fluid2, wall2)
  for (std::size_t i = 0; i < n; ++i)
    {
      const double dx = ps_.x[i] - ps_.x0[i], dz = ps_.z[i] - ps_.z0[i], d2 = dx * dx + dz * dz;
      if (ps_.kind[i] == ParticleKind::fluid || ps_.ghost_of[i] >= 0)
        fluid2 = std::max(fluid2, d2);
      else
        wall2 = std::max(wall2, d2);
    }
  // Bound on the motion of the coming step: drift with the velocity at both ends of the step plus
  // the largest shift of the last step (shifts are small and change slowly).
  // max_speed_ is relative to the tank; a fluid particle moves at most that plus the fastest wall.
  const double speed = max_speed_ + max_wall_speed_;
  const double fluid_reach = std::sqrt(fluid2) + dt * (speed + dt * max_accel_) + 1.5 * last_max_shift_;
  const double wall_reach = std::sqrt(wall2) + dt * max_wall_speed_;
  if (fluid_reach + wall_reach > config_.skin * scheme_.support_radius()) rebuild_neighbours();
}

double Simulation::stable_time_step()
{
  const double h = scheme_.smoothing_length(), c0 = config_.sound_speed;
  // Acoustic CFL (thesis §3.6: c0 sets the step), force and viscous limits (Monaghan 1992,
  // Morris et al. 1997).
  double dt = config_.effective_cfl() * h / (c0 + max_speed_);
  if (max_accel_ > 0) dt = std::min(dt, config_.cfl_force * std::sqrt(h / max_accel_));
  if (config_.kinematic_viscosity > 0)
    dt = std::min(dt, 0.125 * h * h / config_.kinematic_viscosity);
  return std::min(dt, config_.dt_max);
}

void Simulation::evaluate_full_rates()
{
  scheme_.equation_of_state(ps_);
  apply_wall_boundary();
  ScopedTimer t(stats_.seconds_forces);
  // Two sweeps, as in the symplectic step: the continuity needs the neighbours' density gradients
  // and sees their divergence velocity, the momentum their velocity (one velocity per sweep).
  stats_.pair_interactions += scheme_.density_gradient_and_momentum(ps_, grid_);
  stats_.pair_interactions += scheme_.continuity(ps_, grid_);
  ++stats_.force_evaluations;
  stats_.particle_force_evaluations += ps_.n_fluid;
}

void Simulation::step()
{
  const auto t0 = Clock::now();
  const double dt = stable_time_step();
  stats_.particle_steps += ps_.n_fluid; // before any spill is taken out
  ensure_neighbours(dt);
  if (config_.integrator == TimeIntegrator::rk4)
    step_rk4(dt);
  else
    step_symplectic(dt);
  // Consistent shifting moves the particles in the symplectic step's last pass.
  if (config_.shifting && !config_.shifts_in_continuity())
    {
      compute_shifts();
      apply_shifting();
    }
  keep_fluid_out_of_walls();
  if (config_.damping.length > 0)
    {
      ScopedTimer timer(stats_.seconds_motion);
      apply_damping(dt);
    }
  dt_ = dt;
  time_ += dt;
  ++stats_.steps;
  check_health();
  if (spill_pending_) remove_spilled_fluid();
  stats_.seconds_total += seconds_since(t0);
}

void Simulation::step_symplectic(double dt)
{
  // Drift-kick-drift (position Verlet) with the density as a position-like variable, so that the
  // acoustic exchange between density and velocity is a Stormer-Verlet step (second order,
  // symplectic, stable for omega dt < 2). One momentum sweep and one continuity sweep per step:
  //   r, rho at n+1/2  <- half drift with u^n and D rho^n
  //   u^{n+1}          <- u^n + dt a(r^{n+1/2}, rho^{n+1/2})
  //   r^{n+1}          <- half drift with u^{n+1}
  //   rho^{n+1}        <- rho^{n+1/2} + dt/2 D rho(r^{n+1}, u^{n+1})
  const std::size_t n = ps_.size();
  ParticleSet &ps = ps_;
  const double hdt = 0.5 * dt;
  // The splash density floor (floor_splash_density) is applied inside the two density updates.
  const bool floor = splash_floor_active();
  const double rho0 = config_.rho0;
  std::size_t raised = 0;
  auto update_density = [&](std::size_t i) {
    const double r = ps.rho[i] + hdt * ps.drho[i];
    const bool lift = floor && splash_floor_lifts(i, r);
    ps.rho[i] = lift ? rho0 : r;
    return lift ? 1u : 0u;
  };
  // First half drift, with the density.
#pragma omp parallel for schedule(static) reduction(+ : raised)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps.kind[i] != ParticleKind::fluid) continue;
      ps.x[i] += hdt * (ps.u[i] + ps.xsph_u[i]);
      ps.z[i] += hdt * (ps.w[i] + ps.xsph_w[i]);
      raised += update_density(i);
    }
  move_walls(time_ + hdt);
  scheme_.equation_of_state(ps);
  apply_wall_boundary();
  {
    ScopedTimer t(stats_.seconds_forces);
    stats_.pair_interactions += scheme_.density_gradient_and_momentum(ps, grid_);
  }
  // Kick and second half drift in one pass.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps.kind[i] != ParticleKind::fluid) continue;
      ps.u[i] += dt * ps.ax[i];
      ps.w[i] += dt * ps.az[i];
      ps.x[i] += hdt * (ps.u[i] + ps.xsph_u[i]);
      ps.z[i] += hdt * (ps.w[i] + ps.xsph_w[i]);
    }
  move_walls(time_ + dt);
  // The continuity sweep reads the walls' density and own velocity only (ghosts: their mirrored
  // state, all of it); dummies keep the mirrored velocities of the momentum sweep, which the next
  // step's first update replaces.
  apply_wall_boundary(true);
  if (config_.shifts_in_continuity())
    {
      // Consistent shifting: the shifts of this step are known here (their direction comes from
      // the momentum sweep), so the divergence can see them (docs/theory.md, "Particle shifting").
      compute_shifts(dt);
    }
  {
    ScopedTimer t(stats_.seconds_continuity);
    stats_.pair_interactions += scheme_.continuity(ps, grid_);
  }
  // Second half density update, and with consistent shifting the shift of this step.
  const bool shift = config_.shifts_in_continuity();
#pragma omp parallel for schedule(static) reduction(+ : raised)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        raised += update_density(i);
        if (shift)
          {
            ps.x[i] += ps.shift_x[i];
            ps.z[i] += ps.shift_z[i];
          }
      }
  stats_.splash_floorings += raised;
  ++stats_.force_evaluations;
  stats_.particle_force_evaluations += ps.n_fluid;
}

void Simulation::step_rk4(double dt)
{
  // Classical fourth-order Runge-Kutta on (x, z, u, w, rho) of the fluid, as in the seed thesis.
  const std::size_t n = ps_.size();
  ParticleSet &ps = ps_;
  std::vector<double> *y[5] = {&ps.x, &ps.z, &ps.u, &ps.w, &ps.rho};
  for (int k = 0; k < 5; ++k)
    {
      y0_[k] = *y[k];
      acc_[k].assign(n, 0.0);
    }
  const double stage_c[3] = {0.5, 0.5, 1.0}, weight[4] = {1, 2, 2, 1};
  const double stage_time[4] = {0.0, 0.5, 0.5, 1.0};
  for (int s = 0; s < 4; ++s)
    {
      move_walls(time_ + stage_time[s] * dt);
      evaluate_full_rates();
      const double wgt = weight[s];
      const bool last = s == 3;
      const double c = last ? 0.0 : stage_c[s] * dt;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (ps.kind[i] != ParticleKind::fluid) continue;
          const double k[5] = {ps.u[i] + ps.xsph_u[i], ps.w[i] + ps.xsph_w[i], ps.ax[i], ps.az[i],
                               ps.drho[i]};
          for (int q = 0; q < 5; ++q)
            {
              acc_[q][i] += wgt * k[q];
              (*y[q])[i] = last ? y0_[q][i] + dt / 6.0 * acc_[q][i] : y0_[q][i] + c * k[q];
            }
        }
      floor_splash_density();
    }
}

void Simulation::floor_splash_density()
{
  // A droplet in air is at the ambient pressure. In SPH its continuity density falls as it
  // stretches in flight, and the Tait tension then pulls its few particles together into a clump
  // a fifth of dp across, where the kernel force vanishes, which explodes when it meets a wall
  // (docs/validation/dambreak, "Splash": the t = 1.57 s failure of the H/dp = 60 Zhou run). Such a
  // clump, like a lone particle, a pair or a single file, has a (nearly) singular renormalisation
  // matrix: lambda ~ sum_j V_j F_ij r_ij^2 vanishes as the particles close up. Below
  // splash_floor_lambda its density is kept at rho0 or above at every density update, the
  // predicted half step included, so that its pressure is never negative when the forces are
  // evaluated (as the free-surface density reinitialisation of SPHinXsys). The threshold is far
  // below lone_particle_lambda on purpose: flooring every particle with lambda < 0.1 (droplets of
  // a few particles, thin films) also ran the main job through, but raised the SPHERIC 10 impact
  // peaks from +259 % to +961 % (5 ms average) by taking the tension out of every thin sheet;
  // at 0.001 they are +298 %, within the run-to-run scatter. Mass lives on the particles and is
  // untouched. lambda comes from the last density-gradient sweep (delta > 0 or shifting).
  // (The symplectic scheme applies it inside its density updates; RK4 calls this after each stage.)
  if (!splash_floor_active()) return;
  const std::size_t n = ps_.size();
  std::size_t raised = 0;
#pragma omp parallel for schedule(static) reduction(+ : raised)
  for (std::size_t i = 0; i < n; ++i)
    if (ps_.kind[i] == ParticleKind::fluid && splash_floor_lifts(i, ps_.rho[i]))
      {
        ps_.rho[i] = config_.rho0;
        ++raised;
      }
  stats_.splash_floorings += raised;
}

void Simulation::remove_spilled_fluid()
{
  // Over an open tank, water thrown beyond the outer face of a side wall above its rim falls
  // outside the tank: it has spilled (overtopping), which is physics, not a numerical failure.
  // It is taken out of the run and counted (run.json: spilled_particles, spilled_mass), as
  // DualSPHysics excludes the particles that leave its domain. Splash above the tank stays in
  // (it falls back); fluid beside or below the tank under the rim has leaked through a wall and
  // stops the run in check_health. Judged in the tank's rest frame, so a moving tank spills
  // over its own rim.
  // Found by check_health (Place::spilled), so it costs no pass of its own.
  spill_pending_ = false;
  const std::size_t n = ps_.size();
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (ps_.kind[i] == ParticleKind::fluid && locate(i) == Place::spilled)
      {
        ++stats_.spilled_particles;
        stats_.spilled_mass += ps_.mass[i];
      }
    else
      keep.push_back(static_cast<std::uint32_t>(i));
  if (keep.size() == n) return;
  ps_.reorder(keep);
  ps_.resize(keep.size());
  ps_.count_kinds();
  rebuild_neighbours();
}

double Simulation::shifting_limit_mach() const
{
  const double h = scheme_.smoothing_length();
  const double per_mach = config_.shifting_strength * config_.effective_cfl() * 4.0 * h * h * scheme_.shifting_scale();
  if (!config_.shifting || per_mach <= 0) return std::numeric_limits<double>::infinity();
  return shifting_stability_limit / (scheme_.shifting_stiffness() * per_mach);
}

void Simulation::compute_shifts(double divergence_dt)
{
  // delta+-SPH (Sun et al. 2017): dr = -s CFL Ma (2h)^2 grad C, with Ma the Mach number of the
  // fastest particle and s the shifting strength; capped per step so a badly resolved splash
  // cannot be thrown. Turns the direction (shift_x, shift_z, from the momentum sweep) into the
  // displacement of this step, in place. Unless the divergence sees the shifts
  // (Shifting in continuity: divergence_dt > 0), the continuity density does not, and in long
  // violent flow it drifts from the particle geometry, the more the stronger the shifting: in
  // resonant sloshing (10 s) the fluid ended 21 / 14 / 5 % denser than its density said at
  // s = 1 / 1/4 / 1/10, and 0.1 % with the consistent form at s = 1 (docs/theory.md,
  // "Particle shifting").
  //
  // Consistent form: the shift is a displacement over the step, i.e. a transport velocity dr/dt
  // on top of u (Sun et al. 2019: the particles move with u + du). The divergence of the
  // continuity equation sees it, -rho div(u + du), so that the density follows the particle
  // geometry through the shifts as through the flow. The density update uses this rate over dt/2
  // at the end of this step and dt'/2 at the start of the next (the symplectic scheme reuses
  // D rho), about dt in all. A ghost moves with its mirrored source, so it carries the mirrored
  // shift; dummy walls do not shift. Sun et al.'s second term, div(rho du), is left out on
  // purpose: in the continuum it cancels -rho div(du) but for du . grad(rho), which gives the
  // density of an Eulerian field at the new position instead of the volume the particle now
  // stands for.
  const double h = scheme_.smoothing_length();
  const double mach = std::max(max_speed_, 1e-3 * config_.sound_speed) / config_.sound_speed;
  //
  // Stability: the shift is one explicit diffusion step of the particle positions. On a lattice
  // it maps a displacement mode to (1 - K mu) times itself (K = coeff, mu the mode's eigenvalue
  // of the linearised grad C, DeltaSphScheme::shifting_stiffness): it flips the stiffest mode where
  // K mu_max > 1 and amplifies it where K mu_max > 2. K mu_max grows with the Mach number of the
  // fastest particle and, through the kernel's aliasing on the particle scale, faster than h^2
  // shrinks: with Sun et al.'s K it is 7.1 Ma at h/dp = 2, 9.4 Ma at 1.5, 11.5 Ma at 1.33
  // (CFL 0.6), and the Zhou dam break at H/dp = 50 (Ma about 0.2) blew up at h/dp <= 1.6. So K
  // carries the factor shifting_scale, which gives every kernel and h/dp the K mu_max of the
  // default (Wendland C2, h/dp = 2, factor exactly 1); with it those runs hold, while at
  // H/dp = 100 h/dp = 1.5 and 1.33 still blow up after the impact. And past the limit the
  // default itself is not safe: where the fastest particle passes Ma = 0.28 (the jet of the Zhou
  // dam break at its impact, Ma up to 0.44) K mu_max reaches 2.4-3, and runs of the Zhou dam break
  // whose c0 differed by parts in 1e10 blew up at the impact in 2 of 11 at H/dp = 100 and 2 of 20 at
  // H/dp = 120. So K is capped at the limit, K mu_max <= 2, where the stiffest mode is no longer
  // amplified; below it (most steps of every case) K is Sun et al.'s to the bit. Caps at 1 to 1.8
  // delayed the impact on the Zhou P1 sensor by 22-29 %; the steps capped are counted
  // (docs/theory.md, "Particle shifting").
  const double sun_coeff = config_.shifting_strength * config_.effective_cfl() * mach * 4.0 * h * h *
                           scheme_.shifting_scale();
  const double stable_coeff = shifting_stability_limit / scheme_.shifting_stiffness();
  const double coeff = std::min(sun_coeff, stable_coeff);
  if (sun_coeff > stable_coeff) ++stats_.shifting_beyond_limit;
  const double cap = config_.shifting_max * config_.dp, cap2 = cap * cap;
  const bool to_divergence = divergence_dt > 0.0;
  const double inv = to_divergence ? 1.0 / divergence_dt : 0.0;
  const std::size_t n = ps_.size();
  double smax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : smax2)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      double dx = coeff * ps_.shift_x[i], dz = coeff * ps_.shift_z[i];
      const double d2 = dx * dx + dz * dz;
      if (d2 > cap2)
        {
          const double s = cap / std::sqrt(d2);
          dx *= s;
          dz *= s;
        }
      ps_.shift_x[i] = dx;
      ps_.shift_z[i] = dz;
      smax2 = std::max(smax2, dx * dx + dz * dz);
      if (to_divergence)
        {
          ps_.u_div[i] += inv * dx;
          ps_.w_div[i] += inv * dz;
        }
    }
  last_max_shift_ = std::sqrt(smax2);
  if (!to_divergence || ghosts_.empty()) return;
  const Body &tank = bodies_[0];
  const double c = std::cos(tank.state.theta), s = std::sin(tank.state.theta);
  const std::size_t ng = ghosts_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k)
    {
      const std::uint32_t gi = ghosts_[k], i = ghost_source_[gi];
      double dx = ps_.shift_x[i], dz = ps_.shift_z[i];
      mirror_in_tank_axes(ps_.ghost_mirror[gi], c, s, dx, dz);
      ps_.u_div[gi] += inv * dx;
      ps_.w_div[gi] += inv * dz;
    }
}

void Simulation::apply_shifting()
{
  // Moves the fluid by the displacements of compute_shifts.
  const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (ps_.kind[i] == ParticleKind::fluid)
      {
        ps_.x[i] += ps_.shift_x[i];
        ps_.z[i] += ps_.shift_z[i];
      }
}

bool Simulation::walls_move() const
{
  for (const auto &b : bodies_)
    if (b.motion) return true;
  return false;
}

void Simulation::move_walls(double t)
{
  // Every wall particle sits at its rest position carried by its body's rigid motion; its
  // velocity and acceleration enter the boundary conditions (Adami et al. 2012, Marrone et al.
  // 2013).
  if (!walls_move()) return;
  ScopedTimer timer(stats_.seconds_motion);
  std::vector<RigidPlacement> placements(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k].motion)
      {
        bodies_[k].state = bodies_[k].motion->at(t);
        placements[k] = bodies_[k].placement = bodies_[k].state.placement(bodies_[k].x0, bodies_[k].z0);
      }
  const std::size_t n = ps_.size();
  double vmax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax2)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::wall || ps_.ghost_of[i] >= 0) continue;
      const std::size_t k = static_cast<std::size_t>(ps_.body[i]);
      const Body &b = bodies_[k];
      if (!b.motion) continue;
      const RigidState &s = b.state;
      placements[k](ps_.x_rest[i], ps_.z_rest[i], ps_.x[i], ps_.z[i]);
      placements[k](ps_.xs_rest[i], ps_.zs_rest[i], ps_.xs[i], ps_.zs[i]);
      s.kinematics(ps_.x[i], ps_.z[i], b.x0 + s.dx, b.z0 + s.dz, ps_.wall_u[i], ps_.wall_w[i],
                   ps_.wall_ax[i], ps_.wall_az[i]);
      vmax2 = std::max(vmax2, ps_.wall_u[i] * ps_.wall_u[i] + ps_.wall_w[i] * ps_.wall_w[i]);
    }
  max_wall_speed_ = std::sqrt(vmax2);
}

void Simulation::apply_wall_boundary(bool for_continuity)
{
  ScopedTimer t(stats_.seconds_walls);
  scheme_.wall_boundary(ps_, wall_nl_, mirror_nl_, for_continuity);
  if (config_.wall_model == WallModel::ghost) update_ghosts();
}

void Simulation::regenerate_ghosts()
{
  // Ghost (mirror) particles, seed §4.2 (eqs. 4.1-4.2): every fluid particle closer to a tank wall
  // than R (1 + skin) gets a mirror image across that wall, and one through the corner when it
  // is that close to two walls (§4.2.3). Until the next build no particle moves more than skin R
  // (ensure_neighbours), so every fluid particle keeps all the ghosts within its support R.
  const double reach = scheme_.support_radius() * (1.0 + config_.skin);
  const double L = config_.tank_length, H = config_.tank_height;
  const bool top = config_.tank_closed_top;
  // Drop the old ghosts (they are the last particles after compaction: keep order otherwise).
  std::vector<std::uint32_t> keep;
  keep.reserve(ps_.size());
  for (std::size_t i = 0; i < ps_.size(); ++i)
    if (ps_.ghost_of[i] < 0) keep.push_back(static_cast<std::uint32_t>(i));
  if (keep.size() != ps_.size())
    {
      ps_.reorder(keep);
      ps_.resize(keep.size());
    }
  const std::size_t n = ps_.size();
  const Body &tank = bodies_[0];
  std::vector<std::uint32_t> sources;
  std::vector<std::uint8_t> mirrors;
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      double px = ps_.x[i], pz = ps_.z[i];
      if (tank.motion) tank.placement.rest_of(ps_.x[i], ps_.z[i], px, pz);
      // The side walls of an open tank end at its rim: above it there is nothing to mirror
      // (splash flying over the rim must not bounce off an image wall).
      const bool beside_walls = top || pz < H;
      std::uint8_t mx = !beside_walls ? 0 : (px < reach ? mirror_left : (L - px < reach ? mirror_right : 0));
      std::uint8_t mz = pz < reach ? mirror_bottom : (top && H - pz < reach ? mirror_top : 0);
      for (std::uint8_t m : {mx, mz, static_cast<std::uint8_t>(mx && mz ? mx | mz : 0)})
        if (m)
          {
            sources.push_back(static_cast<std::uint32_t>(i));
            mirrors.push_back(m);
          }
    }
  ghost_source_.assign(n + sources.size(), 0);
  ghosts_.clear();
  for (std::size_t k = 0; k < sources.size(); ++k)
    {
      const std::uint32_t i = sources[k];
      const std::size_t g = ps_.add(ParticleKind::wall, ps_.x[i], ps_.z[i], 0, 0, ps_.rho[i], ps_.mass[i]);
      ps_.body[g] = 0;
      ps_.ghost_of[g] = static_cast<std::int32_t>(ps_.id[i]);
      ps_.ghost_mirror[g] = mirrors[k];
      ghost_source_[g] = i;
      ghosts_.push_back(static_cast<std::uint32_t>(g));
    }
  ps_.count_kinds();
  update_ghosts(); // positions for the sort
}

void Simulation::update_ghosts()
{
  // A ghost mirrors its source across the wall(s) in the tank frame. Velocity relative to the tank:
  // the normal part reversed (free slip) for the divergence and the artificial viscosity, the whole
  // of it reversed (no slip) in the laminar viscous term. Pressure: the source's, carried
  // hydrostatically across the wall with the effective gravity of the tank frame,
  // p_g = p_f + rho_f (g - a_w) . (r_g - r_f) (eq. 4.2), and the density from the equation of state.
  const Body &tank = bodies_[0];
  const double L = config_.tank_length, H = config_.tank_height, g = config_.gravity;
  const double xc = tank.x0 + tank.state.dx, zc = tank.z0 + tank.state.dz;
  const double c = std::cos(tank.state.theta), s = std::sin(tank.state.theta);
  const bool moving = static_cast<bool>(tank.motion), no_slip = config_.wall_condition == WallVelocityCondition::no_slip;
  const auto &eos = scheme_.eos();
  const std::size_t ng = ghosts_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k)
    {
      const std::uint32_t gi = ghosts_[k], i = ghost_source_[gi];
      const std::uint8_t m = ps_.ghost_mirror[gi];
      double px = ps_.x[i], pz = ps_.z[i];
      if (moving) tank.placement.rest_of(ps_.x[i], ps_.z[i], px, pz);
      if (m & mirror_left) px = -px;
      if (m & mirror_right) px = 2 * L - px;
      if (m & mirror_bottom) pz = -pz;
      if (m & mirror_top) pz = 2 * H - pz;
      double xg = px, zg = pz, vxi = 0, vzi = 0, axi = 0, azi = 0, vxg = 0, vzg = 0, axg = 0, azg = 0;
      if (moving)
        {
          tank.state.place(px, pz, tank.x0, tank.z0, xg, zg);
          tank.state.kinematics(ps_.x[i], ps_.z[i], xc, zc, vxi, vzi, axi, azi);
          tank.state.kinematics(xg, zg, xc, zc, vxg, vzg, axg, azg);
        }
      // velocity relative to the tank: normal part reversed (free slip), or all of it (no slip)
      const double ur = ps_.u[i] - vxi, wr = ps_.w[i] - vzi;
      double uf = ur, wf = wr;
      mirror_in_tank_axes(m, c, s, uf, wf);
      ps_.x[gi] = xg;
      ps_.z[gi] = zg;
      ps_.xs[gi] = xg;
      ps_.zs[gi] = zg;
      ps_.u[gi] = ps_.u_div[gi] = uf + vxg;
      ps_.w[gi] = ps_.w_div[gi] = wf + vzg; // ghosts move with their mirrored velocity
      if (no_slip)
        {
          double un = ur, wn = wr;
          mirror_in_tank_axes(mirror_left | mirror_bottom, c, s, un, wn);
          ps_.uv[gi] = un + vxg;
          ps_.wv[gi] = wn + vzg;
        }
      else
        {
          ps_.uv[gi] = ps_.u[gi];
          ps_.wv[gi] = ps_.w[gi];
        }
      ps_.wall_u[gi] = vxg;
      ps_.wall_w[gi] = vzg;
      const double ax = 0.5 * (axi + axg), az = 0.5 * (azi + azg);
      const double p = ps_.p[i] + ps_.rho[i] * (-ax * (xg - ps_.x[i]) + (-g - az) * (zg - ps_.z[i]));
      const double rho = eos.density(p);
      ps_.p[gi] = p;
      ps_.rho[gi] = rho;
      ps_.vol[gi] = ps_.mass[gi] / rho;
      // Walls push and never pull (as for dummy particles).
      ps_.prho2[gi] = ps_.prho2_push[gi] = std::max(p, 0.0) / (rho * rho);
    }
}

void Simulation::frame_point(ProbeFrame f, double px, double pz, double &x, double &z) const
{
  const Body &b = bodies_[f == ProbeFrame::paddle && bodies_.size() > 1 ? 1 : 0];
  if (!b.motion) { x = px; z = pz; return; }
  b.state.place(px, pz, b.x0, b.z0, x, z);
}

void Simulation::frame_acceleration(ProbeFrame f, double x, double z, double &ax, double &az) const
{
  const Body &b = bodies_[f == ProbeFrame::paddle && bodies_.size() > 1 ? 1 : 0];
  double vx, vz;
  ax = az = 0;
  if (b.motion) b.state.kinematics(x, z, b.x0 + b.state.dx, b.z0 + b.state.dz, vx, vz, ax, az);
}

void Simulation::apply_damping(double dt)
{
  // Passive absorption: the velocity relative to the tank relaxes toward zero across the zone
  // (in the tank frame), u_rel <- u_rel exp(-nu(x) dt) with nu = strength ((x - x_d)/L_d)^2;
  // the kinetic energy removed is accumulated.
  const DampingZoneSpec &d = config_.damping;
  const Body &tank = bodies_[0];
  const std::size_t n = ps_.size();
  double removed = 0;
#pragma omp parallel for schedule(static) reduction(+ : removed)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      double xr = ps_.x[i], zr = ps_.z[i], vx = 0, vz = 0, ax, az;
      if (tank.motion)
        {
          tank.placement.rest_of(ps_.x[i], ps_.z[i], xr, zr);
          tank.state.kinematics(ps_.x[i], ps_.z[i], tank.x0 + tank.state.dx, tank.z0 + tank.state.dz, vx,
                                vz, ax, az);
        }
      const double s = (xr - d.x_start) / d.length;
      if (s <= 0) continue;
      const double nu = d.strength * std::min(s, 1.0) * std::min(s, 1.0);
      const double f = std::exp(-nu * dt);
      const double u0 = ps_.u[i], w0 = ps_.w[i];
      ps_.u[i] = vx + f * (u0 - vx);
      ps_.w[i] = vz + f * (w0 - vz);
      removed += 0.5 * ps_.mass[i] * (u0 * u0 + w0 * w0 - ps_.u[i] * ps_.u[i] - ps_.w[i] * ps_.w[i]);
    }
  damping_loss_ += removed;
}

void Simulation::keep_fluid_out_of_walls()
{
  // Safety net, counted in the statistics: a fluid particle that has crossed a wall surface into
  // the solid (which the dummy-particle pressure should prevent, but a particle in tension arriving
  // at high speed, e.g. the tip of a dam-break front at impact, feels no repulsion) is mirrored
  // back across the surface with its velocity relative to the wall reflected (an elastic bounce).
  // The solids are described in each body's rest frame: the tank (outside [0, L] x [0, H]) and the
  // paddle (the plate behind its face x0).
  const double L = config_.tank_length, H = config_.tank_height;
  const bool lid = config_.tank_closed_top;
  const bool paddle = config_.wavemaker.type != WavemakerType::none;
  const double x0 = config_.wavemaker.x0, thick = config_.layers() * config_.dp;
  const std::size_t n = ps_.size();
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      for (std::size_t bi = 0; bi < (paddle ? 2u : 1u); ++bi)
        {
          const Body &b = bodies_[bi];
          double x = ps_.x[i], z = ps_.z[i];
          if (b.motion) b.placement.rest_of(ps_.x[i], ps_.z[i], x, z);
          // Outward (into the fluid) normal in the rest frame and the penetration depth.
          double nx = 0, nz = 0, depth = 0;
          if (bi == 0)
            {
              const bool below_rim = lid || z < H; // above an open tank's walls there is no wall
              if (z < 0) { nz = 1; depth = -z; }
              else if (lid && z > H) { nz = -1; depth = z - H; }
              else if (below_rim && x < 0) { nx = 1; depth = -x; }
              else if (below_rim && x > L) { nx = -1; depth = x - L; }
            }
          else if (x < x0 && x > x0 - thick && z < H)
            {
              nx = 1;
              depth = x0 - x;
            }
          if (depth <= 0) continue;
          x += 2 * depth * nx;
          z += 2 * depth * nz;
          double vx = 0, vz = 0, ax, az;
          if (b.motion)
            {
              const double c = std::cos(b.state.theta), s = std::sin(b.state.theta);
              const double wnx = c * nx - s * nz, wnz = s * nx + c * nz;
              nx = wnx;
              nz = wnz;
              double xw, zw;
              b.state.place(x, z, b.x0, b.z0, xw, zw);
              x = xw;
              z = zw;
              b.state.kinematics(x, z, b.x0 + b.state.dx, b.z0 + b.state.dz, vx, vz, ax, az);
            }
          ps_.x[i] = x;
          ps_.z[i] = z;
          const double un = (ps_.u[i] - vx) * nx + (ps_.w[i] - vz) * nz;
          if (un < 0)
            {
              ps_.u[i] -= 2 * un * nx;
              ps_.w[i] -= 2 * un * nz;
            }
          ++count;
        }
    }
  stats_.wall_reflections += count;
}

Simulation::Place Simulation::locate(std::size_t i) const
{
  // The same region as domain_box (geometry.cc) for a tank at rest.
  const Body &tank = bodies_[0];
  double x = ps_.x[i], z = ps_.z[i];
  if (tank.motion) tank.placement.rest_of(ps_.x[i], ps_.z[i], x, z);
  const double L = config_.tank_length, H = config_.tank_height, t = wall_thickness_;
  if (open_top_ && z > H && (x < -t || x > L + t)) return Place::spilled;
  const double m = t + config_.dp;
  const bool inside = x >= -m && x <= L + m && z >= -m && (open_top_ || z <= H + m);
  return inside ? Place::tank : Place::outside;
}

void Simulation::check_health()
{
  const std::size_t n = ps_.size();
  const double rho0 = config_.rho0, c0 = config_.sound_speed;
  double vmax2 = 0, amax2 = 0;
  long bad = -1;
  int reason = 0;
  // Speeds are measured relative to the tank (body 0): a tank carried at speed V is the same
  // flow as a tank at rest (Galilean invariance), so neither the time step, the shifting
  // coefficient (Mach number) nor the blow-up check may depend on V.
  const Body &tank = bodies_[0];
  const bool tank_moves = static_cast<bool>(tank.motion);
  const double xc = tank.x0 + tank.state.dx, zc = tank.z0 + tank.state.dz;
  bool spilled = false;
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2) reduction(|| : spilled)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      double ur = ps_.u[i], wr = ps_.w[i];
      if (tank_moves)
        {
          double vx, vz, ax, az;
          tank.state.kinematics(ps_.x[i], ps_.z[i], xc, zc, vx, vz, ax, az);
          ur -= vx;
          wr -= vz;
        }
      const double v2 = ur * ur + wr * wr;
      const double a2 = ps_.ax[i] * ps_.ax[i] + ps_.az[i] * ps_.az[i];
      int why = 0;
      if (!std::isfinite(v2) || !std::isfinite(ps_.rho[i]) || !std::isfinite(ps_.x[i]) ||
          !std::isfinite(ps_.z[i]))
        why = 1;
      else if (ps_.rho[i] > rho0 * (1.0 + config_.max_density_deviation) || !(ps_.rho[i] > 0.0))
        why = 2; // compression blow-up (expansion is bounded by the equation of state)
      else if (v2 > c0 * c0)
        why = 3;
      else if (const Place place = locate(i); place == Place::outside)
        why = 4;
      else if (place == Place::spilled)
        spilled = true;
      if (why)
        {
#pragma omp critical
          if (bad < 0 || why < reason) { bad = static_cast<long>(i); reason = why; }
        }
      vmax2 = std::max(vmax2, v2);
      amax2 = std::max(amax2, a2);
    }
  max_speed_ = std::sqrt(vmax2);
  max_accel_ = std::sqrt(amax2);
  spill_pending_ = spilled;
  if (bad < 0) return;
  const std::size_t i = static_cast<std::size_t>(bad);
  std::ostringstream os;
  os.precision(6);
  static const char *what[] = {"", "not-a-number in the particle state",
                               "density blow-up", "velocity blow-up (faster than the sound speed)",
                               "particle escaped the domain"};
  os << what[reason] << " at t = " << time_ << " s, step " << stats_.steps << ": fluid particle "
     << ps_.id[i] << " at (x, z) = (" << ps_.x[i] << ", " << ps_.z[i] << ") m, u = (" << ps_.u[i]
     << ", " << ps_.w[i] << ") m/s, rho = " << ps_.rho[i] << " kg/m^3";
  if (reason == 2)
    os << " (rho/rho0 - 1 > " << config_.max_density_deviation << ")";
  if (reason == 3) os << " (c0 = " << c0 << " m/s)";
  if (reason == 4)
    {
      const double m = wall_thickness_ + config_.dp;
      os << " (domain" << (bodies_[0].motion ? " in the tank frame" : "") << ": x in [" << -m << ", "
         << config_.tank_length + m << "], z in [" << -m << ", ";
      if (open_top_)
        os << "inf): over an open tank only the sides and the bottom bound it)";
      else
        os << config_.tank_height + m << "])";
    }
  throw NumericalFailure(os.str());
}

Simulation::Integrals Simulation::integrals() const
{
  const std::size_t n = ps_.size();
  const auto &eos = scheme_.eos();
  double m = 0, ek = 0, ep = 0, ei = 0;
#pragma omp parallel for schedule(static) reduction(+ : m, ek, ep, ei)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      m += ps_.mass[i];
      ek += 0.5 * ps_.mass[i] * (ps_.u[i] * ps_.u[i] + ps_.w[i] * ps_.w[i]);
      ep += ps_.mass[i] * config_.gravity * ps_.z[i];
      ei += ps_.mass[i] * eos.internal_energy(ps_.rho[i]);
    }
  return {m, ek, ep, ei};
}

std::size_t Simulation::particles_inside_walls() const
{
  std::size_t count = 0;
  const double L = config_.tank_length, H = config_.tank_height;
  for (std::size_t i = 0; i < ps_.size(); ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      const double x = ps_.x[i], z = ps_.z[i];
      const bool below_top = config_.tank_closed_top || z < H;
      if (z < 0 || (below_top && (x < 0 || x > L)) || (config_.tank_closed_top && z > H)) ++count;
    }
  return count;
}

double Simulation::surface_elevation(double x, ProbeFrame frame) const
{
  return with_kernel(config_.kernel, scheme_.smoothing_length(), [&](const auto &K) {
    // The gauge is the vertical line x = const of its frame (tilted when the tank rotates).
    double bx, bz, tx, tz;
    frame_point(frame, x, 0.0, bx, bz);
    frame_point(frame, x, 1.0, tx, tz);
    const double ex = tx - bx, ez = tz - bz; // unit vector along the gauge
    // Fluid particles within the support of the line, with their position along it, collected
    // row by row of the grid from the top down: the march below starts at the top and usually
    // stops within a few R of it, so the rows deeper than 4 R below the highest particle are
    // collected only if the march goes deeper. A level's sum takes the same particles in the
    // same order either way (sorted by position along the gauge), so the reading does not depend
    // on how deep the rows were collected. A line tilted past 60 degrees from the vertical (no
    // gauge) scans every particle.
    struct Member
    {
      double along, across2, vol; // position along the gauge, squared distance from it, V_j
      std::uint32_t j;
      bool operator<(const Member &o) const { return along < o.along || (along == o.along && j < o.j); }
    };
    std::vector<Member> col;
    double smax = -std::numeric_limits<double>::infinity(), smin = -smax;
    auto collect = [&](std::size_t lo, std::size_t hi) {
      for (std::size_t j = lo; j < hi; ++j)
        {
          if (ps_.kind[j] != ParticleKind::fluid) continue;
          const double rx = ps_.x[j] - bx, rz = ps_.z[j] - bz;
          const double along = rx * ex + rz * ez, across = rx * ez - rz * ex;
          if (std::abs(across) >= K.radius) continue;
          col.push_back({along, across * across, ps_.mass[j] / ps_.rho[j], static_cast<std::uint32_t>(j)});
          smax = std::max(smax, along);
          smin = std::min(smin, along);
        }
    };
    const bool by_rows = ez > 0.5;
    int next_row = grid_.nz() - 1; // the highest row not collected yet
    // Every particle not collected yet lies below this position along the gauge.
    auto uncollected_below = [&] {
      if (next_row < 0) return -std::numeric_limits<double>::infinity();
      // Along = (rz + across ex)/ez with |across| < R, and rz below the rows' bound.
      return (grid_.below_row(next_row + 1) - bz + K.radius * std::abs(ex)) / ez;
    };
    auto collect_next_row = [&] {
      const auto [lo, hi] = grid_.row_range_along_line(next_row--, bx, bz, ex / ez, K.radius / ez);
      collect(lo, hi);
    };
    auto collect_rows_down_to = [&](double along_min) {
      while (next_row >= 0 && uncollected_below() > along_min) collect_next_row();
    };
    if (by_rows)
      {
        // Down to the first fluid, then to 4 R below the highest particle.
        while (next_row >= 0 && col.empty()) collect_next_row();
        if (!col.empty()) collect_rows_down_to(smax - 4 * K.radius);
      }
    else
      {
        collect(0, ps_.size());
        next_row = -1;
      }
    if (col.empty()) return std::numeric_limits<double>::quiet_NaN();
    // Sorted by position along the gauge, so that each level sums only over the particles within
    // R of it along the gauge (a column may hold a thousand particles, a level a few dozen); the
    // top of the column first, the rest (collected then) only if the march goes deeper.
    const double top = smax - 4 * K.radius;
    auto sorted_end = std::partition(col.begin(), col.end(), [&](const Member &a) { return a.along >= top; });
    std::sort(col.begin(), sorted_end);
    // The sorted members as arrays, for the vector loop of a level's sum.
    std::vector<double> along, across2, vol;
    auto unpack = [&] {
      const std::size_t m = static_cast<std::size_t>(sorted_end - col.begin());
      along.resize(m);
      across2.resize(m);
      vol.resize(m);
      for (std::size_t k = 0; k < m; ++k)
        {
          along[k] = col[k].along;
          across2[k] = col[k].across2;
          vol[k] = col[k].vol;
        }
    };
    unpack();
    double sorted_down_to = top; // levels whose window lies above this are summed exactly
    auto fraction = [&](double s) {
      if (s - K.radius < sorted_down_to && (sorted_end != col.end() || next_row >= 0))
        {
          collect_rows_down_to(-std::numeric_limits<double>::infinity());
          std::sort(col.begin(), col.end());
          sorted_end = col.end();
          unpack();
          sorted_down_to = -std::numeric_limits<double>::infinity();
        }
      // The members within R of the level along the gauge; of them, those within R of it.
      const std::size_t k0 = static_cast<std::size_t>(std::lower_bound(along.begin(), along.end(), s - K.radius) - along.begin());
      const std::size_t k1 = static_cast<std::size_t>(std::lower_bound(along.begin() + k0, along.end(), s + K.radius) - along.begin());
      const double R2 = K.radius * K.radius;
      double f = 0;
#pragma omp simd reduction(+ : f)
      for (std::size_t k = k0; k < k1; ++k)
        {
          const double ds = s - along[k], r2 = ds * ds + across2[k];
          f += r2 < R2 ? vol[k] * K.W_in(std::sqrt(r2)) : 0.0;
        }
      return f;
    };
    // March down from above the highest particle until the volume fraction reaches 1/2.
    const double step = 0.25 * config_.dp;
    // Until every row is in, smin is that of the rows collected: the march goes on regardless
    // (the first level below the top's window collects the rest).
    double s = smax + K.radius, fprev = fraction(s);
    for (; s > (next_row >= 0 ? -std::numeric_limits<double>::infinity() : smin) - K.radius; s -= step)
      {
        const double f = fraction(s - step);
        if (f >= 0.5) return s - (0.5 - fprev) / (f - fprev) * step;
        fprev = f;
      }
    return std::numeric_limits<double>::quiet_NaN();
  });
}

double Simulation::pressure_at(ProbeFrame frame, double px, double pz, double *wetted) const
{
  double x, z, ax, az, p = 0, phi = 0;
  frame_point(frame, px, pz, x, z);
  frame_acceleration(frame, x, z, ax, az);
  const bool membrane = config_.probe_reading == SphConfig::PressureReading::membrane;
  scheme_.pressure_at(ps_, grid_, x, z, ax, az, p, config_.probe_wet_fraction,
                      wetted || membrane ? &phi : nullptr);
  if (wetted) *wetted = phi;
  // The dry part of a membrane feels the ambient 0: the reading is the wetted part's share.
  if (membrane) p *= std::min(phi, 1.0);
  return p;
}

void Simulation::force_on_segment(ProbeFrame frame, double x0, double z0, double x1, double z1,
                                  double &fx, double &fz) const
{
  // F = -int p n ds over the wall segment, n its unit normal pointing into the fluid (the left of
  // the direction of travel), evaluated at midpoints no farther than dp/2 apart.
  double wx0, wz0, wx1, wz1;
  frame_point(frame, x0, z0, wx0, wz0);
  frame_point(frame, x1, z1, wx1, wz1);
  const double len = std::hypot(wx1 - wx0, wz1 - wz0);
  const int n = std::max(2, static_cast<int>(std::ceil(2 * len / config_.dp)));
  const double nx = -(wz1 - wz0) / len, nz = (wx1 - wx0) / len, ds = len / n;
  fx = fz = 0;
  for (int k = 0; k < n; ++k)
    {
      const double s = (k + 0.5) / n;
      const double p = pressure_at(frame, x0 + s * (x1 - x0), z0 + s * (z1 - z0));
      fx -= p * nx * ds;
      fz -= p * nz * ds;
    }
}

double Simulation::run_up(double x, ProbeFrame frame) const
{
  // Highest fluid particle within two particle spacings of the frame's vertical x = const (a wall
  // run-up gauge: the thin sheet on the wall is where a volume-fraction gauge reads too low).
  double zmax = -std::numeric_limits<double>::infinity();
  const Body &b = bodies_[frame == ProbeFrame::paddle && bodies_.size() > 1 ? 1 : 0];
  for (std::size_t i = 0; i < ps_.size(); ++i)
    {
      if (ps_.kind[i] != ParticleKind::fluid) continue;
      double xr = ps_.x[i], zr = ps_.z[i];
      if (b.motion) b.placement.rest_of(ps_.x[i], ps_.z[i], xr, zr);
      if (std::abs(xr - x) < 2 * config_.dp) zmax = std::max(zmax, zr);
    }
  // No fluid there: dry, NaN as a dry gauge reads.
  return zmax > -std::numeric_limits<double>::infinity() ? zmax : std::numeric_limits<double>::quiet_NaN();
}

double Simulation::front_position() const
{
  double xf = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps_.size(); ++i)
    if (ps_.kind[i] == ParticleKind::fluid) xf = std::max(xf, ps_.x[i]);
  return xf;
}

std::vector<std::string> Simulation::probe_names() const
{
  std::vector<std::string> names;
  for (const auto &p : config_.probes)
    if (p.type == ProbeType::force)
      {
        names.push_back(p.name + "_Fx");
        names.push_back(p.name + "_Fz");
      }
    else
      {
        names.push_back(p.name);
        if (writes_wetted(p)) names.push_back(p.name + "_wet");
      }
  for (const char *s : {"mass", "kinetic_energy", "potential_energy", "internal_energy", "max_speed"})
    names.emplace_back(s);
  if (config_.damping.length > 0) names.emplace_back("damping_loss");
  return names;
}

std::vector<double> Simulation::probe_values() const
{
  // Column of each probe (a force takes two); the probes are independent, so they are evaluated
  // in parallel (a gauge marches down its column, a sensor face samples 11 points).
  const std::size_t np = config_.probes.size();
  std::vector<std::size_t> column(np);
  std::size_t nv = 0;
  for (std::size_t k = 0; k < np; ++k)
    {
      column[k] = nv;
      nv += config_.probes[k].type == ProbeType::force || writes_wetted(config_.probes[k]) ? 2 : 1;
    }
  std::vector<double> v(nv);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < np; ++k)
    {
      const ProbeSpec &p = config_.probes[k];
      double *out = &v[column[k]];
      switch (p.type)
        {
          case ProbeType::pressure: {
            // A sensor face is sampled at 11 points along it and averaged.
            const int n = p.segment ? 11 : 1;
            const bool wetted = writes_wetted(p);
            double sum = 0, wet_sum = 0, wet = 0;
            for (int q = 0; q < n; ++q)
              {
                const double s = n > 1 ? double(q) / (n - 1) : 0.0;
                sum += pressure_at(p.frame, p.x + s * (p.x1 - p.x), p.z + s * (p.z1 - p.z),
                                   wetted ? &wet : nullptr);
                wet_sum += wet;
              }
            out[0] = sum / n;
            if (wetted) out[1] = wet_sum / n;
            break;
          }
          case ProbeType::gauge: out[0] = surface_elevation(p.x, p.frame); break;
          case ProbeType::front: out[0] = front_position(); break;
          case ProbeType::runup: out[0] = run_up(p.x, p.frame); break;
          case ProbeType::force: force_on_segment(p.frame, p.x, p.z, p.x1, p.z1, out[0], out[1]); break;
        }
    }
  const Integrals in = integrals();
  v.insert(v.end(), {in.mass, in.kinetic, in.potential, in.internal, max_speed_});
  if (config_.damping.length > 0) v.push_back(damping_loss_);
  return v;
}

} // namespace hyflume::sph
