// The FNPT numerical wave tank: state, free-surface conditions and time integration.
//
// State: the surface elevation eta_j and surface potential phi~_j at the surface nodes (fixed
// in x). Rates (semi-Eulerian / Zakharov form, design notes §1.2):
//   Mx eta_t = r_Gamma                                   consistent-flux kinematic condition
//   w = (eta_t + eta_x phi~_x)/(1 + eta_x^2),  u = phi~_x - eta_x w
//   phi~_t = -g eta - phi~_x^2/2 + w^2 (1 + eta_x^2)/2   dynamic condition (p_atm = 0)
// plus the damping zone (-nu eta, -nu phi~) and, in a moving tank's frame, the body force
// -x_T''(t) x in the dynamic condition. Classical RK4; each stage moves the mesh, reassembles,
// refactorises and solves once. The pressure needs phi_t: the acceleration-potential problem
//   Delta phi_t = 0,  phi_t = -g eta - |grad phi|^2/2 - nu phi~ (- x_T'' x) on Gamma_s,
//   d phi_t/dn = paddle acceleration on the wavemaker, 0 on fixed walls
// has the same Dirichlet/Neumann partition and reuses the factorisation (one back-solve).
//
// This header is free of deal.II (pimpl): the program and the tests compile fast.
#pragma once

#include "fnpt/config.h"
#include "fnpt/saved_state.h"
#include "waves/wave_field.h"

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyflume::waves {
class PaddleMotion;
}

namespace hyflume::fnpt {

/// The computation cannot go on (dry column, inverted cell, solver failure, non-finite state):
/// says when, at which step and where.
class NumericalFailure : public std::runtime_error
{
public:
  NumericalFailure(const std::string &what, double time, std::size_t step, double x)
    : std::runtime_error(what), time(time), step(step), x(x)
  {
  }
  double time;
  std::size_t step;
  double x;
};

/// Energy per unit width [J/m]: kinetic rho/2 int |grad phi|^2, potential rho g/2 int eta^2 dx.
struct EnergyBudget
{
  double kinetic = 0, potential = 0;
  double total() const { return kinetic + potential; }
};

/// Wall-clock seconds spent, accumulated since construction.
struct TankTimings
{
  double assembly = 0, factorization = 0, solve = 0, total_rhs = 0;
  std::size_t factorizations = 0, solves = 0;
  std::size_t cg_solves = 0, cg_iterations = 0; // solves by CG on a stale factorisation
};

/// What the sampler returns at one point: the waves::FieldSample (eta, u, w, u_t, w_t, p) plus
/// eta_t, and flags for points that had to be moved onto the water (above the surface: the
/// surface values are returned with p = 0 as the free-surface condition says; below the bed;
/// outside 0 <= x <= L).
struct PointSample
{
  waves::FieldSample field;
  double eta_t = 0; // d eta/dt at fixed x [m/s]
  double p_t = 0;   // dp/dt at the fixed point [Pa/s]: only from FieldSampler (difference of its frames)
  bool above_surface = false, below_bed = false, outside = false;
};

/// An evaluated state that can be sampled later (time, geometry, phi, phi_t). Opaque.
struct FieldFrame;

class NumericalWaveTank
{
public:
  /// `paddle`: the wavemaker's motion (make_paddle_motion(), or any waves::PaddleMotion);
  /// required when config.wavemaker.type is not none. Throws std::invalid_argument for set-ups
  /// it cannot run.
  explicit NumericalWaveTank(const FnptConfig &config,
                             std::shared_ptr<const waves::PaddleMotion> paddle = nullptr);
  ~NumericalWaveTank();
  NumericalWaveTank(const NumericalWaveTank &) = delete;
  NumericalWaveTank &operator=(const NumericalWaveTank &) = delete;

  const FnptConfig &config() const;

  /// The state to continue from: the clock, the surface state and the ABM4 history. Taking it
  /// drops the evaluated state, the factorisation and the warm starts of the iterative solves,
  /// which a tank restored from it does not have either: the two then continue bit for bit alike
  /// (the next evaluation refactorises in both).
  SavedState checkpoint();
  /// Continues from a checkpoint of a tank with the same configuration (the run's case file checks
  /// that). Throws std::invalid_argument if the state does not fit this tank.
  void restore(const SavedState &state);

  /// One classical RK4 step. Throws NumericalFailure.
  void step();
  double time() const;
  std::size_t steps() const;
  double time_step() const;

  std::size_t n_dofs() const;
  std::size_t n_surface_nodes() const;
  std::size_t n_cells() const;
  /// Cells each MPI rank owns (one entry, n_cells(), unless the mesh is distributed) and holds
  /// (owned, ghost and, on a distributed mesh, artificial coarse cells). Collective.
  std::vector<std::size_t> owned_cells_per_rank() const;
  std::vector<std::size_t> held_cells_per_rank() const;

  // Surface nodes and state at time().
  const std::vector<double> &x() const;
  const std::vector<double> &eta() const;
  const std::vector<double> &surface_potential() const;
  /// Replaces the state (tests, restarts); time stays.
  void set_state(const std::vector<double> &eta, const std::vector<double> &surface_potential);

  // Quantities of the evaluated state at time() (evaluated on first use, reused by the next step).
  const std::vector<double> &eta_t() const;   // physical d eta/dt at fixed x (without damping)
  const std::vector<double> &eta_x() const;
  const std::vector<double> &surface_u() const;
  const std::vector<double> &surface_w() const;
  const std::vector<double> &still_water_depth() const; // h at the surface nodes

  /// eta at any x (the FE interpolant).
  double elevation(double x) const;
  /// int eta dx [m^2]: the water volume per unit width relative to still water.
  double volume() const;
  /// The still-water volume int h dx [m^2].
  double still_water_volume() const;
  EnergyBudget energy() const;
  /// Smallest det J of the sigma map (= column depth / h0) and where.
  double min_jacobian(double &x) const;
  /// Paddle displacement X(t) at the still-water level [m] (0 without a wavemaker).
  double paddle_position() const;

  // Sampler (see sampler.h for points between steps).
  /// Samples at time(): solves the phi_t problem on first use at this state.
  PointSample sample(double x, double z) const;
  /// Freezes the evaluated state at time() for later sampling.
  std::shared_ptr<const FieldFrame> capture_frame() const;
  static double frame_time(const FieldFrame &frame);
  PointSample sample(const FieldFrame &frame, double x, double z) const;
  void sample(const FieldFrame &frame, const double *x, const double *z, std::size_t n, PointSample *out) const;

  /// Discrete Dirichlet-to-Neumann spectrum on the current geometry: the eigenvalues lambda of
  /// G v = lambda Mx v (G the Schur complement of A on the surface dofs), ascending. For still
  /// water omega_h^2 = g lambda is the discrete dispersion relation (design notes §3.1). Costs
  /// one back-solve per surface node plus a dense eigenproblem: small meshes only.
  std::vector<double> dtn_eigenvalues() const;
  /// Largest DtN eigenvalue by power iteration (a few tens of back-solves); sets the RK4 bound
  /// omega_max dt <= 2 sqrt(2).
  double max_dtn_eigenvalue(unsigned int iterations = 40) const;

  TankTimings timings() const;

  /// Internal (deal.II) view for the field writer.
  struct Impl;
  const Impl &impl() const;

private:
  std::unique_ptr<Impl> impl_;
};

} // namespace hyflume::fnpt
