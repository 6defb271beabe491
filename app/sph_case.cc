// Case-file sections of the standalone SPH solver: declarations, reading and the physical
// consistency checks that refuse a set-up before any computation.
#include "app/csv_table.h"
#include "app/parameters_internal.h"
#include "waves/wavemaker.h"

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <memory>
#include <set>

namespace hyflume::app::internal {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void declare_sph_parameters(ParameterHandler &prm)
{
  const auto maxi = Patterns::List::max_int_value;
  prm.enter_subsection("Physics");
  declare(prm, "Gravity", "9.81", Patterns::Double(0), "m/s^2", "Gravitational acceleration, acting in -z.");
  declare(prm, "Density", "1000", Patterns::Double(1e-6), "kg/m^3", "Reference density rho0 of the fluid.");
  declare(prm, "Kinematic viscosity", "1e-6", Patterns::Double(0), "m^2/s",
          "Laminar viscosity nu of the Morris et al. (1997) term (thesis eq. 3.28); 0 switches it off.");
  prm.leave_subsection();

  prm.enter_subsection("Geometry");
  prm.enter_subsection("Tank");
  declare(prm, "Length", "1", Patterns::Double(0), "m", "Inner length L of the rectangular tank; walls at x = 0 and x = L.");
  declare(prm, "Height", "1", Patterns::Double(0), "m", "Inner height H of the tank walls; bottom at z = 0.");
  declare(prm, "Closed top", "false", Patterns::Bool(), "-", "Whether the tank has a lid at z = H.");
  prm.leave_subsection();
  prm.enter_subsection("Fluid");
  declare(prm, "Blocks", "0, 0, 0.5, 0.5",
          Patterns::List(Patterns::List(Patterns::Double(), 4, 4, ","), 1, maxi, ";"), "m",
          "Rectangles filled with fluid at t = 0: 'x0, z0, x1, z1' separated by ';'.");
  declare(prm, "Region", "", Patterns::Anything(), "-",
          "Optional formula in x, z (muparser, e.g. 'z < 0.5 + 0.05*cos(pi*x)'): of the block "
          "lattice, only points where it is > 0 are fluid. Empty: the whole blocks.");
  declare(prm, "Initial velocity", "0; 0", Patterns::Anything(), "m/s",
          "Formulas 'u(x,z); w(x,z)' for the initial velocity.");
  declare(prm, "Initial pressure", "hydrostatic", Patterns::Selection("hydrostatic|zero"), "-",
          "hydrostatic: p = rho0 g (z_top - z) below the highest particle of each column; zero: p = 0.");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("SPH");
  declare(prm, "Particle spacing", "0.01", Patterns::Double(0), "m", "Initial particle spacing dp.");
  declare(prm, "Smoothing length ratio", "2", Patterns::Double(1.0, 3.0), "-",
          "h/dp. The kernel support is 2h (Wendland, cubic spline) or 3h (Gaussian).");
  declare(prm, "Kernel", "wendland_c2", Patterns::Selection("wendland_c2|cubic_spline|gaussian"), "-",
          "Smoothing kernel (thesis §3.9).");
  declare(prm, "Sound speed", "0", Patterns::Double(0), "m/s",
          "Numerical sound speed c0, at least sqrt(g H_fluid); 0: Sound speed factor x sqrt(g H_fluid), H_fluid "
          "the highest fluid level.");
  declare(prm, "Sound speed factor", "10", Patterns::Double(1), "-",
          "c0 / sqrt(g H_fluid) when Sound speed = 0 (thesis eq. 3.31: about ten times the flow speed).");
  declare(prm, "Tait exponent", "7", Patterns::Double(1, 10), "-", "gamma of the Tait equation of state (thesis eq. 3.30).");
  declare(prm, "Delta", "0.1", Patterns::Double(0, 1), "-",
          "delta-SPH diffusion coefficient (thesis eq. 3.38); 0 gives plain WCSPH.");
  declare(prm, "Artificial viscosity", "0.01", Patterns::Double(0, 10), "-",
          "Monaghan artificial viscosity alpha (thesis eq. 3.32).");
  declare(prm, "Artificial viscosity beta", "0", Patterns::Double(0, 10), "-",
          "Monaghan artificial viscosity beta (thesis eq. 3.32).");
  declare(prm, "XSPH epsilon", "0", Patterns::Double(0, 1), "-", "XSPH velocity smoothing factor (thesis eq. 3.33); 0 disables it.");
  declare(prm, "Particle shifting", "true", Patterns::Bool(), "-",
          "delta+-SPH particle shifting (Sun et al. 2017): keeps the particle distribution regular "
          "and particles off the walls; projected on the tangent at the free surface.");
  declare(prm, "Maximum shift", "0.1", Patterns::Double(0, 1), "-",
          "Largest shift of a particle in one step, as a fraction of the particle spacing.");
  declare(prm, "Shifting strength", "auto", Patterns::Anything(), "-",
          "Shift per step as a fraction of Sun et al.'s (2017) CFL Ma (2h)^2 grad C: a number in "
          "[0, 1], or auto: 1 when the continuity equation sees the shifts (Shifting in continuity, "
          "symplectic integrator, Delta > 0), 1/4 otherwise. Where it does not see them the fluid "
          "loses volume in long violent runs, the more the stronger the shifting (1/10 or less "
          "then; docs/theory.md, Particle shifting). For kernels and h/dp other than Wendland "
          "C2 at 2, the coefficient is rescaled to the same strength relative to the lattice "
          "stiffness, so that smaller h/dp stays stable (run.json: derived/shifting_scale, "
          "shifting_steps_beyond_limit).");
  declare(prm, "Shifting in continuity", "true", Patterns::Bool(), "-",
          "Consistent shifting: the divergence of the continuity equation sees the shift of each "
          "step as a transport velocity (after Sun et al. 2019), so that the density follows the "
          "particle geometry through the shifts and long violent runs keep their volume "
          "(docs/theory.md, Particle shifting). Needs the symplectic integrator and Delta > 0: "
          "with rk4 or plain WCSPH the shifts stay outside the continuity equation (the log says so).");
  declare(prm, "Splash without tension", "true", Patterns::Bool(), "-",
          "Splash whose renormalisation matrix is nearly singular (lambda < 0.001: a lone particle, "
          "a pair, a single file, a clump collapsing to a point) keeps rho >= rho0, so that it "
          "carries no tension and cannot pull itself into a clump that explodes on a wall. Needs "
          "the density gradient (Delta > 0 or particle shifting).");
  declare(prm, "Wall velocity", "no_slip", Patterns::Selection("no_slip|free_slip"), "-",
          "Velocity condition of the dummy-particle walls in the viscous term.");
  declare(prm, "Wall model", "dummy", Patterns::Selection("dummy|ghost"), "-",
          "Tank walls as layers of dummy particles (Adami et al. 2012 pressure, Marrone et al. 2013 "
          "velocity) or as ghost particles mirrored from the fluid across each wall and corner (seed "
          "thesis section 4.2, eqs. 4.1-4.2; moving tanks included). A wavemaker paddle is always dummy.");
  declare(prm, "Wall layers", "0", Patterns::Integer(0, 20), "-",
          "Rows of dummy particles; 0: enough to cover the kernel support.");
  declare(prm, "Neighbour skin", "0.3", Patterns::Double(0, 2), "-",
          "Margin of the neighbour grid as a fraction of the kernel support radius: the particles are re-sorted by cell when the largest fluid displacement plus the largest wall displacement since the last sort may exceed it.");
  declare(prm, "Maximum density deviation", "0.5", Patterns::Double(0.01, 10), "-",
          "A particle with |rho/rho0 - 1| above this stops the run as a density blow-up.");
  prm.enter_subsection("Time stepping");
  declare(prm, "Integrator", "symplectic", Patterns::Selection("symplectic|rk4"), "-",
          "symplectic: second-order drift-kick-drift (one force sweep per step); rk4: classical "
          "Runge-Kutta as in the seed thesis (four).");
  declare(prm, "CFL", "0", Patterns::Double(0, 3), "-",
          "Acoustic CFL number, dt = CFL h/(c0 + |u|max); 0: 0.6 (symplectic) or 1.2 (rk4).");
  declare(prm, "Force CFL", "0.25", Patterns::Double(0, 2), "-", "dt <= Force CFL sqrt(h/|a|max).");
  declare(prm, "Maximum time step", "0.01", Patterns::Double(0), "s", "Upper bound of the adaptive time step.");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Probes");
  declare(prm, "Pressure", "",
          Patterns::Map(Patterns::Anything(), Patterns::List(Patterns::Double(), 2, 4, ","), 0, maxi, ";", ":"),
          "m", "Wall pressure probes separated by ';': 'name: x, z' samples the point, 'name: x0, z0, x1, z1' "
          "averages over a sensor face (segment). The pressure is the kernel-weighted pressure of the fluid "
          "next to the point, extrapolated to it as for a wall particle [Pa].");
  declare(prm, "Pressure wet fraction", "0", Patterns::Double(0, 1), "-",
          "A pressure probe (and each point of a force segment) reads 0, dry, unless the fluid fills at "
          "least this share of the kernel support outside the walls (its wetted fraction, sum over the "
          "fluid of V_j W divided by 1 - the same sum over the wall particles; 1 covered, at a flat wall "
          "and in a corner alike). 0: the probe reads whatever fluid lies within the support, however "
          "little, so that a single splash particle on a dry sensor reads its own pressure (the default; "
          "the validation reports use it).");
  declare(prm, "Pressure reading", "fluid", Patterns::Selection("fluid|membrane"), "-",
          "What a pressure probe (and each point of a force segment) reads where the fluid fills only "
          "part of the kernel support outside the walls. fluid: the fluid's own pressure, extrapolated "
          "over the part it does not fill (normalised by the fluid's sum W, after Oger et al. 2006), so "
          "that one splash particle on a dry sensor reads its own pressure. membrane: the dry part reads "
          "the ambient 0, as on a sensor membrane that the water covers in part: the fluid's pressure "
          "times the wetted fraction (at most 1). Under water the two agree to the kernel's lattice-sum "
          "error (0.2 % in the hydrostatic tank, corners included).");
  declare(prm, "Write wetted fraction", "false", Patterns::Bool(), "-",
          "Write, next to each pressure probe NAME, a column NAME_wet: its wetted fraction, the share of "
          "the kernel support outside the walls that the fluid fills (1 covered, 0 dry; a sensor face "
          "averages its 11 points; at ghost walls the wall is taken as flat). It tells a wetted sensor "
          "from one that splash touches, and lets any wet-fraction threshold be applied to a point probe "
          "afterwards: reading = NAME where NAME_wet >= fraction, else 0.");
  declare(prm, "Gauges", "",
          Patterns::Map(Patterns::Anything(), Patterns::Double(), 0, maxi, ";", ":"), "m",
          "Water-level gauges 'name: x' separated by ';': free-surface elevation z at x [m].");
  declare(prm, "Fronts", "", Patterns::List(Patterns::Anything(), 0, maxi, ","), "-",
          "Names of surge-front probes: largest x of the fluid [m].");
  declare(prm, "Run-up", "",
          Patterns::Map(Patterns::Anything(), Patterns::Double(), 0, maxi, ";", ":"), "m",
          "Run-up gauges 'name: x' separated by ';': the highest fluid particle within 2 dp of x, e.g. at a "
          "wall (z [m]; nan when no fluid is within 2 dp of x).");
  declare(prm, "Forces", "",
          Patterns::Map(Patterns::Anything(), Patterns::List(Patterns::Double(), 4, 4, ","), 0, maxi, ";", ":"),
          "m", "Wall forces 'name: x0, z0, x1, z1' separated by ';': the pressure integrated over the wall "
          "segment, walked with the fluid on the left (columns name_Fx, name_Fz [N/m]).");
  declare(prm, "Paddle pressure", "",
          Patterns::Map(Patterns::Anything(), Patterns::Double(), 0, maxi, ";", ":"), "m",
          "Pressure probes 'name: z' on the wavemaker paddle face, z above the bottom in the paddle's "
          "rest frame [Pa].");
  declare(prm, "Paddle force", "", Patterns::List(Patterns::Anything(), 0, maxi, ","), "-",
          "Names of probes of the force on the wet paddle face (columns name_Fx, name_Fz [N/m]).");
  prm.leave_subsection();

  prm.enter_subsection("Wavemaker");
  declare(prm, "Type", "none", Patterns::Selection("none|piston|flap"), "-",
          "Wavemaker paddle: a plate of dummy particles (the fluid side at Position) moving as a piston "
          "(translation) or a flap (rotation about the hinge; a fixed pedestal below it).");
  declare(prm, "Position", "0.3", Patterns::Double(0), "m",
          "Rest position x0 of the paddle face; the fluid lies at x >= x0, and the room behind the paddle "
          "must hold its stroke and its dummy layers.");
  declare(prm, "Hinge height", "0", Patterns::Double(0), "m", "Flap: hinge height above the bottom.");
  declare(prm, "Water depth", "0", Patterns::Double(0), "m",
          "Still-water depth at the paddle for the transfer function; 0: the top of the fluid at x0.");
  declare(prm, "Signal", "regular",
          Patterns::Selection("regular|sinusoidal|irregular|solitary|formula|time_series"), "-",
          "regular: waves of Wave height and Wave period through the linear transfer function (thesis eq. "
          "3.53), with the second-order correction for Order = 2; "
          "sinusoidal: X = Stroke/2 sin(Angular frequency t); irregular: JONSWAP/Bretschneider sea with "
          "seeded phases; solitary: Goring (1978) paddle motion for a solitary wave of Wave height (thesis "
          "eqs. 4.5-4.6); formula: X(t) from Formula; time_series: X(t) from a CSV file (t, X).");
  declare(prm, "Wave height", "0.1", Patterns::Double(0), "m", "H (regular, solitary) or Hm0 (irregular).");
  declare(prm, "Wave period", "2", Patterns::Double(0), "s", "T (regular) or peak period Tp (irregular).");
  declare_wave_theory_entries(prm);
  declare(prm, "Stroke", "0.2", Patterns::Double(0), "m", "Sinusoidal signal: full stroke S.");
  declare(prm, "Angular frequency", "3.13", Patterns::Double(0), "rad/s", "Sinusoidal signal: omega.");
  declare(prm, "Ramp time", "0", Patterns::Double(0), "s", "Half-cosine ramp of the paddle signal.");
  declare(prm, "Spectrum", "jonswap", Patterns::Selection("jonswap|bretschneider"), "-", "Irregular signal: spectrum.");
  declare(prm, "Peak enhancement", "3.3", Patterns::Double(1, 20), "-", "JONSWAP gamma.");
  declare(prm, "Components", "256", Patterns::Integer(1, 100000), "-", "Irregular signal: number of frequencies.");
  declare(prm, "Seed", "1", Patterns::Integer(0), "-", "Irregular signal: seed of the random phases.");
  declare(prm, "Formula", "0", Patterns::Anything(), "m", "Formula signal: X(t) (muparser, variable t).");
  declare(prm, "Time series file", "", Patterns::Anything(), "-",
          "Time-series signal: CSV file with columns t [s], X [m] (path relative to the case file).");
  prm.leave_subsection();

  prm.enter_subsection("Tank motion");
  declare(prm, "Type", "none", Patterns::Selection("none|sinusoid|random|formula|time_series"), "-",
          "Rigid motion of the whole tank (sloshing): sinusoid: horizontal X = Amplitude sin(Angular frequency "
          "t) (thesis eq. 5.1); random: horizontal X from a Bretschneider spectrum with seeded phases and a "
          "ramp (thesis eqs. 5.3-5.5); formula: Horizontal, Vertical, Rotation as functions of t; time_series: "
          "a CSV file.");
  declare(prm, "Pivot", "0, 0", Patterns::List(Patterns::Double(), 2, 2, ","), "m",
          "Rest position of the point the tank rotates about (and whose displacement the motion gives).");
  declare(prm, "Amplitude", "0.05", Patterns::Double(0), "m", "Sinusoid: amplitude a_h.");
  declare(prm, "Angular frequency", "1", Patterns::Double(0), "rad/s", "Sinusoid: omega_h.");
  declare(prm, "Significant height", "0.05", Patterns::Double(0), "m", "Random: Hs of the displacement spectrum (eq. 5.3).");
  declare(prm, "Peak angular frequency", "1", Patterns::Double(0), "rad/s", "Random: omega_p (eq. 5.3).");
  declare(prm, "Cut-off factor", "5", Patterns::Double(0.1, 100), "-",
          "Random: the spectrum is cut at this multiple of the first natural frequency omega_1 (thesis: 5).");
  declare(prm, "Components", "200", Patterns::Integer(1, 100000), "-", "Random: number of frequencies.");
  declare(prm, "Seed", "1", Patterns::Integer(0), "-", "Random: seed of the random phases.");
  declare(prm, "Ramp time", "0", Patterns::Double(0), "s", "Random: ramp t_r of eq. 5.5.");
  declare(prm, "Horizontal", "0", Patterns::Anything(), "m", "Formula: horizontal displacement X(t).");
  declare(prm, "Vertical", "0", Patterns::Anything(), "m", "Formula: vertical displacement Z(t).");
  declare(prm, "Rotation", "0", Patterns::Anything(), "rad", "Formula: rotation theta(t), counter-clockwise.");
  declare(prm, "Time series file", "", Patterns::Anything(), "-",
          "Time series: CSV file (path relative to the case file), first column t [s].");
  declare(prm, "Time series quantity", "roll_degrees", Patterns::Selection("roll_degrees|roll_radians|horizontal"),
          "-", "Time series: what the second column is: a rotation about the pivot (degrees or radians, "
          "counter-clockwise; use Time series sign = -1 for clockwise data) or a horizontal displacement [m].");
  declare(prm, "Time series sign", "1", Patterns::Double(-1, 1), "-", "Time series: factor on the values (+1 or -1).");
  prm.leave_subsection();

  prm.enter_subsection("Damping zone");
  declare(prm, "Start", "0", Patterns::Double(0), "m", "Where the zone begins (tank frame).");
  declare(prm, "Length", "0", Patterns::Double(0), "m",
          "Length of the zone (about one wavelength); 0: no damping zone. Velocities relax toward rest, "
          "u <- u exp(-nu dt), nu = Strength ((x - Start)/Length)^2.");
  declare(prm, "Strength", "10", Patterns::Double(0), "1/s", "nu at the end of the zone.");
  prm.leave_subsection();
}

namespace {

struct FormulaRegion
{
  std::shared_ptr<dealii::FunctionParser<2>> f;
  bool operator()(double x, double z) const { return f->value(dealii::Point<2>(x, z)) > 0; }
};

std::map<std::string, double> formula_constants(double g)
{
  return {{"pi", M_PI}, {"g", g}};
}

} // namespace

sph::SphConfig read_sph_config(ParameterHandler &prm, const std::string &file, RunSettings &settings)
{
  sph::SphConfig c;
  prm.enter_subsection("Physics");
  c.gravity = prm.get_double("Gravity");
  c.rho0 = prm.get_double("Density");
  c.kinematic_viscosity = prm.get_double("Kinematic viscosity");
  prm.leave_subsection();

  std::string region, velocity;
  prm.enter_subsection("Geometry");
  prm.enter_subsection("Tank");
  c.tank_length = prm.get_double("Length");
  c.tank_height = prm.get_double("Height");
  c.tank_closed_top = prm.get_bool("Closed top");
  prm.leave_subsection();
  prm.enter_subsection("Fluid");
  for (const std::string &b : split(prm.get("Blocks"), ';'))
    {
      const auto v = split(b, ',');
      c.fluid_blocks.push_back({std::stod(v[0]), std::stod(v[1]), std::stod(v[2]), std::stod(v[3])});
    }
  region = trim(prm.get("Region"));
  velocity = trim(prm.get("Initial velocity"));
  c.hydrostatic_initial_pressure = prm.get("Initial pressure") == "hydrostatic";
  prm.leave_subsection();
  prm.leave_subsection();

  double c0 = 0, c0_factor = 10;
  prm.enter_subsection("SPH");
  c.dp = prm.get_double("Particle spacing");
  c.h_over_dp = prm.get_double("Smoothing length ratio");
  c.kernel = sph::kernel_type_from_string(prm.get("Kernel"));
  c0 = prm.get_double("Sound speed");
  c0_factor = prm.get_double("Sound speed factor");
  c.gamma = prm.get_double("Tait exponent");
  c.delta = prm.get_double("Delta");
  c.alpha = prm.get_double("Artificial viscosity");
  c.beta = prm.get_double("Artificial viscosity beta");
  c.xsph_epsilon = prm.get_double("XSPH epsilon");
  c.shifting = prm.get_bool("Particle shifting");
  c.shifting_max = prm.get_double("Maximum shift");
  const std::string strength = trim(prm.get("Shifting strength"));
  c.shifting_in_continuity = prm.get_bool("Shifting in continuity");
  c.splash_without_tension = prm.get_bool("Splash without tension");
  c.wall_condition = prm.get("Wall velocity") == "no_slip" ? sph::WallVelocityCondition::no_slip
                                                             : sph::WallVelocityCondition::free_slip;
  c.wall_layers = prm.get_integer("Wall layers");
  c.wall_model = prm.get("Wall model") == "ghost" ? sph::WallModel::ghost : sph::WallModel::dummy;
  c.skin = prm.get_double("Neighbour skin");
  c.max_density_deviation = prm.get_double("Maximum density deviation");
  prm.enter_subsection("Time stepping");
  c.integrator = prm.get("Integrator") == "rk4" ? sph::TimeIntegrator::rk4 : sph::TimeIntegrator::symplectic;
  c.cfl = prm.get_double("CFL");
  c.cfl_force = prm.get_double("Force CFL");
  c.dt_max = prm.get_double("Maximum time step");
  prm.leave_subsection();
  prm.leave_subsection();
  // A zero bound makes the step zero and the run would never advance.
  if (!(c.dt_max > 0))
    refuse(file, "SPH/Time stepping/Maximum time step", "is " + str(c.dt_max) + " s", "a positive time step");
  if (!(c.cfl_force > 0))
    refuse(file, "SPH/Time stepping/Force CFL", "is " + str(c.cfl_force), "a positive number (about 0.25)");
  // auto: Sun et al.'s full strength where the continuity equation follows the shifts, 1/4
  // where it does not (the stop-14 default; docs/theory.md, "Particle shifting").
  if (strength == "auto")
    {
      c.shifting_strength = c.shifts_in_continuity() ? 1.0 : 0.25;
    }
  else
    {
      std::size_t used = 0;
      double v = -1;
      try { v = std::stod(strength, &used); }
      catch (const std::exception &) { used = 0; }
      if (used != strength.size() || !(v >= 0 && v <= 1))
        refuse(file, "SPH/Shifting strength", "is '" + strength + "'", "auto, or a number in [0, 1]");
      c.shifting_strength = v;
    }

  prm.enter_subsection("Probes");
  std::set<std::string> names{"t", "mass", "kinetic_energy", "potential_energy", "internal_energy", "max_speed", "damping_loss"};
  auto add_probe = [&](const std::string &entry, sph::ProbeSpec p) {
    if (p.name.empty() || p.name.find_first_of(",\"' \t") != std::string::npos)
      refuse(file, "Probes/" + entry, "has a probe named '" + p.name + "'",
             "names without spaces, commas or quotes");
    // The probe's name and the columns it writes (Simulation::probe_names) must all be new.
    std::vector<std::string> columns{p.name};
    if (p.type == sph::ProbeType::force) columns = {p.name, p.name + "_Fx", p.name + "_Fz"};
    if (p.type == sph::ProbeType::pressure && c.probe_write_wetted) columns.push_back(p.name + "_wet");
    for (const std::string &column : columns)
      if (!names.insert(column).second)
        refuse(file, "Probes/" + entry,
               column == p.name ? "repeats the name '" + p.name + "'"
                                : "has a probe '" + p.name + "' whose column '" + column + "' repeats a column name",
               "unique probe names other than t, mass and the energy columns (a force NAME writes NAME_Fx and "
               "NAME_Fz; with Write wetted fraction a pressure probe NAME also writes NAME_wet)");
    c.probes.push_back(p);
  };
  c.probe_write_wetted = prm.get_bool("Write wetted fraction");
  c.probe_wet_fraction = prm.get_double("Pressure wet fraction");
  c.probe_reading = prm.get("Pressure reading") == "membrane" ? sph::SphConfig::PressureReading::membrane
                                                               : sph::SphConfig::PressureReading::fluid;
  for (const std::string &item : split(prm.get("Pressure"), ';'))
    {
      const auto colon = item.find(':');
      const auto xz = split(item.substr(colon + 1), ',');
      sph::ProbeSpec p{trim(item.substr(0, colon)), sph::ProbeType::pressure, std::stod(xz[0]), std::stod(xz[1])};
      if (xz.size() == 3)
        refuse(file, "Probes/Pressure", "gives probe '" + p.name + "' three coordinates",
               "'x, z' (a point) or 'x0, z0, x1, z1' (a sensor face)");
      if (xz.size() == 4)
        {
          p.segment = true;
          p.x1 = std::stod(xz[2]);
          p.z1 = std::stod(xz[3]);
        }
      add_probe("Pressure", p);
    }
  for (const std::string &item : split(prm.get("Gauges"), ';'))
    {
      const auto colon = item.find(':');
      add_probe("Gauges", {trim(item.substr(0, colon)), sph::ProbeType::gauge, std::stod(item.substr(colon + 1)), 0});
    }
  for (const std::string &name : split(prm.get("Fronts"), ','))
    add_probe("Fronts", {name, sph::ProbeType::front, 0, 0});
  for (const std::string &item : split(prm.get("Run-up"), ';'))
    {
      const auto colon = item.find(':');
      add_probe("Run-up", {trim(item.substr(0, colon)), sph::ProbeType::runup, std::stod(item.substr(colon + 1)), 0});
    }
  for (const std::string &item : split(prm.get("Forces"), ';'))
    {
      const auto colon = item.find(':');
      const auto v = split(item.substr(colon + 1), ',');
      sph::ProbeSpec p{trim(item.substr(0, colon)), sph::ProbeType::force, std::stod(v[0]), std::stod(v[1])};
      p.x1 = std::stod(v[2]);
      p.z1 = std::stod(v[3]);
      p.segment = true;
      add_probe("Forces", p);
    }
  std::vector<std::pair<std::string, double>> paddle_pressure;
  for (const std::string &item : split(prm.get("Paddle pressure"), ';'))
    {
      const auto colon = item.find(':');
      paddle_pressure.emplace_back(trim(item.substr(0, colon)), std::stod(item.substr(colon + 1)));
    }
  const auto paddle_force = split(prm.get("Paddle force"), ',');
  prm.leave_subsection();

  // Wavemaker, tank motion, damping zone.
  auto time_formula = [&](const std::string &entry, const std::string &expr) {
    return internal::time_formula(file, entry, expr, c.gravity, settings.end_time);
  };
  auto table = [&](const std::string &entry, const std::string &name) {
    return time_series_table(file, entry, name, settings);
  };
  double fluid_top_at = 0; // top of the fluid, for the default wavemaker depth
  for (const auto &b : c.fluid_blocks) fluid_top_at = std::max(fluid_top_at, b.z1);

  prm.enter_subsection("Wavemaker");
  const std::string wm_type = prm.get("Type");
  std::string wavemaker_signal; // for the motion check below
  if (wm_type != "none")
    {
      auto &wm = c.wavemaker;
      wm.type = wm_type == "piston" ? sph::WavemakerType::piston : sph::WavemakerType::flap;
      wm.x0 = prm.get_double("Position");
      wm.hinge_z = prm.get_double("Hinge height");
      const double depth = prm.get_double("Water depth") > 0 ? prm.get_double("Water depth") : fluid_top_at;
      if (wm.type == sph::WavemakerType::flap && !(wm.hinge_z < depth))
        refuse(file, "Wavemaker/Hinge height", "is " + str(wm.hinge_z) + " m, not below the still-water level (" +
                                                  str(depth) + " m)", "0 <= hinge < water depth");
      const waves::PaddleType paddle =
        wm.type == sph::WavemakerType::piston ? waves::PaddleType::piston : waves::PaddleType::flap;
      const std::string signal = prm.get("Signal");
      wavemaker_signal = signal;
      const double ramp_time = prm.get_double("Ramp time");
      // A zero height, period, stroke or frequency makes no wave (and the generators divide by
      // the periods and frequencies): refused here, with the entry's name, as the FNPT reader does.
      auto positive = [&](const char *entry, const char *unit, const char *what) {
        const double v = prm.get_double(entry);
        if (!(v > 0))
          refuse(file, std::string("Wavemaker/") + entry,
                 "is " + str(v) + " " + unit + " for the " + signal + " signal", std::string("a positive ") + what);
        return v;
      };
      std::shared_ptr<const waves::PaddleMotion> motion;
      if (signal == "regular")
        {
          waves::RegularWaveSpec r;
          r.height = positive("Wave height", "m", "height");
          r.period = positive("Wave period", "s", "period");
          r.depth = depth;
          r.paddle = paddle;
          r.hinge_above_bed = wm.hinge_z;
          const WaveTheoryEntries theory = read_wave_theory_entries(prm);
          r.order = theory.order;
          r.second_order_theory = theory.second_order;
          r.ramp_time = ramp_time;
          r.gravity = c.gravity;
          motion = waves::make_regular_paddle(r);
        }
      else if (signal == "sinusoidal")
        motion = waves::make_sinusoidal_paddle(positive("Stroke", "m", "stroke"),
                                               positive("Angular frequency", "rad/s", "angular frequency"), ramp_time);
      else if (signal == "irregular")
        {
          waves::IrregularWaveSpec r;
          r.spectrum = prm.get("Spectrum") == "jonswap" ? waves::SpectrumType::jonswap : waves::SpectrumType::bretschneider;
          r.significant_height = positive("Wave height", "m", "significant height");
          r.peak_period = positive("Wave period", "s", "peak period");
          r.gamma = prm.get_double("Peak enhancement");
          r.components = prm.get_integer("Components");
          r.seed = static_cast<unsigned>(prm.get_integer("Seed"));
          r.depth = depth;
          r.paddle = paddle;
          r.hinge_above_bed = wm.hinge_z;
          r.ramp_time = ramp_time;
          r.gravity = c.gravity;
          motion = waves::make_irregular_paddle(r);
        }
      else if (signal == "solitary")
        {
          if (wm.type != sph::WavemakerType::piston)
            refuse(file, "Wavemaker/Signal", "is solitary for a flap", "solitary waves with a piston");
          const double H = positive("Wave height", "m", "height");
          check_solitary_height(file, H, depth);
          motion = waves::make_goring_solitary_paddle(H, depth, c.gravity,
                                                      read_wave_theory_entries(prm).solitary);
        }
      else
        {
          // A user signal X(t): formula or time series, wrapped as a paddle motion.
          struct UserPaddle : waves::PaddleMotion
          {
            std::shared_ptr<sph::RigidMotion> m;
            double position(double t) const override { return m->at(t).dx; }
            double velocity(double t) const override { return m->at(t).u; }
            double acceleration(double t) const override { return m->at(t).ax; }
          };
          auto u = std::make_shared<UserPaddle>();
          if (signal == "formula")
            u->m = std::make_shared<sph::FunctionMotion>(time_formula("Wavemaker/Formula", prm.get("Formula")), nullptr, nullptr);
          else
            {
              const CsvTable t = table("Wavemaker/Time series file", prm.get("Time series file"));
              const std::vector<double> zero(t.columns[0].size(), 0.0);
              u->m = std::make_shared<sph::TimeSeriesMotion>(t.columns[0], t.columns[1], zero, zero);
            }
          motion = u;
        }
      if (wm.type == sph::WavemakerType::piston)
        wm.motion = std::make_shared<sph::PistonMotion>(motion);
      else
        wm.motion = std::make_shared<sph::FlapMotion>(motion, depth - wm.hinge_z);
      // Largest excursion of the paddle face over the run (sampled), for the layout check.
      for (int k = 0; k <= 2000; ++k)
        wm.max_excursion = std::max(wm.max_excursion, std::abs(motion->position(settings.end_time * k / 2000)));
    }
  prm.leave_subsection();

  prm.enter_subsection("Tank motion");
  const std::string tm_type = prm.get("Type");
  {
    const auto pv = split(prm.get("Pivot"), ',');
    c.tank_pivot_x = std::stod(pv[0]);
    c.tank_pivot_z = std::stod(pv[1]);
  }
  if (tm_type == "sinusoid")
    {
      const double a = prm.get_double("Amplitude"), w = prm.get_double("Angular frequency");
      if (!(w > 0))
        refuse(file, "Tank motion/Angular frequency", "is " + str(w) + " rad/s",
               "a positive angular frequency for a sinusoid tank motion");
      c.tank_motion = std::make_shared<sph::FunctionMotion>([a, w](double t) { return a * std::sin(w * t); },
                                                           nullptr, nullptr);
    }
  else if (tm_type == "random")
    {
      // Bretschneider displacement spectrum (thesis eq. 5.3) up to the cut-off Factor x omega_1,
      // seeded phases (eq. 5.4), ramp (eq. 5.5).
      const double depth = fluid_top_at, L = c.tank_length;
      const double k1 = M_PI / L, w1 = std::sqrt(c.gravity * k1 * std::tanh(k1 * depth));
      waves::IrregularWaveSpec r;
      r.spectrum = waves::SpectrumType::bretschneider;
      r.significant_height = prm.get_double("Significant height");
      if (!(r.significant_height > 0))
        refuse(file, "Tank motion/Significant height", "is " + str(r.significant_height) + " m",
               "a positive height for the random motion");
      const double wp = prm.get_double("Peak angular frequency");
      if (!(wp > 0)) refuse(file, "Tank motion/Peak angular frequency", "is 0", "a positive frequency");
      r.peak_period = 2 * M_PI / wp;
      r.f_min_over_fp = 0.05;
      r.f_max_over_fp = prm.get_double("Cut-off factor") * w1 / wp;
      r.components = prm.get_integer("Components");
      r.seed = static_cast<unsigned>(prm.get_integer("Seed"));
      const waves::WaveComponents comp = waves::irregular_components(r);
      c.tank_motion = std::make_shared<sph::SpectralTranslation>(comp.frequency, comp.amplitude, comp.phase,
                                                                 prm.get_double("Ramp time"));
    }
  else if (tm_type == "formula")
    c.tank_motion = std::make_shared<sph::FunctionMotion>(time_formula("Tank motion/Horizontal", prm.get("Horizontal")),
                                                         time_formula("Tank motion/Vertical", prm.get("Vertical")),
                                                         time_formula("Tank motion/Rotation", prm.get("Rotation")));
  else if (tm_type == "time_series")
    {
      const CsvTable t = table("Tank motion/Time series file", prm.get("Time series file"));
      const std::string q = prm.get("Time series quantity");
      const double sign = prm.get_double("Time series sign");
      std::vector<double> value = t.columns[1], zero(value.size(), 0.0);
      for (double &v : value) v *= sign * (q == "roll_degrees" ? M_PI / 180.0 : 1.0);
      c.tank_motion = q == "horizontal" ? std::make_shared<sph::TimeSeriesMotion>(t.columns[0], value, zero, zero)
                                        : std::make_shared<sph::TimeSeriesMotion>(t.columns[0], zero, zero, value);
    }
  prm.leave_subsection();
  c.motion_horizon = settings.end_time;

  prm.enter_subsection("Damping zone");
  c.damping.x_start = prm.get_double("Start");
  c.damping.length = prm.get_double("Length");
  c.damping.strength = prm.get_double("Strength");
  prm.leave_subsection();

  // Paddle probes: on the face x0 (paddle rest frame).
  for (const auto &[name, z] : paddle_pressure)
    {
      if (c.wavemaker.type == sph::WavemakerType::none)
        refuse(file, "Probes/Paddle pressure", "is set without a wavemaker", "probes on a paddle of Wavemaker/Type");
      sph::ProbeSpec p{name, sph::ProbeType::pressure, c.wavemaker.x0, z};
      p.frame = sph::ProbeFrame::paddle;
      add_probe("Paddle pressure", p);
    }
  for (const auto &name : paddle_force)
    {
      if (c.wavemaker.type == sph::WavemakerType::none)
        refuse(file, "Probes/Paddle force", "is set without a wavemaker", "probes on a paddle of Wavemaker/Type");
      const double zb = c.wavemaker.type == sph::WavemakerType::flap ? c.wavemaker.hinge_z : 0.0;
      sph::ProbeSpec p{name, sph::ProbeType::force, c.wavemaker.x0, c.tank_height};
      p.x1 = c.wavemaker.x0;
      p.z1 = zb;
      p.segment = true;
      p.frame = sph::ProbeFrame::paddle;
      add_probe("Paddle force", p);
    }

  // Formulas.
  if (!region.empty())
    c.fluid_region = FormulaRegion{parse_formulas<2>(file, "Geometry/Fluid/Region", "x,z", region, {"region"},
                                                     formula_constants(c.gravity),
                                                     "a muparser expression in x and z (constants pi, g)")};
  {
    const auto f = parse_formulas<2>(file, "Geometry/Fluid/Initial velocity", "x,z", velocity, {"u", "w"},
                                     formula_constants(c.gravity),
                                     "'u(x,z); w(x,z)', two muparser expressions separated by ';' (constants pi, g)");
    c.initial_velocity = [f](double x, double z, double &u, double &w) {
      const dealii::Point<2> p(x, z);
      u = f->value(p, 0);
      w = f->value(p, 1);
    };
  }

  // Physical consistency.
  const double L = c.tank_length, H = c.tank_height, eps = 1e-9 * std::max(L, H);
  if (!(L > 0)) refuse(file, "Geometry/Tank/Length", "is " + str(L) + " m", "a positive length");
  if (!(H > 0)) refuse(file, "Geometry/Tank/Height", "is " + str(H) + " m", "a positive height");
  if (!(c.dp > 0)) refuse(file, "SPH/Particle spacing", "is " + str(c.dp) + " m", "a positive spacing");
  double fluid_top = 0, min_depth = 1e300;
  for (std::size_t k = 0; k < c.fluid_blocks.size(); ++k)
    {
      const auto &b = c.fluid_blocks[k];
      const std::string which = "block " + str(k + 1) + " (" + str(b.x0) + ", " + str(b.z0) + ", " +
                                str(b.x1) + ", " + str(b.z1) + ")";
      if (!(b.x1 > b.x0) || !(b.z1 > b.z0))
        refuse(file, "Geometry/Fluid/Blocks", which + " is empty", "x0 < x1 and z0 < z1");
      if (b.x0 < -eps || b.x1 > L + eps || b.z0 < -eps || b.z1 > H + eps)
        refuse(file, "Geometry/Fluid/Blocks", which + " lies outside the tank [0, " + str(L) +
                                                  "] x [0, " + str(H) + "] m",
               "blocks inside Geometry/Tank");
      fluid_top = std::max(fluid_top, b.z1);
      min_depth = std::min(min_depth, std::min(b.z1 - b.z0, b.x1 - b.x0));
      // Each block is filled on its own lattice: where two overlap the water would be there twice.
      for (std::size_t j = 0; j < k; ++j)
        {
          const auto &o = c.fluid_blocks[j];
          if (std::min(b.x1, o.x1) - std::max(b.x0, o.x0) > eps && std::min(b.z1, o.z1) - std::max(b.z0, o.z0) > eps)
            refuse(file, "Geometry/Fluid/Blocks", which + " overlaps block " + str(j + 1),
                   "blocks that do not overlap (they may share an edge)");
        }
    }
  if (!(c.dp < min_depth))
    refuse(file, "SPH/Particle spacing",
           "is " + str(c.dp) + " m, not smaller than the water depth or width of a fluid block (" +
             str(min_depth) + " m)",
           "0 < dp < the smallest block dimension (aim for 20 or more particles across)");
  if (c.support_radius() >= std::min(L, H))
    refuse(file, "SPH/Particle spacing",
           "gives a kernel support radius of " + str(c.support_radius()) +
             " m, not smaller than the tank (" + str(std::min(L, H)) + " m)",
           "support = " + str(sph::kernel_support_factor(c.kernel)) + " x ratio x dp < tank length and height");
  if (c.wavemaker.type != sph::WavemakerType::none)
    {
      const double room = c.wavemaker.x0 - c.wavemaker.max_excursion - c.layers() * c.dp;
      if (!(room > c.dp))
        refuse(file, "Wavemaker/Position", "is " + str(c.wavemaker.x0) + " m: the paddle (stroke +-" +
                                               str(c.wavemaker.max_excursion) + " m, " + str(c.layers()) +
                                               " dummy layers) does not fit in front of the left wall",
               "x0 > largest excursion + layers x dp + dp = " +
                 str(c.wavemaker.max_excursion + (c.layers() + 1) * c.dp) + " m");
      if (!(c.wavemaker.x0 < L))
        refuse(file, "Wavemaker/Position", "is not inside the tank", "0 < x0 < Geometry/Tank/Length");
      for (const auto &b : c.fluid_blocks)
        if (b.x0 < c.wavemaker.x0 - eps)
          refuse(file, "Geometry/Fluid/Blocks", "puts fluid behind the wavemaker face (x0 = " + str(c.wavemaker.x0) + " m)",
                 "blocks with x0 >= Wavemaker/Position");
    }
  if (c.damping.length > 0 && (c.damping.x_start < -eps || c.damping.x_start + c.damping.length > L + eps))
    refuse(file, "Damping zone/Length", "puts the zone outside the tank", "Start >= 0 and Start + Length <= tank length");
  if (c.fluid_region)
    {
      bool any = false;
      for (const auto &b : c.fluid_blocks)
        for (double zz = b.z0 + 0.5 * c.dp; zz < b.z1 && !any; zz += c.dp)
          for (double xx = b.x0 + 0.5 * c.dp; xx < b.x1 && !any; xx += c.dp)
            any = c.fluid_region(xx, zz);
      if (!any)
        refuse(file, "Geometry/Fluid/Region", "leaves no fluid in the blocks",
               "a formula that is > 0 somewhere in Geometry/Fluid/Blocks");
    }
  if (c0 > 0)
    {
      // Below the long-wave speed sqrt(g H) the Tait density of the still water alone departs from
      // rho0 by order one ((rho/rho0)^7 = 1 + 7 g H / c0^2): not weakly compressible (thesis eq. 3.31
      // takes ten times the flow speed). The same floor as Sound speed factor >= 1.
      const double long_wave_speed = std::sqrt(c.gravity * fluid_top);
      if (c0 < long_wave_speed)
        refuse(file, "SPH/Sound speed", "is " + str(c0) + " m/s, below sqrt(g H_fluid) = " + str(long_wave_speed) + " m/s",
               "0 (derived from Sound speed factor) or at least sqrt(g H_fluid); about 10 sqrt(g H_fluid) is usual");
      c.sound_speed = c0;
    }
  else
    {
      c.sound_speed = c0_factor * std::sqrt(c.gravity * fluid_top);
      if (!(c.sound_speed > 0))
        refuse(file, "SPH/Sound speed", "is 0 and cannot be derived (g H_fluid = 0)",
               "a positive Sound speed when gravity or the fluid height is zero");
    }
  // Every rigid motion stays finite over the run with its velocity and acceleration, slower than
  // the sound speed (weak compressibility holds for speeds well below c0; a wall faster than c0
  // compresses the water next to it by order one), and its acceleration leaves a time step that
  // ends the run: the force limit dt <= Force CFL sqrt(h/|a|) (Monaghan 1992; sph/simulation.cc)
  // must allow the run in at most 1e9 steps, as the output intervals must (a sinusoid of 1e300 m
  // has a finite position and acceleration, and gave a NaN in the first step). Refused here,
  // naming the entry that sets the size of the motion.
  {
    const double a_limit = c.smoothing_length() * std::pow(1e9 * c.cfl_force / settings.end_time, 2);
    // `entries`: those that set the motion's size; for a formula motion (`formulas`: the section)
    // the formula of the component that fails. `reach`: the farthest point of the moving body from
    // its pivot, the lever arm of its rotation.
    auto check_motion = [&](const std::string &what, const std::shared_ptr<const sph::RigidMotion> &m,
                            const std::vector<std::string> &entries, const std::string &formulas, double reach) {
      if (!m) return;
      for (int k = 0; k <= 1000; ++k)
        {
          const double t = settings.end_time * k / 1000;
          const sph::RigidState st = m->at(t);
          const double speed = std::hypot(st.u, st.w) + std::abs(st.omega) * reach;
          const double acceleration = std::hypot(st.ax, st.az) + (std::abs(st.alpha) + st.omega * st.omega) * reach;
          auto named = [&](double horizontal, double vertical, double rotation) {
            if (formulas.empty()) return entries;
            auto big = [](double v) { return !std::isfinite(v) ? HUGE_VAL : std::abs(v); };
            const double h = big(horizontal), v = big(vertical), r = big(rotation) * reach;
            return std::vector<std::string>{formulas + (h >= v && h >= r ? "Horizontal" : v >= r ? "Vertical" : "Rotation")};
          };
          // "entry 'A' gives", "entries 'A' and 'B' give"
          auto verb = [](const std::vector<std::string> &entries, const char *stem) {
            return std::string(stem) + (entries.size() == 1 ? "s" : "");
          };
          const std::pair<const char *, double> parts[] = {
            {"displacement", std::hypot(st.dx, st.dz) + std::abs(st.theta)}, {"velocity", speed}, {"acceleration", acceleration}};
          for (const auto &[name, v] : parts)
            if (!std::isfinite(v))
              {
                const auto entries_named = named(st.ax, st.az, st.alpha);
                refuse(file, entries_named,
                       verb(entries_named, "give") + " the " + what + " a " + name + " that is not finite at t = " + str(t) + " s",
                       "a motion whose displacement, velocity and acceleration stay finite from 0 to Time/End time");
              }
          if (speed > c.sound_speed)
            {
              const auto entries_named = named(st.u, st.w, st.omega);
              refuse(file, entries_named,
                     verb(entries_named, "move") + " the " + what + " at " + str(speed) + " m/s at t = " + str(t) +
                       " s, faster than the sound speed c0 = " + str(c.sound_speed) + " m/s",
                     "a motion slower than the sound speed (weak compressibility wants speeds below c0 / 10; raise "
                     "SPH/Sound speed for a fast motion)");
            }
          if (acceleration > a_limit)
            {
              const auto entries_named = named(st.ax, st.az, st.alpha);
              refuse(file, entries_named,
                     verb(entries_named, "give") + " the " + what + " an acceleration of " + str(acceleration) +
                       " m/s^2 at t = " + str(t) + " s: the time step Force CFL sqrt(h/|a|) would need more than 1e9 steps",
                     "accelerations below h (1e9 Force CFL / End time)^2 = " + str(a_limit) + " m/s^2");
            }
        }
    };
    if (c.tank_motion)
      {
        // The tank rotates about the pivot: its farthest corner (of the outer faces of the walls).
        const double w = c.layers() * c.dp, x0 = -w, x1 = c.tank_length + w, z0 = -w, z1 = c.tank_height + w;
        double reach = 0;
        for (const double x : {x0, x1})
          for (const double z : {z0, z1}) reach = std::max(reach, std::hypot(x - c.tank_pivot_x, z - c.tank_pivot_z));
        const std::map<std::string, std::vector<std::string>> size_entries = {
          {"sinusoid", {"Tank motion/Amplitude", "Tank motion/Angular frequency"}},
          {"random", {"Tank motion/Significant height", "Tank motion/Peak angular frequency"}},
          {"time_series", {"Tank motion/Time series file"}},
          {"formula", {}}};
        check_motion(tm_type + " tank motion", c.tank_motion, size_entries.at(tm_type), tm_type == "formula" ? "Tank motion/" : "",
                     reach);
      }
    if (c.wavemaker.type != sph::WavemakerType::none)
      {
        // A piston translates; a flap turns about its hinge, its top at most the tank's height above it.
        const double reach = c.wavemaker.type == sph::WavemakerType::flap ? c.tank_height - c.wavemaker.hinge_z : 0.0;
        const std::map<std::string, std::vector<std::string>> size_entries = {
          {"regular", {"Wavemaker/Wave height", "Wavemaker/Wave period"}},
          {"sinusoidal", {"Wavemaker/Stroke", "Wavemaker/Angular frequency"}},
          {"irregular", {"Wavemaker/Wave height", "Wavemaker/Wave period"}},
          {"solitary", {"Wavemaker/Wave height"}},
          {"formula", {"Wavemaker/Formula"}},
          {"time_series", {"Wavemaker/Time series file"}}};
        check_motion(wavemaker_signal + " paddle", c.wavemaker.motion, size_entries.at(wavemaker_signal), "", reach);
      }
  }
  for (const auto &p : c.probes)
    {
      auto outside = [&](double x, double z) { return x < -eps || x > L + eps || z < -eps || z > H + eps; };
      if (p.type == sph::ProbeType::pressure && (outside(p.x, p.z) || (p.segment && outside(p.x1, p.z1))))
        refuse(file, "Probes/Pressure", "puts probe '" + p.name + "' at (" + str(p.x) + ", " + str(p.z) +
                                         ") m, outside the tank",
               "points in [0, " + str(L) + "] x [0, " + str(H) + "] m (on a wall or in the fluid)");
      if ((p.type == sph::ProbeType::gauge || p.type == sph::ProbeType::runup) && (p.x < -eps || p.x > L + eps))
        refuse(file, p.type == sph::ProbeType::gauge ? "Probes/Gauges" : "Probes/Run-up",
               "puts gauge '" + p.name + "' at x = " + str(p.x) + " m, outside the tank", "x in [0, " + str(L) + "] m");
      if (p.type == sph::ProbeType::force && p.frame == sph::ProbeFrame::tank)
        {
          if (outside(p.x, p.z) || outside(p.x1, p.z1))
            refuse(file, "Probes/Forces", "puts segment '" + p.name + "' from (" + str(p.x) + ", " + str(p.z) + ") to (" +
                                            str(p.x1) + ", " + str(p.z1) + ") m, outside the tank",
                   "end points in [0, " + str(L) + "] x [0, " + str(H) + "] m (on a wall)");
          if (!(std::hypot(p.x1 - p.x, p.z1 - p.z) > eps))
            refuse(file, "Probes/Forces", "gives segment '" + p.name + "' zero length",
                   "'x0, z0, x1, z1' with distinct end points");
        }
    }
  if (c.shifting && c.shifting_in_continuity && !c.shifts_in_continuity())
    settings.notes.push_back(std::string("the continuity equation does not see the particle shifts (SPH/Shifting in "
                                         "continuity needs the symplectic integrator and Delta > 0; here ") +
                             (c.integrator == sph::TimeIntegrator::rk4 ? "the integrator is rk4" : "Delta = 0") +
                             "; shifting strength " + str(c.shifting_strength) + "; docs/theory.md, Particle shifting)");
  return c;
}

} // namespace hyflume::app::internal
