#include "app/fnpt_runner.h"

#include "app/checkpoint.h"
#include "app/progress.h"
#include "app/run_output.h"
#include "app/snapshot_writer.h"
#include "fnpt/breaking_monitor.h"
#include "fnpt/field_output.h"
#include "fnpt/parallel.h"
#include "fnpt/wave_tank.h"
#include "fnpt/wavemaker.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace hyflume::app {

namespace {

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

/// The header of steps.csv.
constexpr const char *steps_header =
    "t,volume,kinetic_energy,potential_energy,max_slope,x_max_slope,crest_ratio,x_crest,crest_speed,sawtooth,min_jacobian";

/// The field snapshots: the quadrilateral patches of the mapped mesh, written with every snapshot.
SnapshotLayout field_layout()
{
  using N = SnapshotLayout::Number;
  return {"fnpt_", "fields.xdmf", "fnpt", "nodes", true,
          {{"phi", N::float64, 1}, {"phi_t", N::float64, 1}, {"velocity", N::float64, 3}, {"pressure", N::float64, 1}}};
}

/// Writes the tank's fields (on a distributed mesh every rank takes part; rank 0 writes).
void write_fields(SnapshotWriter &writer, const fnpt::NumericalWaveTank &tank)
{
  const fnpt::FieldSnapshot f = fnpt::field_snapshot(tank);
  if (!f.complete) return;
  SnapshotFrame s;
  s.time = f.time;
  s.points = f.n_nodes();
  s.cells = f.n_cells();
  s.xz = f.nodes.data();
  s.quads = f.cells.data();
  s.fields = {f.phi.data(), f.phi_t.data(), f.velocity.data(), f.pressure.data()};
  writer.write(s);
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

/// The tank of a case at t = 0, as `run` starts from it and `check` verifies it: refused as bad
/// input (InputError) where it cannot be built or its time step is above the stability limit of
/// its mesh, before any output is written. `lambda_max`: the largest eigenvalue of the discrete
/// DtN operator; `omega_max_dt`: sqrt(g lambda_max) dt.
std::unique_ptr<fnpt::NumericalWaveTank> build_tank(const CaseFile &cf, double &lambda_max, double &omega_max_dt)
{
  const auto &cfg = std::any_cast<const fnpt::FnptConfig &>(cf.solver_config());
  // What the state and its rates at t = 0 are made of, for a failure the case-file reader could
  // not foresee (a tank motion of 1e300 m is finite, its rates are not).
  const std::string initial_state_hint =
    " (the state at t = 0 comes from FNPT/Initial condition, the rates from the Wavemaker and Geometry/Tank motion "
    "entries: check their sizes)";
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
      throw InputError("case file '" + cf.path() + "': the initial state is not valid: " + e.what() + initial_state_hint);
    }
  // The stability bound of this very mesh: the largest eigenvalue of the discrete DtN operator.
  // Its power iteration evaluates the rates, which fail on a set-up that cannot run (a motion of
  // 1e160 m): part of the set-up, so refused as bad input.
  try
    {
      lambda_max = tank->max_dtn_eigenvalue();
    }
  catch (const fnpt::NumericalFailure &e)
    {
      throw InputError("case file '" + cf.path() + "': the initial state is not valid: " + e.what() + initial_state_hint);
    }
  omega_max_dt = std::sqrt(cfg.gravity * lambda_max) * tank->time_step();
  const bool abm4 = cfg.integrator == fnpt::TimeIntegrator::abm4;
  const double omega_dt_bound = fnpt::stable_omega_dt(cfg.integrator);
  if (omega_max_dt > omega_dt_bound)
    throw InputError("case file '" + cf.path() + "': entry 'FNPT/Time stepping/Time step' is " +
                     num(tank->time_step()) + " s, above the " + (abm4 ? "ABM4" : "RK4") +
                     " stability limit of this mesh (omega_max dt = " + num(omega_max_dt) + "); allowed: dt <= " +
                     num(omega_dt_bound / std::sqrt(cfg.gravity * lambda_max)) + " s");
  return tank;
}

} // namespace

std::string check_fnpt_setup(const CaseFile &cf)
{
  double lambda_max = 0, omega_max_dt = 0;
  const auto tank = build_tank(cf, lambda_max, omega_max_dt);
  return "initial state: built, " + std::to_string(tank->n_dofs()) + " unknowns, " +
         std::to_string(tank->n_surface_nodes()) + " surface nodes, time step " + num(tank->time_step()) +
         " s, omega_max dt = " + num(omega_max_dt) + " (stable up to " +
         num(fnpt::stable_omega_dt(tank->config().integrator)) + ")";
}

int run_fnpt_case(const CaseFile &cf, const RunOptions &opt)
{
  // Threads of the stiffness assembly and of deal.II's vector and matrix operations (TBB); the
  // default is all cores (or DEAL_II_NUM_THREADS), as --threads is for the SPH solver.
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
  double lambda_max = 0, omega_max_dt = 0;
  std::unique_ptr<fnpt::NumericalWaveTank> tank = build_tank(cf, lambda_max, omega_max_dt);

  // Every MPI rank runs the same replicated surface and writes the same files: rank 0 writes them
  // to the output folder, the others to a scratch folder removed at the end.
  const int rank = fnpt::mpi_rank();
  const std::string run_dir = !opt.output_directory.empty() ? opt.output_directory
                              : !rs.output_directory.empty() ? rs.output_directory
                                                             : default_run_directory(rs.name);
  // --resume: the checkpoint of the run in the output folder, checked against this case before
  // anything is written (every rank reads it and takes its state).
  fnpt::BreakingMonitor monitor(cfg.monitor, cfg.reference_wave_speed, 1e-3 * cfg.max_depth(),
                                0.25 * cfg.reference_period);
  const std::string parameters_text = cf.parameters_json().dump();
  // The run's sums over its steps (run.json): a resumed run goes on from the checkpoint's.
  double volume0 = 0, energy0 = 0, max_volume_drift = 0, max_crest_ratio = 0, max_slope = 0, max_sawtooth = 0,
         min_jacobian = 1, warned = 0, ranks = fnpt::mpi_size();
  auto for_each_sum = [&](auto &&f) {
    f("run_volume_initial", volume0);
    f("run_energy_initial", energy0);
    f("run_max_volume_drift", max_volume_drift);
    f("run_max_crest_ratio", max_crest_ratio);
    f("run_max_slope", max_slope);
    f("run_max_sawtooth", max_sawtooth);
    f("run_min_jacobian", min_jacobian);
    f("run_warned", warned);
    f("run_mpi_ranks", ranks);
  };
  std::optional<Checkpoint> resumed = checkpoint_to_resume(cf, opt, run_dir);
  std::vector<std::string> notes = rs.notes; // the case's, then the resumed run's
  if (resumed)
    {
      const fnpt::SavedState saved{resumed->arrays, resumed->scalars, resumed->texts};
      try
        {
          tank->restore(saved);
          monitor.restore(saved);
          for_each_sum([&](const char *name, double &v) { v = saved.scalar(name); });
        }
      catch (const std::invalid_argument &e)
        {
          throw checkpoint_misfit(run_dir, e.what());
        }
      // Read only, on every rank alike: a refusal stops them all before anything is written.
      for (std::string &note : check_resume(cf, *resumed, run_dir, probe_names(cfg), tank->time(), {{"steps.csv", steps_header}}))
        notes.push_back(std::move(note));
      if (ranks != fnpt::mpi_size())
        {
          notes.push_back("the checkpoint was written on " + num(ranks) + " MPI rank(s), this run has " +
                          std::to_string(fnpt::mpi_size()) +
                          ": with amg or a distributed mesh it goes on to the solver's tolerance, not bit for bit");
          ranks = fnpt::mpi_size();
        }
    }
  const double t_start = tank->time();
  std::string dir = run_dir;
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
  // A resumed run continues its files in the output folder; the other ranks' scratch files start afresh.
  const bool continue_files = resumed && rank == 0;
  if (!resumed) remove_earlier_run_outputs(dir);
  RunOutput out(dir);
  if (rank > 0)
    {
      out.set_echo(false);
      out.set_scratch(true);
    }
  SnapshotWriter fields(dir, field_layout());

  nlohmann::json run = run_record(cf);
  run["notes"] = notes;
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
  run["outputs"] = {{"probes", "probes.csv"}, {"steps", "steps.csv"}, {"snapshots", fields.layout().index_name},
                    {"log", "log.txt"}};
  if (rs.checkpoint_interval > 0 || resumed) run["outputs"]["checkpoint"] = checkpoint_file_name;
  if (resumed) run["resumed_from"] = {{"time", t_start}, {"checkpoint", checkpoint_file_name}};
  out.write_run_json(run);

  std::ostringstream head;
  head << "hyflume " << program_version() << ": case '" << rs.name << "' (" << cf.path() << "), solver fnpt, "
       << cfg.cells_x << " x " << cfg.cells_z << " Q" << cfg.fe_degree << " cells, " << tank->n_dofs()
       << " dofs, dt = " << tank->time_step() << " s (omega_max dt = " << num(omega_max_dt) << "), output " << dir;
  out.log(head.str());
  for (const std::string &note : notes) out.log("note: " + note);
  if (cfg.tank_motion.enabled) out.log("tank motion " + cfg.tank_motion.description + " (solved in the tank frame)");
  for (const auto &zone : cfg.relaxation) out.log(zone.description);
  if (resumed)
    {
      out.log("resumed from " + (std::filesystem::path(run_dir) / checkpoint_file_name).string() + " at t = " +
              num(t_start) + " s, step " + std::to_string(tank->steps()));
    }

  std::string initial_output_failure;
  // Per-step record of the conserved quantities and the monitor (mass and energy every step).
  const std::string steps_path = (std::filesystem::path(dir) / "steps.csv").string();
  if (continue_files) RunOutput::keep_rows_until(steps_path, t_start);
  std::ofstream steps_csv(steps_path, continue_files ? std::ios::app : std::ios::trunc);
  if (!continue_files) steps_csv << steps_header << '\n';
  auto write_step = [&](const fnpt::MonitorReport &m) {
    const auto e = tank->energy();
    steps_csv << std::setprecision(12) << tank->time() << ',' << tank->volume() << ',' << e.kinetic << ','
              << e.potential << ',' << m.max_slope << ',' << m.x_max_slope << ',' << m.crest_ratio << ',' << m.x_crest
              << ',' << m.crest_speed << ','
              << std::max(m.sawtooth_eta, m.sawtooth_phi) << ',' << m.min_jacobian << '\n';
    steps_csv.flush();
    if (!steps_csv) throw OutputError("cannot write '" + steps_path + "' (is the disk full?)");
  };

  fnpt::MonitorReport report;
  if (continue_files)
    {
      out.continue_probes(probe_names(cfg), t_start);
      fields.continue_series(t_start);
    }
  else if (resumed)
    out.open_probes(probe_names(cfg)); // another rank's scratch copy; no evaluation here, as on rank 0
  else
    {
      report = monitor_step(monitor, *tank);
      volume0 = tank->volume();
      energy0 = tank->energy().total();
      try
        {
          out.open_probes(probe_names(cfg));
          out.write_probes(0.0, probe_values(*tank, report));
          write_step(report);
          if (rs.snapshot_interval > 0) write_output("a field snapshot", [&] { write_fields(fields, *tank); });
        }
      catch (const OutputError &e)
        {
          // The loop stops before its first step, on every rank (a scratch copy's failure aside).
          if (rank == 0) initial_output_failure = e.what();
        }
    }
  const double still_volume = tank->still_water_volume();
  // probes.csv and steps.csv first: their rows up to the checkpoint are on disk before it is. Rank
  // 0 writes the file; every rank takes the tank's checkpoint (it drops the factorisation, which
  // every rank must do alike). A checkpoint that cannot be written is logged, and the run goes on.
  double last_checkpoint = resumed ? t_start : -1;
  auto write_checkpoint_now = [&] {
    fnpt::SavedState state = tank->checkpoint();
    monitor.save(state);
    for_each_sum([&](const char *name, double v) { state.scalars.emplace_back(name, v); });
    if (rank > 0)
      {
        last_checkpoint = tank->time();
        return;
      }
    try
      {
        out.flush_probes();
        steps_csv.flush();
        write_checkpoint(dir, {std::move(state.arrays), std::move(state.scalars), std::move(state.texts),
                               parameters_text, program_version()});
        last_checkpoint = tank->time();
      }
    catch (const std::exception &e)
      {
        out.log("warning: checkpoint at t = " + num(tank->time()) + " s not written: " + e.what());
      }
  };

  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(rs.end_time, out, opt.terminal && rank == 0);
  if (resumed) progress.resumed_at(t_start, tank->steps());
  const double eps = 1e-9 * tank->time_step();
  double next_probe = rs.probe_interval, next_snap = rs.snapshot_interval, next_checkpoint = rs.checkpoint_interval;
  // Resumed: the next probe, snapshot and checkpoint times the stopped run had (the same sums).
  advance_past(next_probe, rs.probe_interval, t_start, eps);
  advance_past(next_snap, rs.snapshot_interval, t_start, eps);
  advance_past(next_checkpoint, rs.checkpoint_interval, t_start, eps);
  std::string status = "ok", message;
  int code = 0;
  nlohmann::json breaking = nullptr;
  std::optional<StopSignals> signals(std::in_place);
  // A write that fails (OutputError) is noted and stops the run after the step, on every rank.
  constexpr int output_failure_flag = 1 << 16; // above any signal number
  int output_failed = initial_output_failure.empty() ? 0 : 1;
  std::string output_message = initial_output_failure;
  auto stop_for_output_failure = [&] {
    status = "failed";
    message = "output failure: " + (output_failed ? output_message : std::string("on another MPI rank"));
    code = 4;
    if (output_failed) std::cerr << "hyflume: " << message << std::endl; // run.json may not be writable either
  };
  auto guarded = [&](auto &&write) {
    try
      {
        write();
      }
    catch (const OutputError &e)
      {
        if (rank > 0) return; // a scratch copy: rank 0 writes the run's output
        if (!output_failed) output_message = e.what();
        output_failed = 1;
      }
  };
  try
    {
      if (fnpt::max_over_ranks(output_failed)) stop_for_output_failure(); // the first rows failed
      while (code == 0 && tank->time() < rs.end_time - 1e-9 * tank->time_step())
        {
          tank->step();
          const double t = tank->time();
          report = monitor_step(monitor, *tank);
          guarded([&] { write_step(report); });
          max_volume_drift = std::max(max_volume_drift, std::abs(tank->volume() - volume0));
          max_crest_ratio = std::max(max_crest_ratio, report.crest_ratio);
          max_slope = std::max(max_slope, report.max_slope);
          max_sawtooth = std::max(max_sawtooth, std::max(report.sawtooth_eta, report.sawtooth_phi));
          min_jacobian = std::min(min_jacobian, report.min_jacobian);
          if (report.status == fnpt::MonitorStatus::warning && warned == 0)
            {
              out.log("warning: " + report.message +
                      " (the first one; steps.csv has the monitor's figures at every step, run.json their extremes)");
              warned = 1;
            }
          const bool stop = report.status == fnpt::MonitorStatus::breaking && cfg.monitor.stop_on_breaking;
          if (t >= next_probe - eps || stop)
            {
              guarded([&] { out.write_probes(t, probe_values(*tank, report)); });
              advance_past(next_probe, rs.probe_interval, t, eps);
            }
          if (rs.snapshot_interval > 0 && (t >= next_snap - eps || stop))
            {
              guarded([&] { write_output("a field snapshot", [&] { write_fields(fields, *tank); }); });
              advance_past(next_snap, rs.snapshot_interval, t, eps);
            }
          if (rs.checkpoint_interval > 0 && t >= next_checkpoint - eps && !stop)
            {
              write_checkpoint_now();
              advance_past(next_checkpoint, rs.checkpoint_interval, t, eps);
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
          // Under mpirun the signal reaches the ranks at different steps, and a rank may fail to
          // write its files alone: all stop after the same step.
          const int state = fnpt::max_over_ranks(signals->caught() + output_failure_flag * output_failed);
          if (state >= output_failure_flag)
            {
              stop_for_output_failure();
              break;
            }
          if (const int sig = state)
            {
              status = "interrupted";
              message = StopSignals::message(sig, t);
              code = 128 + sig;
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

  signals.reset();
  progress.finish(tank->time(), tank->steps());
  // The end, or the interrupt, is a checkpoint too (not a failure or a breaking stop: the last
  // good one stays).
  // A resumed run brings the checkpoint up to its end even without an interval of its own, so that
  // the next --resume does not go back to the old one and drop this part's rows.
  if ((rs.checkpoint_interval > 0 || resumed) && code != 3 && code != 4 && last_checkpoint != tank->time())
    write_checkpoint_now();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto tm = tank->timings();
  const double sim = tank->time(), simulated = sim - t_start;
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
  run["wall_seconds_per_simulated_second"] = simulated > 0 ? wall / simulated : 0.0;
  run["wall_seconds_per_reference_period"] = simulated > 0 ? wall / simulated * cfg.reference_period : 0.0;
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
       << " s wall (" << (simulated > 0 ? wall / simulated : 0) << " s per simulated s; assembly " << num(tm.assembly)
       << " s, factorisation " << num(tm.factorization) << " s, solves " << num(tm.solve) << " s)";
  out.log(tail.str());
  if (!message.empty()) out.log(message);
  return code;
}

} // namespace hyflume::app
