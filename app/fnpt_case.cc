// Case-file sections of the FNPT (fully nonlinear potential flow) wave tank: declarations,
// reading and the physical consistency checks that refuse a set-up before any computation.
// Frame: x = 0 at the wavemaker's rest position, z = 0 at the still-water level, bed at z = -h(x).
#include "app/parameters_internal.h"

#include "fnpt/config.h"
#include "fnpt/wavemaker.h"
#include "waves/analytic_waves.h"
#include "waves/dispersion.h"
#include "waves/wavemaker.h"

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

namespace hyflume::app::internal {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void declare_fnpt_parameters(ParameterHandler &prm)
{
  const auto maxi = Patterns::List::max_int_value;
  prm.enter_subsection("Physics");
  declare(prm, "Gravity", "9.81", Patterns::Double(0), "m/s^2", "Gravitational acceleration, acting in -z.");
  declare(prm, "Density", "1000", Patterns::Double(1e-6), "kg/m^3", "Density of the water (pressure and energy).");
  prm.leave_subsection();

  prm.enter_subsection("Geometry");
  declare(prm, "Length", "10", Patterns::Double(0), "m",
          "Length L of the flume: wavemaker (or wall) at x = 0, wall at x = L.");
  declare(prm, "Still water depth", "1", Patterns::Double(0), "m",
          "Constant still-water depth h, used when Bathymetry is empty.");
  declare(prm, "Bathymetry", "",
          Patterns::List(Patterns::List(Patterns::Double(), 2, 2, ","), 0, maxi, ";"), "m",
          "Still-water depth h(x) as a polyline 'x, h' separated by ';' (x increasing, h > 0), constant "
          "beyond its ends; the bed is at z = -h(x). Empty: constant Still water depth.");
  prm.enter_subsection("Tank motion");
  declare(prm, "Type", "none", Patterns::Selection("none|sinusoidal|formula"), "-",
          "Horizontal motion x_T(t) of the whole tank (sloshing). The solver works in the tank's frame, "
          "where it appears as the body force -x_T''(t) (Faltinsen 1978); x, probes and outputs are "
          "relative to the tank.");
  declare(prm, "Amplitude", "0", Patterns::Double(), "m", "sinusoidal: x_T = Amplitude sin(omega t).");
  declare(prm, "Angular frequency", "0", Patterns::Double(0), "rad/s", "sinusoidal: omega.");
  declare(prm, "Position", "0", Patterns::Anything(), "m",
          "formula: x_T(t) (muparser; constants pi, g); its acceleration is taken by central differences.");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("FNPT");
  prm.enter_subsection("Mesh");
  declare(prm, "Cells along x", "100", Patterns::Integer(1, 1000000), "-", "Number of cells along the flume.");
  declare(prm, "Cells along z", "4", Patterns::Integer(1, 1000), "-",
          "Number of sigma layers over the depth (Q2: 4 are enough for kh <= 1, 8 for kh = pi; design notes §3.1).");
  declare(prm, "Element degree", "2", Patterns::Integer(1, 4), "-",
          "Polynomial degree p of FE_Q(p) for the potential and the geometry. Q2: phase error O(dx^4).");
  declare(prm, "Vertical layers", "uniform", Patterns::Selection("uniform|surface_clustered"), "-",
          "Layer spacing: uniform, or surface_clustered (sigma_j = sin(pi j / 2 Nz)).");
  declare(prm, "Extra quadrature points", "1", Patterns::Integer(0, 4), "-",
          "Gauss points per direction beyond p + 1 (over-integration of the curved cells).");
  declare(prm, "Refactorisation interval", "1", Patterns::Integer(1, 1000), "-",
          "Factorise the Laplace matrix (UMFPACK) every N RK stages; in between, CG preconditioned by the last "
          "factorisation solves with the current matrix to 1e-12 (falls back to a fresh factorisation if CG "
          "stalls). 1: factorise every stage. With mumps or amg: rebuild the factorisation or the AMG hierarchy "
          "every N stages, CG on the current matrix in between.");
  declare(prm, "Linear solver", "cholmod", Patterns::Selection("cholmod|umfpack|mumps|amg"), "-",
          "cholmod: sparse Cholesky LDL^T (SuiteSparse CHOLMOD; ordering and symbolic analysis once, "
          "numeric factorisation per geometry), serial, the fastest measured (docs/performance.md); umfpack: "
          "sparse LU (UMFPACK through deal.II), serial; mumps: sparse direct Cholesky (MUMPS through "
          "PETSc); amg: CG to 1e-12 with hypre BoomerAMG (PETSc). mumps and amg distribute the matrix rows over "
          "the ranks of mpirun -np N (the mesh and the free surface are replicated; rank 0 writes the output).");
  declare(prm, "Triangulation", "replicated", Patterns::Selection("replicated|distributed"), "-",
          "replicated: every MPI rank holds the whole mesh and assembles the whole matrix (only the solve is "
          "distributed); distributed: parallel::distributed::Triangulation (p4est), each rank holds, maps and "
          "assembles its own cells into distributed PETSc matrices (the 1D free surface stays replicated). "
          "distributed needs Linear solver = mumps or amg.");
  prm.leave_subsection();
  prm.enter_subsection("Time stepping");
  declare(prm, "Time step", "0", Patterns::Double(0), "s",
          "Step of the integrator; 0: Reference period / Steps per period, capped at 0.6 of the integrator's "
          "stability bound (RK4: 2 sqrt(2)/sqrt(g lambda_max), ABM4: 0.8/sqrt(g lambda_max), lambda_max = "
          "5.2/dx_node; design notes §1.7).");
  declare(prm, "Steps per period", "50", Patterns::Double(4), "-",
          "Steps per Reference period when Time step = 0 (RK4 phase error (omega dt)^4/120 per step).");
  declare(prm, "Reference period", "0", Patterns::Double(0), "s",
          "Typical wave period; 0: from the wavemaker, else the tank motion, else the tank's first "
          "sloshing mode 2 pi / sqrt(g k1 tanh(k1 h)), k1 = pi/L.");
  declare(prm, "Integrator", "rk4", Patterns::Selection("rk4|abm4"), "-",
          "rk4: classical Runge-Kutta, 4 Laplace solves per step, damps the highest modes; abm4: Adams-Bashforth-"
          "Moulton predictor-corrector (PECE), 2 solves per step, started by RK4, weakly unstable on the "
          "imaginary axis: use it with a Filter interval (design notes §1.7).");
  declare(prm, "Filter interval", "0", Patterns::Integer(0, 1000000), "-",
          "Apply the 5-point Longuet-Higgins & Cokelet (1976) filter to eta and phi~ every N steps; 0: never "
          "(RK4 damps the 2dx mode itself; design notes §1.8). Degree <= 2 only. Each application also damps "
          "the resolved waves, by 1 - (10 + 8 cos(2 pi/n) - 2 cos(4 pi/n))/16 with n surface nodes per "
          "wavelength (0.15 % at n = 16, 0.003 % at 42), so its cost to a wave grows with the steps per "
          "period over N: filtering every 10 of 50 steps took 8 % of the height over 9 wavelengths at n = 16 "
          "(docs/validation/cost_accuracy).");
  prm.leave_subsection();
  prm.enter_subsection("Initial condition");
  declare(prm, "Elevation", "0", Patterns::Anything(), "m",
          "eta(x, 0) (muparser in x; constants pi, g, L = flume length, d = depth at x = 0).");
  declare(prm, "Surface potential", "0", Patterns::Anything(), "m^2/s",
          "phi~(x, 0) = phi(x, eta(x, 0), 0) (muparser in x; the same constants). 0: water at rest.");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Wavemaker");
  declare(prm, "Type", "none", Patterns::Selection("none|piston|flap|relaxation"), "-",
          "piston, flap: a paddle at x = 0, imposed as Neumann data (see Geometry); relaxation: no paddle, a "
          "relaxation zone on [0, Relaxation length] blends the free surface toward the regular wave of Wave "
          "height and Wave period (Order 1: Airy, 2: Stokes second order; Jacobsen et al. 2012), which it "
          "generates and behind which it absorbs; none: a fixed wall.");
  declare(prm, "Relaxation length", "0", Patterns::Double(0), "m",
          "relaxation: length of the generation zone at x = 0; 0: 1.5 wavelengths of the target.");
  declare(prm, "Geometry", "mean_position", Patterns::Selection("mean_position|moving"), "-",
          "mean_position: the paddle condition on x = 0 (error O(stroke/wavelength)); moving (piston only): on "
          "x = X(t), the columns x < L_m following x' = x + X(t) (1 - x/L_m), with ALE terms in the "
          "free-surface conditions (for strokes comparable to the depth, e.g. a Goring solitary wave).");
  declare(prm, "Mapping length", "0", Patterns::Double(0), "m",
          "moving: length L_m over which the paddle displacement decays to 0; 0: 4 x the depth at the paddle. "
          "The stroke must stay below 0.8 L_m.");
  declare(prm, "Hinge height", "0", Patterns::Double(0), "m", "flap: height of the hinge above the bed.");
  declare(prm, "Signal", "regular", Patterns::Selection("regular|sinusoidal|irregular|solitary|formula|time_series"), "-",
          "regular: target Wave height and Wave period through the linear transfer function; sinusoidal: "
          "X = (Stroke/2) sin(omega t); irregular: spectrum with seeded phases; solitary: Goring (1978) "
          "paddle for Wave height; formula: Motion X(t); time_series: X(t) from Time series file (a measured "
          "stroke record).");
  declare(prm, "Wave height", "0.1", Patterns::Double(0), "m", "regular and solitary: target height H.");
  declare(prm, "Wave period", "2", Patterns::Double(0), "s", "regular: period T.");
  declare_wave_theory_entries(prm);
  declare(prm, "Stroke", "0.2", Patterns::Double(0), "m", "sinusoidal: full stroke S (twice the amplitude).");
  declare(prm, "Angular frequency", "3.13", Patterns::Double(0), "rad/s", "sinusoidal: omega.");
  declare(prm, "Ramp time", "0", Patterns::Double(0), "s",
          "Half-cosine ramp of the signal (regular, sinusoidal, irregular); 2-3 periods soften the start.");
  declare(prm, "Spectrum", "jonswap", Patterns::Selection("jonswap|bretschneider"), "-", "irregular: spectrum.");
  declare(prm, "Significant wave height", "0.1", Patterns::Double(0), "m", "irregular: Hm0.");
  declare(prm, "Peak period", "2", Patterns::Double(0), "s", "irregular: Tp.");
  declare(prm, "Peak enhancement", "3.3", Patterns::Double(1, 20), "-", "irregular, jonswap: gamma.");
  declare(prm, "Components", "256", Patterns::Integer(1, 100000), "-", "irregular: number of frequencies.");
  declare(prm, "Seed", "1", Patterns::Integer(0), "-", "irregular: seed of the random phases.");
  declare(prm, "Frequency band", "0.5, 3", Patterns::List(Patterns::Double(0), 2, 2, ","), "-",
          "irregular: lowest and highest frequency over the peak frequency.");
  declare(prm, "Motion", "0", Patterns::Anything(), "m",
          "formula: paddle displacement at the still-water level X(t) (muparser; constants pi, g); velocity and "
          "acceleration by central differences. Start from rest: X(0) = X'(0) = 0.");
  declare(prm, "Time series file", "", Patterns::Anything(), "-",
          "time_series: CSV file with columns t [s], X [m] (path relative to the case file), X the displacement "
          "at the still-water level, interpolated by cubic Hermite splines; X(0) = 0. Before its first row the "
          "first value holds, after its last the last.");
  prm.leave_subsection();

  prm.enter_subsection("Absorption");
  prm.enter_subsection("Relaxation zone");
  declare(prm, "Length", "0", Patterns::Double(0), "m",
          "Length of a relaxation zone toward still water that ends at the far wall (Jacobsen et al. 2012 "
          "weight); 0: none. An alternative or addition to the damping zone; aim for 1.5-2 wavelengths.");
  prm.leave_subsection();
  prm.enter_subsection("Damping zone");
  declare(prm, "Length", "0", Patterns::Double(0), "m",
          "Length L_d of the damping zone that ends at the far wall; 0: none. Aim for 1.5-2 wavelengths.");
  declare(prm, "Strength", "1", Patterns::Double(0), "-",
          "alpha of nu(x) = alpha omega ((x - x_d)/L_d)^2 in both free-surface conditions (Clement 1996).");
  declare(prm, "Angular frequency", "0", Patterns::Double(0), "rad/s",
          "omega of the damping coefficient; 0: 2 pi / Reference period.");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Probes");
  declare(prm, "Gauges", "", Patterns::Map(Patterns::Anything(), Patterns::Double(), 0, maxi, ";", ":"), "m",
          "Wave gauges 'name: x' separated by ';': free-surface elevation eta at x [m].");
  declare(prm, "Pressure", "",
          Patterns::Map(Patterns::Anything(), Patterns::List(Patterns::Double(), 2, 2, ","), 0, maxi, ";", ":"), "m",
          "Pressure probes 'name: x, z' separated by ';': p (relative to the atmosphere, hydrostatic part "
          "included) at the fixed point [Pa]; 0 while the point is dry.");
  declare(prm, "Velocity", "",
          Patterns::Map(Patterns::Anything(), Patterns::List(Patterns::Double(), 2, 2, ","), 0, maxi, ";", ":"), "m",
          "Velocity probes 'name: x, z': columns name_u and name_w [m/s] at the fixed point (the surface "
          "velocity while the point is dry).");
  prm.leave_subsection();

  prm.enter_subsection("Monitor");
  declare(prm, "Breaking ratio", "0.85", Patterns::Double(0.1, 2), "-",
          "Kinematic breaking onset: crest particle velocity over crest speed above this predicts breaking "
          "(Barthelemy et al. 2018: 0.85).");
  declare(prm, "Maximum slope", "1", Patterns::Double(0.05, 10), "-",
          "A surface slope |eta_x| above this is reported as breaking (1: 45 degrees).");
  declare(prm, "Warning slope", "0.577", Patterns::Double(0.01, 10), "-",
          "A surface slope above this is logged as a warning (tan 30 degrees).");
  declare(prm, "Minimum depth ratio", "0.05", Patterns::Double(0.001, 0.9), "-",
          "A water column thinner than this fraction of the largest depth stops the run (exit code 3).");
  declare(prm, "Sawtooth warning", "0.01", Patterns::Double(0, 1), "-",
          "2dx content of eta or phi~ above this is logged as a warning.");
  declare(prm, "Stop on breaking", "true", Patterns::Bool(), "-",
          "Stop the run with exit code 3 when breaking is predicted (where and when go to run.json).");
  prm.leave_subsection();
}

fnpt::FnptConfig read_fnpt_config(ParameterHandler &prm, const std::string &file, RunSettings &settings)
{
  using namespace fnpt;
  FnptConfig c;
  c.end_time = settings.end_time;
  c.snapshot_interval = settings.snapshot_interval;

  prm.enter_subsection("Physics");
  c.gravity = prm.get_double("Gravity");
  c.density = prm.get_double("Density");
  prm.leave_subsection();

  std::string motion_type, motion_formula;
  double motion_amplitude = 0, motion_omega = 0;
  prm.enter_subsection("Geometry");
  c.length = prm.get_double("Length");
  c.depth = prm.get_double("Still water depth");
  for (const std::string &item : split(prm.get("Bathymetry"), ';'))
    {
      const auto v = split(item, ',');
      c.bathymetry.emplace_back(std::stod(v[0]), std::stod(v[1]));
    }
  prm.enter_subsection("Tank motion");
  motion_type = prm.get("Type");
  motion_amplitude = prm.get_double("Amplitude");
  motion_omega = prm.get_double("Angular frequency");
  motion_formula = trim(prm.get("Position"));
  prm.leave_subsection();
  prm.leave_subsection();

  std::string elevation, potential;
  double steps_per_period = 50;
  prm.enter_subsection("FNPT");
  prm.enter_subsection("Mesh");
  c.cells_x = prm.get_integer("Cells along x");
  c.cells_z = prm.get_integer("Cells along z");
  c.fe_degree = prm.get_integer("Element degree");
  c.layers = prm.get("Vertical layers") == "surface_clustered" ? LayerDistribution::surface_clustered
                                                                 : LayerDistribution::uniform;
  c.quadrature_extra = prm.get_integer("Extra quadrature points");
  c.refactorization_interval = prm.get_integer("Refactorisation interval");
  {
    const std::string ls = prm.get("Linear solver");
    c.linear_solver = ls == "mumps"     ? LinearSolverType::mumps
                      : ls == "amg"     ? LinearSolverType::amg
                      : ls == "umfpack" ? LinearSolverType::umfpack
                                        : LinearSolverType::cholmod;
  }
  c.distributed_mesh = prm.get("Triangulation") == "distributed";
  prm.leave_subsection();
  prm.enter_subsection("Time stepping");
  c.time_step = prm.get_double("Time step");
  steps_per_period = prm.get_double("Steps per period");
  c.reference_period = prm.get_double("Reference period");
  c.filter_interval = prm.get_integer("Filter interval");
  c.integrator = prm.get("Integrator") == "abm4" ? TimeIntegrator::abm4 : TimeIntegrator::rk4;
  prm.leave_subsection();
  prm.enter_subsection("Initial condition");
  elevation = trim(prm.get("Elevation"));
  potential = trim(prm.get("Surface potential"));
  prm.leave_subsection();
  prm.leave_subsection();

  auto &wm = c.wavemaker;
  std::string wm_formula, wm_series_file;
  bool relaxation_generation = false;
  double relaxation_generation_length = 0, relaxation_absorption_length = 0;
  prm.enter_subsection("Wavemaker");
  {
    const std::string type = prm.get("Type");
    wm.type = type == "piston" ? WavemakerType::piston : type == "flap" ? WavemakerType::flap : WavemakerType::none;
    relaxation_generation = type == "relaxation";
    relaxation_generation_length = prm.get_double("Relaxation length");
    wm.hinge_above_bed = prm.get_double("Hinge height");
    wm.geometry = prm.get("Geometry") == "moving" ? PaddleGeometry::moving : PaddleGeometry::mean_position;
    wm.mapping_length = prm.get_double("Mapping length");
    const std::string sig = prm.get("Signal");
    wm.signal = sig == "regular"      ? PaddleSignal::regular
                : sig == "sinusoidal" ? PaddleSignal::sinusoidal
                : sig == "irregular"  ? PaddleSignal::irregular
                : sig == "solitary"   ? PaddleSignal::solitary
                : sig == "formula"    ? PaddleSignal::formula
                                      : PaddleSignal::time_series;
    wm_series_file = trim(prm.get("Time series file"));
    wm.height = prm.get_double("Wave height");
    wm.period = prm.get_double("Wave period");
    const WaveTheoryEntries theory = read_wave_theory_entries(prm);
    wm.order = theory.order;
    wm.second_order_long_wave = theory.second_order == waves::SecondOrderTheory::long_wave;
    wm.solitary_third_order = theory.solitary == waves::SolitaryTheory::third_order;
    wm.stroke = prm.get_double("Stroke");
    wm.omega = prm.get_double("Angular frequency");
    wm.ramp_time = prm.get_double("Ramp time");
    wm.spectrum = prm.get("Spectrum") == "bretschneider" ? SpectrumShape::bretschneider : SpectrumShape::jonswap;
    wm.significant_height = prm.get_double("Significant wave height");
    wm.peak_period = prm.get_double("Peak period");
    wm.gamma = prm.get_double("Peak enhancement");
    wm.components = prm.get_integer("Components");
    wm.seed = static_cast<unsigned>(prm.get_integer("Seed"));
    const auto band = split(prm.get("Frequency band"), ',');
    wm.f_min_over_fp = std::stod(band[0]);
    wm.f_max_over_fp = std::stod(band[1]);
    wm_formula = trim(prm.get("Motion"));
  }
  prm.leave_subsection();

  double damping_length = 0;
  prm.enter_subsection("Absorption");
  prm.enter_subsection("Relaxation zone");
  relaxation_absorption_length = prm.get_double("Length");
  prm.leave_subsection();
  prm.enter_subsection("Damping zone");
  damping_length = prm.get_double("Length");
  c.damping.strength = prm.get_double("Strength");
  c.damping.omega = prm.get_double("Angular frequency");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Monitor");
  c.monitor.breaking_ratio = prm.get_double("Breaking ratio");
  c.monitor.max_slope = prm.get_double("Maximum slope");
  c.monitor.warn_slope = prm.get_double("Warning slope");
  c.monitor.min_depth_ratio = prm.get_double("Minimum depth ratio");
  c.monitor.sawtooth_warn = prm.get_double("Sawtooth warning");
  c.monitor.stop_on_breaking = prm.get_bool("Stop on breaking");
  prm.leave_subsection();

  if (c.distributed_mesh && c.linear_solver != LinearSolverType::mumps && c.linear_solver != LinearSolverType::amg)
    refuse(file, "FNPT/Mesh/Triangulation", std::string("is distributed with the serial Linear solver ") +
             (c.linear_solver == LinearSolverType::umfpack ? "umfpack" : "cholmod"),
           "replicated, or Linear solver = mumps or amg");

  // --- geometry ---------------------------------------------------------------------------
  const double L = c.length;
  if (!(L > 0)) refuse(file, "Geometry/Length", "is " + str(L) + " m", "a positive length");
  // Waves need gravity: the dispersion relation and the wavemaker theory divide by it.
  if (!(c.gravity > 0)) refuse(file, "Physics/Gravity", "is " + str(c.gravity) + " m/s^2", "a positive gravity");
  if (c.bathymetry.empty() && !(c.depth > 0))
    refuse(file, "Geometry/Still water depth", "is " + str(c.depth) + " m", "a positive depth");
  for (std::size_t k = 0; k < c.bathymetry.size(); ++k)
    {
      const auto &[x, h] = c.bathymetry[k];
      if (!(h > 0))
        refuse(file, "Geometry/Bathymetry", "gives depth " + str(h) + " m at x = " + str(x) + " m",
               "positive depths (a dry bed cannot be represented by the sigma mesh)");
      if (k > 0 && !(x > c.bathymetry[k - 1].first))
        refuse(file, "Geometry/Bathymetry", "has x = " + str(x) + " m after x = " + str(c.bathymetry[k - 1].first) + " m",
               "points with strictly increasing x");
    }
  if (!c.bathymetry.empty()) c.depth = c.depth_at(0.0);
  const double h0 = c.max_depth();
  if (c.min_depth() < 0.05 * h0)
    refuse(file, "Geometry/Bathymetry", "goes down to " + str(c.min_depth()) + " m, below 5 % of the largest depth " + str(h0) + " m",
           "a depth ratio min/max of at least 0.05 (the sigma layers would be squeezed flat)");
  // Steep slopes skew the sigma cells (design notes §1.4).
  for (std::size_t k = 1; k < c.bathymetry.size(); ++k)
    {
      const double slope = std::abs(c.bathymetry[k].second - c.bathymetry[k - 1].second) /
                           (c.bathymetry[k].first - c.bathymetry[k - 1].first);
      if (slope > 1.0 / 3.0)
        refuse(file, "Geometry/Bathymetry", "has a bed slope of " + str(slope) + " between x = " +
                                              str(c.bathymetry[k - 1].first) + " and " + str(c.bathymetry[k].first) + " m",
               "slopes up to 1:3 (steeper beds skew the sigma cells)");
    }

  // --- tank motion ----------------------------------------------------------------------------
  auto &tm = c.tank_motion;
  if (motion_type == "sinusoidal")
    {
      if (!(motion_omega > 0))
        refuse(file, "Geometry/Tank motion/Angular frequency", "is " + str(motion_omega) + " rad/s",
               "a positive angular frequency for a sinusoidal tank motion");
      tm.enabled = true;
      tm.omega = motion_omega;
      const double a = motion_amplitude, w = motion_omega;
      tm.position = [a, w](double t) { return a * std::sin(w * t); };
      tm.acceleration = [a, w](double t) { return -a * w * w * std::sin(w * t); };
      tm.velocity0 = a * w;
      tm.description = "x_T = " + str(a) + " sin(" + str(w) + " t) m";
    }
  else if (motion_type == "formula")
    {
      auto x = time_formula(file, "Geometry/Tank motion/Position", motion_formula, c.gravity, settings.end_time);
      tm.enabled = true;
      tm.position = x;
      const double d = 1e-4;
      tm.acceleration = [x, d](double t) { return (x(t + d) - 2 * x(t) + x(t - d)) / (d * d); };
      tm.velocity0 = (x(d) - x(-d)) / (2 * d);
      tm.description = "x_T = " + motion_formula;
    }

  // --- wavemaker ------------------------------------------------------------------------------
  const double d0 = c.depth_at(0.0);
  double omega_ref = 0, k_ref = 0;
  std::shared_ptr<const waves::PaddleMotion> paddle; // of a paddle wavemaker
  if (wm.type != WavemakerType::none)
    {
      if (tm.enabled)
        refuse(file, "Wavemaker/Type", "is a paddle in a moving tank", "none when Geometry/Tank motion is set");
      if (wm.type == WavemakerType::flap && !(wm.hinge_above_bed < d0))
        refuse(file, "Wavemaker/Hinge height", "is " + str(wm.hinge_above_bed) + " m, not below the still-water level (depth " +
                                                 str(d0) + " m at the paddle)",
               "0 <= hinge height < depth");
      if (wm.geometry == PaddleGeometry::moving && wm.type != WavemakerType::piston)
        refuse(file, "Wavemaker/Geometry", "is moving for a flap", "mean_position (the moving geometry is for a piston)");
      if (wm.geometry == PaddleGeometry::moving)
        {
          const bool given = wm.mapping_length > 0;
          if (wm.effective_mapping_length(d0) > L)
            refuse(file, "Wavemaker/Mapping length", "is " + str(wm.effective_mapping_length(d0)) + " m" +
                                                       (given ? "" : " (0: 4 x the depth at the paddle)") + ", longer than the flume",
                   "0 < L_m <= Length");
        }
      switch (wm.signal)
        {
        case PaddleSignal::regular:
          {
            if (!(wm.period > 0)) refuse(file, "Wavemaker/Wave period", "is " + str(wm.period) + " s", "a positive period");
            if (!(wm.height > 0)) refuse(file, "Wavemaker/Wave height", "is " + str(wm.height) + " m", "a positive height");
            omega_ref = 2 * M_PI / wm.period;
            k_ref = waves::wavenumber(omega_ref, d0, c.gravity);
            // Miche (1944) limit H/lambda = 0.142 tanh(k h).
            const double Hmax = 0.142 * std::tanh(k_ref * d0) * 2 * M_PI / k_ref;
            if (wm.height > Hmax)
              refuse(file, "Wavemaker/Wave height", "is " + str(wm.height) + " m, above the Miche breaking limit " + str(Hmax) +
                                                      " m for T = " + str(wm.period) + " s in " + str(d0) + " m",
                     "H < 0.142 tanh(kh) lambda");
            break;
          }
        case PaddleSignal::sinusoidal:
          if (!(wm.stroke > 0)) refuse(file, "Wavemaker/Stroke", "is " + str(wm.stroke) + " m", "a positive stroke");
          if (!(wm.omega > 0))
            refuse(file, "Wavemaker/Angular frequency", "is " + str(wm.omega) + " rad/s", "a positive angular frequency");
          if (wm.stroke > 0.5 * d0)
            refuse(file, "Wavemaker/Stroke", "is " + str(wm.stroke) + " m, more than half the depth " + str(d0) + " m",
                   "strokes up to half the depth (the paddle is imposed at its mean position)");
          omega_ref = wm.omega;
          k_ref = waves::wavenumber(omega_ref, d0, c.gravity);
          break;
        case PaddleSignal::irregular:
          if (!(wm.peak_period > 0))
            refuse(file, "Wavemaker/Peak period", "is " + str(wm.peak_period) + " s", "a positive period");
          if (!(wm.significant_height > 0))
            refuse(file, "Wavemaker/Significant wave height", "is " + str(wm.significant_height) + " m", "a positive height");
          if (!(wm.f_max_over_fp > wm.f_min_over_fp))
            refuse(file, "Wavemaker/Frequency band", "is empty", "lowest < highest");
          omega_ref = 2 * M_PI / wm.peak_period;
          k_ref = waves::wavenumber(omega_ref, d0, c.gravity);
          break;
        case PaddleSignal::solitary:
          check_solitary_height(file, wm.height, d0);
          {
            // Effective period of the solitary wave: the time its elevation stays above 2e-3 H.
            const double K = std::sqrt(3 * wm.height / (4 * d0 * d0 * d0)), cs = std::sqrt(c.gravity * (d0 + wm.height));
            omega_ref = K * cs; // 2 * 3.8 / (K c) is the duration; this sets a comparable time scale
            k_ref = K;
          }
          break;
        case PaddleSignal::formula:
          wm.formula = time_formula(file, "Wavemaker/Motion", wm_formula, c.gravity, settings.end_time);
          wm.formula_text = wm_formula;
          if (std::abs(wm.formula(0.0)) > 1e-12)
            refuse(file, "Wavemaker/Motion", "gives X(0) = " + str(wm.formula(0.0)) + " m",
                   "a motion that starts at the rest position, X(0) = 0");
          break;
        case PaddleSignal::time_series:
          {
            const CsvTable t = time_series_table(file, "Wavemaker/Time series file", wm_series_file, settings);
            wm.series_t = t.columns[0];
            wm.series_x = t.columns[1];
            break;
          }
        }
      // The paddle's motion, built once for the checks below.
      paddle = make_paddle_motion(wm, d0, c.gravity);
      if (wm.signal == PaddleSignal::time_series && std::abs(paddle->position(0.0)) > 0)
        {
          double stroke = 0;
          for (const double v : wm.series_x) stroke = std::max(stroke, std::abs(v));
          if (std::abs(paddle->position(0.0)) > 1e-9 * stroke)
            refuse(file, "Wavemaker/Time series file", "gives X(0) = " + str(paddle->position(0.0)) + " m",
                   "a motion that starts at the rest position, X(0) = 0");
        }
      // A user signal has no period of its own: its time scale is max|X'| / max|X| over the run
      // (omega for a sinusoid; the velocity, not the acceleration, so that the noise of a measured
      // record, which its second differences amplify as 1/h^2, does not shrink it). It sets the
      // reference period, and through it the time step (Steps per period), the damping zone's
      // default omega and the breaking monitor's window, as a generated signal's period does.
      if (wm.signal == PaddleSignal::formula || wm.signal == PaddleSignal::time_series)
        {
          double x_max = 0, v_max = 0;
          for (int k = 0; k <= 4000; ++k)
            {
              const double t = settings.end_time * k / 4000;
              x_max = std::max(x_max, std::abs(paddle->position(t)));
              v_max = std::max(v_max, std::abs(paddle->velocity(t)));
            }
          if (x_max > 0 && v_max > 0 && std::isfinite(v_max / x_max))
            {
              omega_ref = v_max / x_max;
              k_ref = waves::wavenumber(omega_ref, d0, c.gravity);
            }
        }
    }

  // --- relaxation-zone wavemaker -----------------------------------------------------------
  if (relaxation_generation)
    {
      if (tm.enabled)
        refuse(file, "Wavemaker/Type", "is relaxation in a moving tank", "none when Geometry/Tank motion is set");
      if (wm.signal != PaddleSignal::regular)
        refuse(file, "Wavemaker/Signal", "is not regular for Type = relaxation", "regular (Airy or Stokes target)");
      if (!(wm.period > 0)) refuse(file, "Wavemaker/Wave period", "is " + str(wm.period) + " s", "a positive period");
      if (!(wm.height > 0)) refuse(file, "Wavemaker/Wave height", "is " + str(wm.height) + " m", "a positive height");
      omega_ref = 2 * M_PI / wm.period;
      k_ref = waves::wavenumber(omega_ref, d0, c.gravity);
      const double wavelength = 2 * M_PI / k_ref;
      const double Hmax = 0.142 * std::tanh(k_ref * d0) * wavelength;
      if (wm.height > Hmax)
        refuse(file, "Wavemaker/Wave height", "is " + str(wm.height) + " m, above the Miche breaking limit " + str(Hmax) +
                                                " m for T = " + str(wm.period) + " s in " + str(d0) + " m",
               "H < 0.142 tanh(kh) lambda");
      const double Lr = relaxation_generation_length > 0 ? relaxation_generation_length : 1.5 * wavelength;
      if (!(Lr < 0.5 * L))
        refuse(file, "Wavemaker/Relaxation length", "is " + str(Lr) + " m, not below half the flume (" + str(L) + " m)",
               "0 < length < Geometry/Length / 2 (0: 1.5 wavelengths)");
      if (std::abs(c.depth_at(Lr) - d0) > 1e-9 * d0)
        refuse(file, "Geometry/Bathymetry", "changes the depth inside the relaxation zone [0, " + str(Lr) + "] m",
               "a constant depth over the generation zone (the target is a constant-depth wave)");
      // The target: Airy (Order 1) or Stokes second order (Order 2), ramped by R(t) (seed eq. 5.5).
      std::shared_ptr<const waves::AiryWave> airy;
      std::shared_ptr<const waves::StokesSecondOrderWave> stokes;
      if (wm.order == 2) stokes = std::make_shared<waves::StokesSecondOrderWave>(wm.height, wm.period, d0, c.gravity);
      else airy = std::make_shared<waves::AiryWave>(wm.height, wm.period, d0, 0.0, c.gravity);
      const double ramp_time = wm.ramp_time;
      fnpt::RelaxationZoneConfig zone;
      zone.start = 0;
      zone.length = Lr;
      zone.at_far_end = false;
      zone.target = [airy, stokes, ramp_time](double x, double t, double &eta, double &phis) {
        const double R = waves::ramp(t, ramp_time);
        if (stokes)
          {
            const double e = stokes->elevation(x, t);
            eta = R * e;
            phis = R * stokes->potential(x, e, t);
          }
        else
          {
            const double e = airy->elevation(x, t);
            eta = R * e;
            phis = R * airy->potential(x, e, t);
          }
      };
      zone.description = std::string(wm.order == 2 ? "Stokes second-order" : "Airy") + " wave H = " + str(wm.height) +
                         " m, T = " + str(wm.period) + " s generated by a relaxation zone on [0, " + str(Lr) + "] m";
      c.relaxation.push_back(std::move(zone));
    }

  // --- reference period and time step -----------------------------------------------------
  if (!(c.reference_period > 0))
    {
      if (omega_ref > 0) c.reference_period = 2 * M_PI / omega_ref;
      else if (tm.enabled && tm.omega > 0) c.reference_period = 2 * M_PI / tm.omega;
      else
        {
          const double k1 = M_PI / L;
          c.reference_period = 2 * M_PI / std::sqrt(c.gravity * k1 * std::tanh(k1 * d0));
        }
    }
  if (k_ref > 0 && wm.signal != PaddleSignal::solitary) c.reference_wave_speed = omega_ref / k_ref;
  else if (wm.type != WavemakerType::none && wm.signal == PaddleSignal::solitary)
    c.reference_wave_speed = std::sqrt(c.gravity * (d0 + wm.height));
  else c.reference_wave_speed = std::sqrt(c.gravity * h0);
  if (c.cells_z < 1 || c.cells_x < 1) refuse(file, "FNPT/Mesh/Cells along x", "is 0", "at least one cell");
  const double dx_node = L / (c.cells_x * c.fe_degree);
  const bool abm4 = c.integrator == TimeIntegrator::abm4;
  const double bound = fnpt::stability_bound(dx_node, c.gravity, c.integrator);
  const bool time_step_given = c.time_step > 0;
  if (time_step_given)
    {
      if (c.time_step > bound)
        refuse(file, "FNPT/Time stepping/Time step",
               "is " + str(c.time_step) + " s, above the " + (abm4 ? "ABM4" : "RK4") + " stability bound " + str(bound) +
                 " s for surface nodes " + str(dx_node) + " m apart",
               (abm4 ? "dt <= 0.8" : "dt <= 2 sqrt(2)") + std::string(" / sqrt(g 5.2 / dx_node)"));
    }
  else
    c.time_step = std::min(c.reference_period / steps_per_period, 0.6 * bound);
  if (c.time_step > c.end_time)
    {
      if (time_step_given)
        refuse(file, "FNPT/Time stepping/Time step", "is " + str(c.time_step) + " s, longer than the run (" + str(c.end_time) + " s)",
               "a time step below Time/End time");
      refuse(file, "Time/End time", "is " + str(c.end_time) + " s, shorter than one time step (" + str(c.time_step) +
                                        " s, from FNPT/Time stepping/Steps per period and the stability bound)",
             "an end time of at least one time step");
    }
  // --- the paddle over the whole run -------------------------------------------------------
  // Sampled at every time step (at most 200 000 samples): the displacement must stay finite, and
  // on the moving geometry below 0.8 L_m, where the columns x' = x + X (1 - x/L_m) would fold
  // against the ones behind (FlumeMesh::set_paddle). Found here, it names the entry; found by the
  // run, it would stop it mid-way.
  if (paddle)
    {
      const std::size_t n = static_cast<std::size_t>(std::min(2e5, std::ceil(c.end_time / c.time_step)));
      double x_max = 0, t_max = 0;
      for (std::size_t k = 0; k <= n; ++k)
        {
          const double t = c.end_time * double(k) / double(n), x = paddle->position(t);
          if (!std::isfinite(x))
            refuse(file, "Wavemaker/Signal", "gives a paddle displacement " + str(x) + " m at t = " + str(t) + " s",
                   "a motion that is finite from 0 to Time/End time");
          if (x > x_max) x_max = x, t_max = t;
        }
      if (wm.geometry == PaddleGeometry::moving && x_max >= 0.8 * wm.effective_mapping_length(d0))
        refuse(file, "Wavemaker/Mapping length",
               "is " + str(wm.effective_mapping_length(d0)) + " m, but the paddle reaches X = " + str(x_max) + " m at t = " + str(t_max) +
                 " s, beyond 0.8 L_m (the mesh columns would fold)",
               "L_m > X_max / 0.8 = " + str(x_max / 0.8) + " m, up to Geometry/Length (0: 4 x the depth at the paddle)");
    }

  if (c.filter_interval > 0 && c.fe_degree > 2)
    refuse(file, "FNPT/Time stepping/Filter interval", "is " + str(c.filter_interval) + " with element degree " + str(c.fe_degree),
           "0 for degree 3 and 4 (their surface nodes are not equispaced; the 5-point filter assumes they are)");

  // --- damping zone ---------------------------------------------------------------------------
  if (damping_length > 0)
    {
      if (!(damping_length < L))
        refuse(file, "Absorption/Damping zone/Length", "is " + str(damping_length) + " m, not shorter than the flume (" + str(L) + " m)",
               "0 <= length < Geometry/Length");
      if (!c.relaxation.empty() && !(L - damping_length > c.relaxation.front().length))
        refuse(file, "Absorption/Damping zone/Length", "is " + str(damping_length) + " m: the zone would reach the generation zone",
               "a length below Geometry/Length minus Wavemaker/Relaxation length");
      c.damping.enabled = true;
      c.damping.length = damping_length;
      c.damping.start = L - damping_length;
      if (!(c.damping.omega > 0)) c.damping.omega = 2 * M_PI / c.reference_period;
    }

  // --- relaxation zone toward still water at the far end -------------------------------------
  if (relaxation_absorption_length > 0)
    {
      const double start = L - relaxation_absorption_length;
      const double inner = c.relaxation.empty() ? 0.0 : c.relaxation.front().length;
      if (!(start > inner))
        refuse(file, "Absorption/Relaxation zone/Length", "is " + str(relaxation_absorption_length) +
                                                            " m: the zone would reach the wavemaker or its generation zone",
               "a length below Geometry/Length minus the generation zone");
      fnpt::RelaxationZoneConfig zone;
      zone.start = start;
      zone.length = relaxation_absorption_length;
      zone.at_far_end = true;
      zone.description = "relaxation zone toward still water on [" + str(start) + ", " + str(L) + "] m";
      c.relaxation.push_back(std::move(zone));
    }

  // --- initial condition ------------------------------------------------------------------------
  const std::map<std::string, double> x_constants = {{"pi", M_PI}, {"g", c.gravity}, {"L", L}, {"d", d0}};
  if (elevation != "0" && !elevation.empty())
    c.initial_elevation = formula(file, "FNPT/Initial condition/Elevation", elevation, "x", x_constants, 0.0);
  if (potential != "0" && !potential.empty())
    c.initial_potential = formula(file, "FNPT/Initial condition/Surface potential", potential, "x", x_constants, 0.0);
  if (c.initial_elevation)
    for (unsigned i = 0; i <= 4 * c.cells_x; ++i)
      {
        const double x = L * i / (4.0 * c.cells_x), e = c.initial_elevation(x);
        if (!std::isfinite(e) || e + c.depth_at(x) < c.monitor.min_depth_ratio * h0)
          refuse(file, "FNPT/Initial condition/Elevation",
                 "gives eta = " + str(e) + " m at x = " + str(x) + " m, where the depth is " + str(c.depth_at(x)) + " m",
                 "a finite elevation that leaves every column wet (eta + h > Monitor/Minimum depth ratio x h_max)");
      }

  // --- probes -------------------------------------------------------------------------------
  prm.enter_subsection("Probes");
  std::set<std::string> names{"t",          "volume",        "kinetic_energy", "potential_energy", "paddle_x",
                              "max_slope",  "crest_ratio",   "sawtooth",       "min_jacobian"};
  auto add_name = [&](const std::string &entry, const std::string &name) {
    if (name.empty() || name.find_first_of(",\"' \t") != std::string::npos)
      refuse(file, "Probes/" + entry, "has a probe named '" + name + "'", "names without spaces, commas or quotes");
    if (!names.insert(name).second)
      refuse(file, "Probes/" + entry, "repeats the column name '" + name + "'",
             "unique probe names other than t and the monitor columns");
  };
  const double eps = 1e-9 * L;
  for (const std::string &item : split(prm.get("Gauges"), ';'))
    {
      const auto colon = item.find(':');
      GaugeSpec g{trim(item.substr(0, colon)), std::stod(item.substr(colon + 1))};
      add_name("Gauges", g.name);
      if (g.x < -eps || g.x > L + eps)
        refuse(file, "Probes/Gauges", "puts gauge '" + g.name + "' at x = " + str(g.x) + " m, outside the flume",
               "x in [0, " + str(L) + "] m");
      c.gauges.push_back(g);
    }
  auto points = [&](const std::string &entry, std::vector<PointProbeSpec> &out, bool two_columns) {
    for (const std::string &item : split(prm.get(entry), ';'))
      {
        const auto colon = item.find(':');
        const auto xz = split(item.substr(colon + 1), ',');
        PointProbeSpec p{trim(item.substr(0, colon)), std::stod(xz[0]), std::stod(xz[1])};
        if (two_columns)
          {
            add_name(entry, p.name + "_u");
            add_name(entry, p.name + "_w");
          }
        else
          add_name(entry, p.name);
        if (p.x < -eps || p.x > L + eps || p.z < -c.depth_at(p.x) - eps || p.z > h0)
          refuse(file, "Probes/" + entry, "puts probe '" + p.name + "' at (" + str(p.x) + ", " + str(p.z) + ") m, outside the water",
                 "0 <= x <= " + str(L) + " m and -h(x) <= z <= " + str(h0) + " m");
        out.push_back(p);
      }
  };
  points("Pressure", c.pressure, false);
  points("Velocity", c.velocity, true);
  prm.leave_subsection();
  return c;
}

} // namespace hyflume::app::internal
