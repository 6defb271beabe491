#include "app/fnpt_runner.h"

#include "app/progress.h"
#include "app/run_output.h"
#include "fnpt/breaking_monitor.h"
#include "fnpt/field_output.h"
#include "fnpt/parallel.h"
#include "fnpt/wave_tank.h"
#include "fnpt/wavemaker.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace hyflume::app {

namespace {

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_fnpt_interrupt(int) { interrupted = 1; }

std::string num(double v)
{
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// The probe columns: monitor quantities, then gauges, pressure and velocity probes.
std::vector<std::string> probe_names(const fnpt::FnptConfig &c)
{
  std::vector<std::string> n = {"volume",    "kinetic_energy", "potential_energy", "paddle_x",
                                "max_slope", "crest_ratio",    "sawtooth",         "min_jacobian"};
  for (const auto &g : c.gauges) n.push_back(g.name);
  for (const auto &p : c.pressure) n.push_back(p.name);
  for (const auto &p : c.velocity)
    {
      n.push_back(p.name + "_u");
      n.push_back(p.name + "_w");
    }
  return n;
}

std::vector<double> probe_values(const fnpt::NumericalWaveTank &tank, const fnpt::MonitorReport &m)
{
  const auto &c = tank.config();
  const auto e = tank.energy();
  std::vector<double> v = {tank.volume(), e.kinetic,     e.potential,
                           tank.paddle_position(), m.max_slope, m.crest_ratio,
                           std::max(m.sawtooth_eta, m.sawtooth_phi), m.min_jacobian};
  for (const auto &g : c.gauges) v.push_back(tank.elevation(g.x));
  for (const auto &p : c.pressure) v.push_back(tank.sample(p.x, p.z).field.p);
  for (const auto &p : c.velocity)
    {
      const auto s = tank.sample(p.x, p.z);
      v.push_back(s.field.u);
      v.push_back(s.field.w);
    }
  return v;
}

fnpt::MonitorReport monitor_step(fnpt::BreakingMonitor &mon, const fnpt::NumericalWaveTank &tank)
{
  fnpt::SurfaceView s;
  s.time = tank.time();
  s.x = &tank.x();
  s.eta = &tank.eta();
  s.eta_x = &tank.eta_x();
  s.u = &tank.surface_u();
  s.phis = &tank.surface_potential();
  s.min_jacobian = tank.min_jacobian(s.x_min_jacobian);
  return mon.update(s);
}

} // namespace

int run_fnpt_case(const CaseFile &cf, const RunOptions &opt)
{
  // Threads of the stiffness assembly and of deal.II's vector and matrix operations (TBB); the
  // default is all cores (or DEAL_II_NUM_THREADS), as --threads is for the SPH solver.
  if (opt.resume)
    throw InputError("case file '" + cf.path() + "': --resume continues SPH runs only (Case/Solver is " +
                     cf.settings().solver + ")");
  if (opt.threads > 0) fnpt::set_thread_limit(opt.threads);
  const RunSettings &rs = cf.settings();
  const auto &cfg = std::any_cast<const fnpt::FnptConfig &>(cf.solver_config());

  // Under mpirun the serial UMFPACK cannot run (OpenMPI and MPICH/PMI set these).
  for (const char *v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char *n = std::getenv(v); n && std::atoi(n) > 1 &&
        (cfg.linear_solver == fnpt::LinearSolverType::umfpack || cfg.linear_solver == fnpt::LinearSolverType::cholmod))
      throw InputError("case file '" + cf.path() + "': entry 'FNPT/Mesh/Linear solver' is a serial solver in a run on " +
                       std::string(n) + " MPI ranks; allowed with mpirun: mumps or amg");

  // Set-up first: a refused set-up leaves no output folder behind.
  std::unique_ptr<fnpt::NumericalWaveTank> tank;
  try
    {
      auto paddle = fnpt::make_paddle_motion(cfg.wavemaker, cfg.depth_at(0.0), cfg.gravity);
      tank = std::make_unique<fnpt::NumericalWaveTank>(cfg, paddle);
    }
  catch (const std::invalid_argument &e)
    {
      throw InputError("case file '" + cf.path() + "': entry 'Wavemaker': " + e.what());
    }
  catch (const fnpt::NumericalFailure &e)
    {
      throw InputError("case file '" + cf.path() + "': the initial state is not valid: " + e.what());
    }
  // The stability bound of this very mesh: the largest eigenvalue of the discrete DtN operator.
  const double lambda_max = tank->max_dtn_eigenvalue();
  const double omega_max_dt = std::sqrt(cfg.gravity * lambda_max) * tank->time_step();
  const bool abm4 = cfg.integrator == fnpt::TimeIntegrator::abm4;
  const double omega_dt_bound = fnpt::stable_omega_dt(cfg.integrator);
  if (omega_max_dt > omega_dt_bound)
    throw InputError("case file '" + cf.path() + "': entry 'FNPT/Time stepping/Time step' is " +
                     num(tank->time_step()) + " s, above the " + (abm4 ? "ABM4" : "RK4") +
                     " stability limit of this mesh (omega_max dt = " + num(omega_max_dt) + "); allowed: dt <= " +
                     num(omega_dt_bound / std::sqrt(cfg.gravity * lambda_max)) + " s");

  // Every MPI rank runs the same replicated surface and writes the same files: rank 0 writes them
  // to the output folder, the others to a scratch folder removed at the end.
  const int rank = fnpt::mpi_rank();
  std::string dir = !opt.output_directory.empty() ? opt.output_directory
                    : !rs.output_directory.empty() ? rs.output_directory
                                                   : default_run_directory(rs.name);
  if (rank > 0)
    dir = (std::filesystem::temp_directory_path() /
           ("hyflume-" + std::to_string(::getpid()) + "-rank" + std::to_string(rank))).string();
  struct ScratchRemover
  {
    std::string path;
    ~ScratchRemover()
    {
      std::error_code ec;
      if (!path.empty()) std::filesystem::remove_all(path, ec);
    }
  } scratch{rank > 0 ? dir : std::string()};
  RunOutput out(dir);
  if (rank > 0) out.set_echo(false);
  fnpt::FieldWriter fields(dir);

  nlohmann::json run = run_record(cf);
  run["derived"] = {{"time_step", tank->time_step()},
                    {"reference_period", cfg.reference_period},
                    {"reference_wave_speed", cfg.reference_wave_speed},
                    {"surface_node_spacing", cfg.length / (cfg.cells_x * cfg.fe_degree)},
                    {"max_dtn_eigenvalue", lambda_max},
                    {"omega_max_dt", omega_max_dt},
                    {"damping_zone_start", cfg.damping.enabled ? cfg.damping.start : cfg.length}};
  run["threads"] = fnpt::thread_count();
  run["mpi_ranks"] = fnpt::mpi_size();
  run["mesh"] = {{"cells", tank->n_cells()},
                 {"cells_x", cfg.cells_x},
                 {"cells_z", cfg.cells_z},
                 {"degree", cfg.fe_degree},
                 {"dofs", tank->n_dofs()},
                 {"surface_nodes", tank->n_surface_nodes()},
                 {"triangulation", cfg.distributed_mesh ? "distributed" : "replicated"},
                 {"owned_cells_per_rank", tank->owned_cells_per_rank()},
                 {"held_cells_per_rank", tank->held_cells_per_rank()}};
  run["end_time"] = rs.end_time;
  run["outputs"] = {{"probes", "probes.csv"}, {"steps", "steps.csv"}, {"snapshots", fnpt::FieldWriter::index_name},
                    {"log", "log.txt"}};
  out.write_run_json(run);

  std::ostringstream head;
  head << "hyflume " << program_version() << ": case '" << rs.name << "' (" << cf.path() << "), solver fnpt, "
       << cfg.cells_x << " x " << cfg.cells_z << " Q" << cfg.fe_degree << " cells, " << tank->n_dofs()
       << " dofs, dt = " << tank->time_step() << " s (omega_max dt = " << num(omega_max_dt) << "), output " << dir;
  out.log(head.str());
  if (cfg.tank_motion.enabled) out.log("tank motion " + cfg.tank_motion.description + " (solved in the tank frame)");
  for (const auto &zone : cfg.relaxation) out.log(zone.description);

  // Per-step record of the conserved quantities and the monitor (mass and energy every step).
  std::ofstream steps_csv(std::filesystem::path(dir) / "steps.csv");
  steps_csv << "t,volume,kinetic_energy,potential_energy,max_slope,x_max_slope,crest_ratio,x_crest,crest_speed,sawtooth,min_jacobian\n";
  auto write_step = [&](const fnpt::MonitorReport &m) {
    const auto e = tank->energy();
    steps_csv << std::setprecision(12) << tank->time() << ',' << tank->volume() << ',' << e.kinetic << ','
              << e.potential << ',' << m.max_slope << ',' << m.x_max_slope << ',' << m.crest_ratio << ',' << m.x_crest
              << ',' << m.crest_speed << ','
              << std::max(m.sawtooth_eta, m.sawtooth_phi) << ',' << m.min_jacobian << '\n';
    steps_csv.flush();
  };

  const double h0 = cfg.max_depth();
  fnpt::BreakingMonitor monitor(cfg.monitor, cfg.reference_wave_speed, 1e-3 * h0, 0.25 * cfg.reference_period);
  fnpt::MonitorReport report = monitor_step(monitor, *tank);
  out.open_probes(probe_names(cfg));
  out.write_probes(0.0, probe_values(*tank, report));
  write_step(report);
  if (rs.snapshot_interval > 0) fields.write(*tank);
  const double volume0 = tank->volume(), energy0 = tank->energy().total();
  const double still_volume = tank->still_water_volume();
  double max_volume_drift = 0, max_crest_ratio = 0, max_slope = 0, max_sawtooth = 0, min_jacobian = 1;

  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(rs.end_time, out, opt.terminal && rank == 0);
  double next_probe = rs.probe_interval, next_snap = rs.snapshot_interval;
  std::string status = "ok", message;
  int code = 0;
  nlohmann::json breaking = nullptr;
  bool warned = false;
  interrupted = 0;
  auto previous = std::signal(SIGINT, on_fnpt_interrupt);
  try
    {
      while (tank->time() < rs.end_time - 1e-9 * tank->time_step())
        {
          tank->step();
          const double t = tank->time();
          report = monitor_step(monitor, *tank);
          write_step(report);
          max_volume_drift = std::max(max_volume_drift, std::abs(tank->volume() - volume0));
          max_crest_ratio = std::max(max_crest_ratio, report.crest_ratio);
          max_slope = std::max(max_slope, report.max_slope);
          max_sawtooth = std::max(max_sawtooth, std::max(report.sawtooth_eta, report.sawtooth_phi));
          min_jacobian = std::min(min_jacobian, report.min_jacobian);
          if (report.status == fnpt::MonitorStatus::warning && !warned)
            {
              out.log("warning: " + report.message + " (further warnings are in run.json)");
              warned = true;
            }
          const bool stop = report.status == fnpt::MonitorStatus::breaking && cfg.monitor.stop_on_breaking;
          if (t >= next_probe - 1e-9 * tank->time_step() || stop)
            {
              out.write_probes(t, probe_values(*tank, report));
              while (next_probe <= t + 1e-9 * tank->time_step()) next_probe += rs.probe_interval;
            }
          if (rs.snapshot_interval > 0 && (t >= next_snap - 1e-9 * tank->time_step() || stop))
            {
              fields.write(*tank);
              while (next_snap <= t + 1e-9 * tank->time_step()) next_snap += rs.snapshot_interval;
            }
          progress.update(t, tank->steps());
          if (stop)
            {
              status = "failed";
              message = report.message + " (step " + std::to_string(tank->steps()) + ")";
              breaking = {{"time", report.time},
                          {"step", tank->steps()},
                          {"x", report.x},
                          {"criterion", report.criterion},
                          {"value", report.value},
                          {"crest_speed", report.crest_speed}};
              code = 3;
              break;
            }
          if (interrupted)
            {
              status = "interrupted";
              message = "interrupted by the user at t = " + num(t) + " s";
              code = 130;
              break;
            }
        }
    }
  catch (const fnpt::NumericalFailure &e)
    {
      status = "failed";
      message = std::string("numerical failure: ") + e.what();
      run["failure"] = {{"time", e.time}, {"step", e.step}, {"x", e.x}};
      code = 3;
    }
  std::signal(SIGINT, previous);
  progress.finish(tank->time(), tank->steps());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto tm = tank->timings();
  const double sim = tank->time();
  double energy_drift = 0;
  try
    {
      energy_drift = energy0 > 0 ? tank->energy().total() / energy0 - 1.0 : 0.0;
    }
  catch (const fnpt::NumericalFailure &)
    {
    }
  run["status"] = status;
  run["message"] = message;
  run["breaking"] = breaking;
  run["simulated_time"] = sim;
  run["wall_seconds"] = wall;
  run["wall_seconds_per_simulated_second"] = sim > 0 ? wall / sim : 0.0;
  run["wall_seconds_per_reference_period"] = sim > 0 ? wall / sim * cfg.reference_period : 0.0;
  run["steps"] = tank->steps();
  run["dofs"] = tank->n_dofs();
  run["timings"] = {{"assembly", tm.assembly},
                    {"factorization", tm.factorization},
                    {"solve", tm.solve},
                    {"rest_of_rates", tm.total_rhs - tm.assembly - tm.factorization - tm.solve},
                    {"outside_rates", wall - tm.total_rhs},
                    {"factorizations", tm.factorizations},
                    {"cg_solves", tm.cg_solves},
                    {"cg_iterations", tm.cg_iterations},
                    {"solves", tm.solves}};
  run["conservation"] = {{"volume_initial", volume0},
                         {"still_water_volume", still_volume},
                         {"max_volume_drift_relative_to_still_water", max_volume_drift / still_volume},
                         {"energy_initial", energy0},
                         {"energy_drift_relative", energy_drift}};
  run["monitor"] = {{"max_crest_ratio", max_crest_ratio},
                    {"max_slope", max_slope},
                    {"max_sawtooth", max_sawtooth},
                    {"min_jacobian", min_jacobian},
                    {"first_warning", monitor.first_warning().message}};
  run["snapshots"] = fields.count();
  out.write_run_json(run);
  std::ostringstream tail;
  tail << (status == "ok" ? "done" : status) << ": t = " << sim << " s, " << tank->steps() << " steps, " << wall
       << " s wall (" << (sim > 0 ? wall / sim : 0) << " s per simulated s; assembly " << num(tm.assembly)
       << " s, factorisation " << num(tm.factorization) << " s, solves " << num(tm.solve) << " s)";
  out.log(tail.str());
  if (!message.empty()) out.log(message);
  return code;
}

} // namespace hyflume::app
