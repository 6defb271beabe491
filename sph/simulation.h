// A standalone SPH run: particles, neighbour search, the delta-SPH scheme, a time integrator,
// probes and the checks that stop a run which has gone numerically wrong.
#pragma once

#include "sph/config.h"
#include "sph/delta_sph.h"
#include "sph/neighbour_search.h"
#include "sph/particles.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace hyflume::sph {

/// Thrown when the run can no longer be trusted (NaN, blow-up, escaped particle). The message
/// names the time, the step and where.
class NumericalFailure : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct RunStatistics
{
  std::size_t steps = 0;
  std::size_t particle_steps = 0;             // sum over steps of the fluid particle count
  std::size_t force_evaluations = 0;          // right-hand-side evaluations
  std::size_t particle_force_evaluations = 0; // sum over evaluations of the fluid particle count
  std::size_t pair_interactions = 0;          // particle-neighbour interactions inside the support,
                                              // summed over all sweeps
  std::size_t neighbour_rebuilds = 0;
  std::size_t wall_reflections = 0;           // fluid particles put back out of a wall (safety net)
  std::size_t shifting_beyond_limit = 0;      // shifting steps capped at the lattice stability limit (compute_shifts)
  std::size_t splash_floorings = 0;           // density updates of splash particles raised to rho0
  std::size_t spilled_particles = 0;          // fluid thrown over the rim of an open tank, taken out
  double spilled_mass = 0;                    // their mass [kg/m]
  double seconds_neighbour = 0;               // wall time in sorting and list building
  double seconds_walls = 0;                   // dummy-particle extrapolation
  double seconds_motion = 0;                  // moving the walls (rigid motions) and the damping zone
  double seconds_forces = 0;                  // momentum sweeps (with density gradient, shifting)
  double seconds_continuity = 0;              // continuity sweeps
  double seconds_total = 0;                   // wall time in step()
};

/// What a checkpoint holds of a simulation (Simulation::checkpoint, Simulation::restore): the
/// per-particle state that lives across steps, by name, and the scalars (time, step size, the
/// bounds of the time-step control, the run statistics). Integers are stored as doubles (exact).
struct SimulationState
{
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  std::vector<std::pair<std::string, double>> scalars;
};

class Simulation
{
public:
  explicit Simulation(const SphConfig &config);

  /// The state to continue from. Taking it re-sorts the particles and rebuilds the neighbour
  /// lists first, so that a simulation restored from it continues exactly as this one does (the
  /// same particles in the same order, the same lists), bit for bit.
  SimulationState checkpoint();
  /// Continues from a checkpoint of a simulation with the same configuration (the run's case file
  /// checks that). Throws std::invalid_argument if the state does not fit this simulation.
  void restore(const SimulationState &state);

  /// Advances one adaptive time step. Throws NumericalFailure.
  void step();

  double time() const { return time_; }
  double last_dt() const { return dt_; }
  const ParticleSet &particles() const { return ps_; }
  const SphConfig &config() const { return config_; }
  const DeltaSphScheme &scheme() const { return scheme_; }
  const RunStatistics &statistics() const { return stats_; }
  std::size_t neighbour_list_bytes() const { return wall_nl_.memory_bytes() + mirror_nl_.memory_bytes(); }

  /// Probe columns: the named probes of the configuration, then mass and energies.
  std::vector<std::string> probe_names() const;
  std::vector<double> probe_values() const;

  /// The global integrals (all in SI units).
  struct Integrals { double mass, kinetic, potential, internal; };
  Integrals integrals() const;

  /// Number of fluid particles that sit inside the solid (below the bottom or beyond a side wall).
  std::size_t particles_inside_walls() const;

  /// Free-surface elevation at x of the frame (highest level along the frame's vertical where the
  /// kernel-summed fluid volume fraction is 1/2), or NaN if there is no fluid in that column.
  double surface_elevation(double x, ProbeFrame frame = ProbeFrame::tank) const;
  /// Pressure at a point of the frame, extrapolated to it as for a wall particle.
  /// If wetted is given, it receives the share of the support outside the walls that the fluid
  /// fills (DeltaSphScheme::pressure_at; 1 covered, 0 dry).
  double pressure_at(ProbeFrame frame, double x, double z, double *wetted = nullptr) const;
  /// Force per unit width the fluid exerts on the wall segment (x0, z0)-(x1, z1) of the frame,
  /// the fluid on the left of the direction of travel.
  void force_on_segment(ProbeFrame frame, double x0, double z0, double x1, double z1, double &fx,
                        double &fz) const;
  /// The Mach number of the fastest particle above which Sun et al.'s shift would amplify the
  /// stiffest lattice mode (K mu_max > 2) and is capped there (compute_shifts); infinite without
  /// shifting.
  double shifting_limit_mach() const;
  /// The largest K mu_max a shift may have: 2, beyond which the stiffest lattice mode grows.
  static constexpr double shifting_stability_limit = 2.0;
  /// Kinetic energy removed by the damping zone so far [J/m].
  double damping_loss() const { return damping_loss_; }
  /// Highest fluid particle within two particle spacings of x (a wall run-up gauge), in the frame.
  double run_up(double x, ProbeFrame frame = ProbeFrame::tank) const;
  /// Largest x of the fluid (the surge front of a dam break).
  double front_position() const;

private:
  /// Whether probe p is followed by its wetted-fraction column (Probes/Write wetted fraction).
  bool writes_wetted(const ProbeSpec &p) const
  {
    return p.type == ProbeType::pressure && config_.probe_write_wetted;
  }
  void rebuild_neighbours();
  /// The part of rebuild_neighbours() after the sort: cell ranges, ghost sources, wall lists.
  void index_neighbours();
  /// Calls f(name, member) for each scalar a checkpoint holds (time, step size, the bounds of
  /// the time-step control, the counters of the run statistics): one list for writing and reading.
  template <class F>
  void for_each_state_scalar(F &&f);
  void ensure_neighbours(double dt);
  double stable_time_step();
  void evaluate_full_rates();   // eos, walls, gradient, momentum + continuity
  void step_symplectic(double dt);
  void step_rk4(double dt);
  void check_health();
  /// The shifts of this step from their directions; with divergence_dt > 0 also the transport
  /// velocity shift / divergence_dt added to the divergence velocity (consistent shifting).
  void compute_shifts(double divergence_dt = 0.0);
  void apply_shifting();
  void floor_splash_density();
  void remove_spilled_fluid();
  /// Where a fluid particle is, judged in the tank's rest frame (a moving tank carries it):
  /// in the tank with its wall layers and a margin of dp, without a ceiling over an open tank;
  /// spilled, over the rim of an open tank and beyond the outer face of a side wall; or outside,
  /// where it can only have leaked through a wall.
  enum class Place { tank, spilled, outside };
  Place locate(std::size_t i) const;
  bool splash_floor_active() const
  {
    return config_.splash_without_tension && (config_.delta > 0 || config_.shifting);
  }
  /// Whether the splash density floor lifts fluid particle i with density rho to rho0.
  bool splash_floor_lifts(std::size_t i, double rho) const
  {
    return rho < config_.rho0 && ps_.lambda[i] < splash_floor_lambda;
  }
  void keep_fluid_out_of_walls();
  void apply_damping(double dt);
  bool walls_move() const;
  /// Places every wall particle of a moving body at time t, with its velocity and acceleration.
  void move_walls(double t);
  /// The wall boundary conditions of the current state: dummy-particle extrapolation, then the
  /// ghost particles' state from their fluid sources. `for_continuity`: only what the continuity
  /// sweep reads of a dummy particle (DeltaSphScheme::wall_boundary).
  void apply_wall_boundary(bool for_continuity = false);
  /// Ghost walls: drops the ghosts and mirrors every fluid particle near a tank wall afresh (at
  /// each neighbour-list build, before sorting).
  void regenerate_ghosts();
  /// Ghost walls: position, velocity, pressure and density of every ghost from its source.
  void update_ghosts();
  void frame_point(ProbeFrame f, double px, double pz, double &x, double &z) const;
  void frame_acceleration(ProbeFrame f, double x, double z, double &ax, double &az) const;

  struct Body
  {
    double x0, z0; // pivot at rest
    std::shared_ptr<const RigidMotion> motion;
    RigidState state;
    RigidPlacement placement; // of state, with its cos and sin evaluated once (move_walls)
  };
  std::vector<Body> bodies_;
  std::vector<std::uint32_t> ghost_source_; // ghost particle index -> index of its fluid source
  std::vector<std::uint32_t> ghosts_;       // indices of the ghost particles
  double max_wall_speed_ = 0, damping_loss_ = 0;

  SphConfig config_;
  DeltaSphScheme scheme_;
  ParticleSet ps_;
  Box box_;
  bool open_top_ = false;
  double wall_thickness_ = 0; // the dummy layers: config_.layers() dp
  bool spill_pending_ = false; // check_health found spilled fluid: remove_spilled_fluid takes it out
  // Cells of R (1 + skin)/2: the 5x5 block around a particle holds 2.0 (1 + skin)^2 candidates per
  // neighbour inside the support R, against 2.9 (1 + skin)^2 for a 3x3 block of R (1 + skin) cells.
  static constexpr int grid_reach = 2;
  CellGrid grid_;
  NeighbourList wall_nl_, mirror_nl_; // wall particles only: their fluid and that of their mirror point
  std::vector<std::uint32_t> perm_;
  double list_radius_ = 0;
  double time_ = 0, dt_ = 0;
  double max_speed_ = 0, max_accel_ = 0, last_max_shift_ = 0;
  RunStatistics stats_;
  std::vector<double> y0_[5], acc_[5];
};

} // namespace hyflume::sph
