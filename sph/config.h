// Plain description of an SPH run. The case-file layer (app/) fills it from a .prm file;
// tests and benchmarks fill it directly. Nothing here knows about deal.II.
#pragma once

#include "sph/kernels.h"
#include "sph/motion.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hyflume::sph {

enum class TimeIntegrator { symplectic, rk4 };
enum class WallVelocityCondition { no_slip, free_slip };
/// How the tank walls are represented: layers of dummy particles (Adami et al. 2012 pressure,
/// Marrone et al. 2013 velocity) or ghost particles mirrored from the fluid across each wall
/// (seed §4.2, eqs. 4.1-4.2). The wavemaker paddle is always a dummy-particle plate.
enum class WallModel { dummy, ghost };
enum class ProbeType { pressure, gauge, front, force, runup };
enum class WavemakerType { none, piston, flap };
/// Frame a probe is given in: the tank's (fixed to the tank walls, which may move) or the
/// wavemaker paddle's (rest configuration).
enum class ProbeFrame { tank, paddle };

struct Rectangle
{
  double x0 = 0, z0 = 0, x1 = 0, z1 = 0;
};

struct ProbeSpec
{
  std::string name;
  ProbeType type = ProbeType::pressure;
  double x = 0, z = 0;   // pressure: the point (or segment start); gauge: x; front: unused;
                         // force: segment start
  bool segment = false;  // pressure: average over the segment (x, z)-(x1, z1), like a sensor face
  double x1 = 0, z1 = 0; // segment end (force: walk from start to end with the fluid on the left)
  ProbeFrame frame = ProbeFrame::tank;
};

/// A wavemaker paddle: a plate of dummy particles whose face (the fluid side, +x) is at x0 at
/// rest, from the bottom to the top of the tank. A piston translates; a flap rotates about the
/// hinge (x0, hinge_z) and stands on a fixed pedestal below the hinge.
struct WavemakerSpec
{
  WavemakerType type = WavemakerType::none;
  double x0 = 0;       // rest position of the paddle face [m]
  double hinge_z = 0;  // flap: hinge elevation above the bottom [m]
  std::shared_ptr<const RigidMotion> motion; // the paddle motion (piston: translation; flap: rotation)
  double max_excursion = 0; // largest |X| of the paddle face over the run [m] (for the layout checks)
};

/// Passive absorption: velocities relax toward the wall velocity (rest) in x in [x_start,
/// x_start + length] of the tank frame, u <- u exp(-nu(x) dt), nu = strength ((x - x_start)/length)^2.
struct DampingZoneSpec
{
  double x_start = 0, length = 0; // length 0: no zone
  double strength = 10.0;         // nu at the end of the zone [1/s]
};

struct SphConfig
{
  // Physics
  double gravity = 9.81;             // [m/s^2], acting in -z
  double rho0 = 1000.0;              // reference density [kg/m^3]
  double kinematic_viscosity = 1e-6; // [m^2/s] laminar (Morris) viscosity; 0 disables it

  // Discretisation
  double dp = 0.01;        // initial particle spacing [m]
  double h_over_dp = 2.0; // smoothing length / particle spacing
  KernelType kernel = KernelType::wendland_c2;
  double sound_speed = 0;  // numerical sound speed c0 [m/s] (must be set)
  double gamma = 7.0;      // Tait exponent
  double delta = 0.1;      // delta-SPH diffusion coefficient (0: plain WCSPH)
  double alpha = 0.01;     // Monaghan artificial viscosity alpha
  double beta = 0.0;       // Monaghan artificial viscosity beta
  double xsph_epsilon = 0.0;
  bool shifting = true;    // delta+-SPH particle shifting (Sun et al. 2017)
  double shifting_max = 0.1; // cap of the shift per step, as a fraction of dp
  double shifting_strength = 1.0; // fraction of Sun et al.'s shift CFL Ma (2h)^2 grad C
  bool shifting_in_continuity = true; // the divergence sees the shifts (symplectic only)
  bool splash_without_tension = true; // collapsing splash (lambda < 0.001) keeps rho >= rho0
  WallVelocityCondition wall_condition = WallVelocityCondition::no_slip;
  WallModel wall_model = WallModel::dummy;

  // Time integration
  TimeIntegrator integrator = TimeIntegrator::symplectic;
  double cfl = 0.0;        // acoustic CFL number; 0 selects the integrator's default
  double cfl_force = 0.25; // dt <= cfl_force sqrt(h / |a|max)
  double dt_max = 1e-2;    // [s]
  double skin = 0.3;       // neighbour-grid margin as a fraction of the kernel support radius

  // Geometry: a rectangular tank [0, L] x [0, H], bottom at z = 0, filled with fluid blocks.
  double tank_length = 1.0;
  double tank_height = 1.0;
  bool tank_closed_top = false;
  int wall_layers = 0;     // 0: enough layers to cover the kernel support
  std::vector<Rectangle> fluid_blocks;
  /// Optional: keeps only the lattice points where it returns true (fluid region formula).
  std::function<bool(double x, double z)> fluid_region;
  /// Optional initial velocity field; zero if empty.
  std::function<void(double x, double z, double &u, double &w)> initial_velocity;
  bool hydrostatic_initial_pressure = true;

  /// Optional rigid motion of the whole tank about (tank_pivot_x, tank_pivot_z) (sloshing).
  std::shared_ptr<const RigidMotion> tank_motion;
  double tank_pivot_x = 0, tank_pivot_z = 0;
  WavemakerSpec wavemaker;
  DampingZoneSpec damping;
  /// Time span over which moving walls are tracked to size the domain box [s].
  double motion_horizon = 0;

  std::vector<ProbeSpec> probes;
  /// A pressure probe (and a force segment's points) reads 0, dry, unless its wetted fraction,
  /// the share of the kernel support outside the walls that the fluid fills
  /// (DeltaSphScheme::pressure_at), reaches this. 0: the probe reads whatever fluid lies within
  /// the support, however little.
  double probe_wet_fraction = 0;
  /// What the part of a pressure probe's support that no fluid fills contributes: `fluid`, the
  /// fluid's pressure extrapolated over it (the kernel sum normalised by the fluid's sum W, after
  /// Oger et al. 2006); `membrane`, the ambient 0, as on the dry part of a sensor membrane (the
  /// reading is the fluid's times the wetted fraction, at most 1: DeltaSphScheme::pressure_at).
  enum class PressureReading { fluid, membrane } probe_reading = PressureReading::fluid;
  /// Write, next to each pressure probe, its wetted fraction (column NAME_wet; a sensor face
  /// averages its points), to tell a wetted sensor from one that a splash touches.
  bool probe_write_wetted = false;

  // Failure detection
  double max_density_deviation = 0.5; // |rho/rho0 - 1| beyond this is a blow-up

  double smoothing_length() const { return h_over_dp * dp; }
  double support_radius() const { return kernel_support_factor(kernel) * smoothing_length(); }
  int layers() const;
  double default_cfl() const { return integrator == TimeIntegrator::rk4 ? 1.2 : 0.6; }
  double effective_cfl() const { return cfl > 0 ? cfl : default_cfl(); }
  /// Whether the divergence sees the shifts (consistent shifting): in the symplectic step only,
  /// and only with the delta-SPH diffusion, which damps what the divergence of the rough shift
  /// field puts into the density (plain WCSPH with it blew up in the Zhou dam break).
  bool shifts_in_continuity() const
  {
    return shifting && shifting_in_continuity && integrator == TimeIntegrator::symplectic && delta > 0;
  }
};

} // namespace hyflume::sph
