// Plain description of an FNPT (fully nonlinear potential flow) run. The case-file layer (app/)
// fills it from a .prm file; tests and benchmarks fill it directly. No deal.II here.
//
// Frame (shared with SPH, ../shared/design/architecture.md): SI units, 2D, x along the flume from
// the wavemaker's rest position (x = 0), z up from the still-water level (z = 0); the bed is at
// z = -h(x). A sloshing tank (Tank motion) is described in the frame that moves with the tank.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hyflume::fnpt {

/// How the vertical sigma layers are spaced.
enum class LayerDistribution
{
  uniform,          // equal layers
  surface_clustered // sigma_j = sin(pi/2 j/Nz): thin layers at the free surface (design notes §3.1)
};

enum class WavemakerType
{
  none,   // x = 0 is a fixed wall
  piston, // the whole paddle moves with X(t)
  flap    // paddle hinged at `hinge_above_bed`, X(t) is its displacement at the still-water level
};

enum class PaddleSignal
{
  regular,    // target height and period through the linear transfer function (order 1 or 2)
  sinusoidal, // given stroke and angular frequency, X = (S/2) sin(omega t)
  irregular,  // JONSWAP / Bretschneider sea, seeded phases
  solitary,   // Goring (1978) solitary-wave paddle
  formula,    // user formula X(t)
  time_series // X(t) tabulated (a measured stroke), interpolated by cubic Hermite splines
};

enum class SpectrumShape { jonswap, bretschneider };

/// Where the paddle's Neumann condition is imposed (design notes §1.3).
enum class PaddleGeometry
{
  mean_position, // on x = 0; error O(stroke / wavelength)
  moving         // on x = X(t): the columns x < L_m follow x' = x + X(t) (1 - x/L_m) (piston only)
};

/// Wavemaker at x = 0, imposed as Neumann data on the mean paddle position (design notes §1.3,
/// `mean_position`: the error is O(stroke / wavelength)) or on the moving paddle (`moving`).
struct WavemakerConfig
{
  WavemakerType type = WavemakerType::none;
  PaddleGeometry geometry = PaddleGeometry::mean_position;
  double mapping_length = 0; // moving: L_m [m]; 0: 4 x the depth at the paddle (effective_mapping_length)
  PaddleSignal signal = PaddleSignal::regular;
  double hinge_above_bed = 0; // flap hinge height above the bed [m]
  // regular / solitary
  double height = 0.1; // target wave height H [m]
  double period = 2.0; // T [s]
  int order = 1;       // 1 or 2 (second-order generation)
  bool second_order_long_wave = false; // order 2: Madsen (1971) instead of the full Schaffer (1996) theory
  bool solitary_third_order = true;    // solitary: Grimshaw (1971) third-order profile (false: first-order sech^2)
  // sinusoidal
  double stroke = 0.2; // full stroke S [m]
  double omega = 3.13; // angular frequency [rad/s]
  // irregular
  SpectrumShape spectrum = SpectrumShape::jonswap;
  double significant_height = 0.1, peak_period = 2.0, gamma = 3.3;
  double f_min_over_fp = 0.5, f_max_over_fp = 3.0;
  int components = 256;
  unsigned seed = 1;
  // common
  double ramp_time = 0; // half-cosine ramp of the signal [s]
  // formula: paddle displacement at the still-water level X(t) [m]; its velocity and
  // acceleration are taken by central differences.
  std::function<double(double)> formula;
  std::string formula_text;
  // time_series: the samples of X(t) (waves::TabulatedSignal)
  std::vector<double> series_t, series_x;

  /// L_m: mapping_length, or 4 x `depth` (the depth at the paddle) where it is 0.
  double effective_mapping_length(double depth) const { return mapping_length > 0 ? mapping_length : 4.0 * depth; }
};

/// Horizontal motion of the whole tank (sloshing), x_T(t). The solver works in the tank frame,
/// where the motion appears as a uniform horizontal body force -x_T''(t) (Faltinsen 1978).
struct TankMotionConfig
{
  bool enabled = false;
  // x_T(t) and its second derivative [m], [m/s^2]
  std::function<double(double)> position, acceleration;
  std::string description; // for logs
  double omega = 0;        // characteristic angular frequency (0: unknown) [rad/s]
  // x_T'(0) [m/s]. The water is at rest before t = 0; a tank that starts with a velocity gives
  // the water the impulse of an impulsive start, whose potential in the tank frame is
  // phi~ = -x_T'(0) x on the free surface (the absolute potential is 0 there: p = 0).
  double velocity0 = 0;
};

/// Damping ("absorbing beach") zone on [start, start + length]: Newtonian cooling in both
/// free-surface conditions, nu(x) = strength * omega * ((x - start)/length)^2 (Cointe 1990;
/// Clement 1996; design notes §1.5).
struct DampingZoneConfig
{
  bool enabled = false;
  double start = 0, length = 0; // [m]
  double strength = 1.0;        // alpha [-]
  double omega = 0;             // [rad/s]; the reader resolves 0 to the wavemaker's frequency
};

/// Relaxation zone on [start, start + length] (Jacobsen, Fuhrman & Fredsoe 2012, Int. J. Numer.
/// Meth. Fluids 70:1073): after every time step the free surface is blended toward a target,
///   chi <- (1 - w) chi + w chi_target,   w(s) = (exp(s^3.5) - 1) / (e - 1),   chi = eta, phi~,
/// with s = 0 at the inner edge and s = 1 at the end of the flume the zone leans on. With a wave
/// as target it generates that wave and absorbs what comes back to it (a wavemaker without a
/// paddle); with still water as target it absorbs.
struct RelaxationZoneConfig
{
  double start = 0, length = 0; // [m]
  bool at_far_end = false;      // false: leans on x = 0 (s = 1 there); true: on x = Length
  /// Target surface elevation eta [m] and surface potential phi~ = phi(x, eta, t) [m^2/s] at
  /// (x, t); empty: still water.
  std::function<void(double x, double t, double &eta, double &phis)> target;
  std::string description;      // for the log
};

struct GaugeSpec
{
  std::string name;
  double x = 0; // [m]
};

struct PointProbeSpec
{
  std::string name;
  double x = 0, z = 0; // [m]
};

/// Breaking and health monitor (design notes §4). Breaking stops the run (exit code 3).
struct MonitorConfig
{
  double breaking_ratio = 0.85;  // kinematic criterion u_crest / c_crest (Barthelemy et al. 2018)
  double max_slope = 1.0;        // |eta_x| above this stops the run (45 deg; the sigma mesh is poor beyond)
  double warn_slope = 0.577;     // tan 30 deg: warning (geometric breaking onset)
  double min_depth_ratio = 0.05; // a column with (eta + h)/h0 below this stops the run
  double sawtooth_warn = 1e-2;   // 2dx indicator (SurfaceOperators::sawtooth) that triggers a warning
  bool stop_on_breaking = true;
};

enum class LinearSolverType { cholmod, umfpack, mumps, amg };
enum class TimeIntegrator { rk4, abm4 };

struct FnptConfig
{
  // Physics
  double gravity = 9.81;  // [m/s^2]
  double density = 1000;  // [kg/m^3]

  // Geometry: a flume [0, length]; the still-water depth h(x) is the polyline through
  // `bathymetry` (x, depth) points, constant beyond its ends; empty: constant `depth`.
  double length = 10;
  double depth = 1;
  std::vector<std::pair<double, double>> bathymetry;
  double depth_at(double x) const;
  double max_depth() const;
  double min_depth() const;

  // Discretisation
  unsigned int fe_degree = 2;
  unsigned int cells_x = 100, cells_z = 4;
  LayerDistribution layers = LayerDistribution::uniform;
  unsigned int quadrature_extra = 1; // Gauss points per direction = degree + 1 + extra (curved cells)
  // Laplace solver: factorise Ac (UMFPACK) at every N-th assembly only; in between, CG on the
  // current matrix preconditioned by the last factorisation (the geometry changes little over a
  // few RK stages, so a few CG iterations reach 1e-12). 1: a fresh factorisation every stage.
  unsigned int refactorization_interval = 1;
  // Linear solver of the Laplace problems: CHOLMOD (sparse Cholesky LDL^T, serial, symbolic analysis
  // once: the sparsity pattern never changes); UMFPACK (LU, serial, deal.II); MUMPS (PETSc, direct,
  // MPI-parallel); CG with hypre BoomerAMG (PETSc, MPI-parallel). With MUMPS or AMG the rows of
  // the matrix are distributed over the MPI ranks (mpirun); the mesh and the assembly are
  // replicated on every rank unless distributed_mesh (below).
  LinearSolverType linear_solver = LinearSolverType::cholmod;
  // false: every MPI rank holds the whole mesh and assembles the whole matrix (only the PETSc
  // solve is distributed). true: a parallel::distributed::Triangulation (p4est): each rank holds,
  // maps and assembles its own cells (plus one ghost layer) into distributed PETSc matrices; the
  // 1D free surface (a few thousand nodes) stays replicated, and the surface flux and point
  // samples are summed over the ranks. Needs mumps or amg.
  bool distributed_mesh = false;
  // Nonlinear terms of the dynamic condition: true = Galerkin (L2 projection with 2p + 1 Gauss
  // points per surface element, like the kinematic condition); false = collocation at the
  // nodes (design notes §2.3), which lets a 2dx mode grow in steep progressive waves.
  bool galerkin_dynamic_condition = true;

  // Time stepping: classical RK4 (4 Laplace solves per step), or ABM4, the Adams-Bashforth-Moulton
  // fourth-order predictor-corrector in PECE form (2 solves per step; started by RK4; weakly
  // unstable on the imaginary axis, so high modes need the filter; design notes §1.7).
  TimeIntegrator integrator = TimeIntegrator::rk4;
  double time_step = 0;        // [s]
  double reference_period = 0; // typical wave period [s] (time step, logs)
  double reference_wave_speed = 0; // typical crest speed [m/s] (breaking monitor); 0: sqrt(g h_max)
  double end_time = 1;         // [s]
  unsigned int filter_interval = 0; // 5-point Longuet-Higgins & Cokelet filter every N steps; 0: never

  // Initial state: eta(x, 0) and the surface potential phi~(x, 0); empty: zero.
  std::function<double(double)> initial_elevation, initial_potential;

  WavemakerConfig wavemaker;
  TankMotionConfig tank_motion;
  DampingZoneConfig damping;
  std::vector<RelaxationZoneConfig> relaxation; // applied in order after every step
  MonitorConfig monitor;

  std::vector<GaugeSpec> gauges;          // eta [m]
  std::vector<PointProbeSpec> pressure;   // p [Pa] (dynamic + hydrostatic, relative to the atmosphere)
  std::vector<PointProbeSpec> velocity;   // u, w [m/s]

  // Output
  double snapshot_interval = 0; // [s]; 0: none
};

/// Largest stable step of `integrator` for a mesh with `surface_node_spacing`: the discrete
/// Dirichlet-to-Neumann operator has lambda_max * dx_node <= 5.2 for Q1/Q2 (design notes §1.7,
/// measured), and omega_max dt may reach stable_omega_dt(integrator).
double stability_bound(double surface_node_spacing, double gravity, TimeIntegrator integrator = TimeIntegrator::rk4);

/// The largest stable omega dt of the time integrator on the imaginary axis: 2 sqrt(2) for RK4,
/// 0.8 for ABM4 (weakly unstable there; design notes §1.7).
double stable_omega_dt(TimeIntegrator integrator);

} // namespace hyflume::fnpt
