#include "app/sph_runner.h"

#include "app/checkpoint.h"
#include "app/progress.h"
#include "app/run_output.h"
#include "app/snapshot_writer.h"
#include "sph/simulation.h"

#include <omp.h>
#include <sys/resource.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <cmath>
#include <optional>
#include <filesystem>
#include <sstream>

namespace hyflume::app {

namespace {

/// The particle snapshots: a poly-vertex grid of every particle (fluid and wall).
SnapshotLayout particle_layout()
{
  using N = SnapshotLayout::Number;
  return {"particles_", "particles.xdmf", "particles", "position", false,
          {{"velocity", N::float64, 3}, {"pressure", N::float64, 1}, {"density", N::float64, 1}, {"kind", N::int32, 1},
           {"id", N::uint32, 1}}};
}

void write_snapshot(SnapshotWriter &writer, const sph::Simulation &sim)
{
  const auto &ps = sim.particles();
  const std::size_t n = ps.size();
  std::vector<double> xz(2 * n), velocity(3 * n, 0.0);
  std::vector<std::int32_t> kind(n);
  for (std::size_t i = 0; i < n; ++i)
    {
      xz[2 * i] = ps.x[i];
      xz[2 * i + 1] = ps.z[i];
      // Wall particles carry the velocity mirrored for the fluid; show the wall's own.
      const bool fluid = ps.kind[i] == sph::ParticleKind::fluid;
      velocity[3 * i] = fluid ? ps.u[i] : ps.wall_u[i];
      velocity[3 * i + 1] = fluid ? ps.w[i] : ps.wall_w[i];
      kind[i] = static_cast<std::int32_t>(ps.kind[i]);
    }
  SnapshotFrame f;
  f.time = sim.time();
  f.points = n;
  f.xz = xz.data();
  f.fields = {velocity.data(), ps.p.data(), ps.rho.data(), kind.data(), ps.id.data()};
  writer.write(f);
}

/// The particle count before anything is allocated: the fluid lattice of the blocks (an upper
/// bound where a Fluid/Region cuts them) and the wall layers around the tank (and over it with a
/// lid). A run measures about 1.1 kB per particle at its peak (docs/performance.md, "peak memory
/// per particle").
struct MemoryEstimate
{
  double particles = 0, bytes = 0, memory = 0; // memory: this machine's physical memory (0: unknown)
  bool fits() const { return particles <= 4e9 && !(memory > 0 && bytes > memory); }
};

MemoryEstimate estimate_memory(const sph::SphConfig &c)
{
  MemoryEstimate e;
  double fluid_area = 0;
  for (const auto &b : c.fluid_blocks) fluid_area += (b.x1 - b.x0) * (b.z1 - b.z0);
  const double layers = c.layers(), dp = c.dp;
  const double ring = 2 * (c.tank_height + layers * dp) + (c.tank_closed_top ? 2 : 1) * (c.tank_length + 2 * layers * dp);
  e.particles = fluid_area / (dp * dp) + layers * ring / dp;
  e.bytes = 1100.0 * e.particles;
  e.memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  return e;
}

/// "is DP m: the fluid blocks and the tank walls then take ..."
std::string describe_memory(const MemoryEstimate &e, double dp)
{
  std::ostringstream msg;
  msg.precision(3);
  msg << "is " << dp << " m: the fluid blocks and the tank walls then take about " << e.particles
      << " particles, which need about " << e.bytes / (1 << 30) << " GiB; this machine has " << e.memory / (1 << 30)
      << " GiB";
  return msg.str();
}

/// The initial state of a case, as `run` starts from it and `check` verifies it: refused as bad
/// input (InputError) where it cannot be built, before any output is written. A spacing far too
/// fine for this machine is refused before the particles are allocated, not after minutes of
/// swapping.
std::unique_ptr<sph::Simulation> build_simulation(const CaseFile &cf)
{
  const MemoryEstimate need = estimate_memory(cf.sph());
  if (!need.fits())
    throw InputError("case file '" + cf.path() + "': entry 'SPH/Particle spacing' " + describe_memory(need, cf.sph().dp) +
                     "; allowed: a spacing whose particles fit in memory (about 1.1 kB each, at most 4e9 particles)");
  try
    {
      return std::make_unique<sph::Simulation>(cf.sph());
    }
  catch (const std::invalid_argument &e)
    {
      throw InputError("case file '" + cf.path() + "': entry 'Geometry/Fluid': " + e.what());
    }
  catch (const sph::NumericalFailure &e)
    {
      // The reader refuses what it can foresee; this names what the first state is made of.
      throw InputError("case file '" + cf.path() + "': the initial state is not valid: " + e.what() +
                       " (it comes from Geometry/Fluid, SPH/Sound speed and the Tank motion and Wavemaker at t = 0: "
                       "check their sizes)");
    }
}

} // namespace

std::string check_sph_setup(const CaseFile &cf)
{
  // `check` does not refuse a case too big for this machine: it may be prepared for a bigger one.
  const MemoryEstimate need = estimate_memory(cf.sph());
  if (!need.fits())
    return "note: the initial state was not built: SPH/Particle spacing " + describe_memory(need, cf.sph().dp) +
           " (`run` refuses it on this machine)";
  const auto sim = build_simulation(cf);
  const auto &ps = sim->particles();
  std::ostringstream os;
  os.precision(4);
  os << "initial state: built, " << ps.n_fluid << " fluid + " << ps.n_wall << " wall particles, c0 = "
     << sim->config().sound_speed << " m/s, h = " << sim->config().smoothing_length() << " m";
  return os.str();
}

int run_sph_case(const CaseFile &cf, const RunOptions &opt)
{
  const RunSettings &rs = cf.settings();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();

  std::unique_ptr<sph::Simulation> sim = build_simulation(cf);

  const std::string dir = !opt.output_directory.empty() ? opt.output_directory
                          : !rs.output_directory.empty() ? rs.output_directory
                                                         : default_run_directory(rs.name);
  // --resume: the checkpoint of the run in the output folder, checked against this case before
  // anything is written.
  const std::string checkpoint_path = (std::filesystem::path(dir) / checkpoint_file_name).string();
  const std::string parameters_text = cf.parameters_json().dump();
  std::vector<std::string> notes = rs.notes; // the case's, then the resumed run's
  if (const auto ck = checkpoint_to_resume(cf, opt, dir))
    {
      try
        {
          sim->restore({ck->arrays, ck->scalars});
        }
      catch (const std::invalid_argument &e)
        {
          throw checkpoint_misfit(dir, e.what());
        }
      for (std::string &note : check_resume(cf, *ck, dir, sim->probe_names(), sim->time())) notes.push_back(std::move(note));
    }
  const double t_start = sim->time();
  // A resumed run's counters go on from the checkpoint's; its rates are those of this session.
  const sph::RunStatistics at_start = sim->statistics();

  if (!opt.resume) remove_earlier_run_outputs(dir); // before this run writes anything
  RunOutput out(dir);
  SnapshotWriter snapshots(dir, particle_layout());
  const auto &ps = sim->particles();
  const auto &cfg = sim->config();

  nlohmann::json run = run_record(cf);
  run["notes"] = notes;
  run["derived"] = {{"sound_speed", cfg.sound_speed},
                    {"smoothing_length", cfg.smoothing_length()},
                    {"support_radius", cfg.support_radius()},
                    {"wall_layers", cfg.layers()},
                    {"cfl", cfg.effective_cfl()},
                    {"shifting_strength", cfg.shifting ? cfg.shifting_strength : 0.0},
                    {"shifts_in_continuity", cfg.shifts_in_continuity()},
                    {"shifting_scale", sim->scheme().shifting_scale()},
                    // the Mach number above which the shift amplifies the stiffest lattice mode
                    {"shifting_limit_mach", sim->shifting_limit_mach()}};
  run["particles"] = {{"fluid", ps.n_fluid}, {"wall", ps.n_wall}, {"total", ps.size()}};
  run["threads"] = threads;
  run["end_time"] = rs.end_time;
  run["outputs"] = {{"probes", "probes.csv"}, {"snapshots", "particles.xdmf"}, {"log", "log.txt"}};
  if (rs.checkpoint_interval > 0 || opt.resume) run["outputs"]["checkpoint"] = checkpoint_file_name;
  if (opt.resume) run["resumed_from"] = {{"time", t_start}, {"checkpoint", checkpoint_file_name}};
  out.write_run_json(run);

  std::ostringstream head;
  head << "hyflume " << program_version() << ": case '" << rs.name << "' (" << cf.path() << "), solver sph, "
       << ps.n_fluid << " fluid + " << ps.n_wall << " wall particles, c0 = " << cfg.sound_speed
       << " m/s, h = " << cfg.smoothing_length() << " m, " << threads << " thread(s), output " << dir;
  out.log(head.str());
  for (const std::string &note : notes) out.log("note: " + note);

  if (opt.resume)
    {
      out.log("resumed from " + checkpoint_path + " at t = " + std::to_string(t_start) + " s, step " +
              std::to_string(sim->statistics().steps));
      out.continue_probes(sim->probe_names(), t_start);
      snapshots.continue_series(t_start);
    }
  std::string status = "ok", message;
  int code = 0;
  auto stop_for_output_failure = [&](const OutputError &e) {
    status = "failed";
    message = std::string("output failure: ") + e.what();
    code = 4;
    std::cerr << "hyflume: " << message << std::endl; // run.json may not be writable either
  };
  if (!opt.resume)
    try
      {
        out.open_probes(sim->probe_names());
        out.write_probes(0.0, sim->probe_values());
        if (rs.snapshot_interval > 0) write_output("a particle snapshot", [&] { write_snapshot(snapshots, *sim); });
      }
    catch (const OutputError &e)
      {
        stop_for_output_failure(e); // nothing can be written: the run does not start
      }
  // A checkpoint re-sorts the particles (sph::Simulation::checkpoint): taken at fixed simulated
  // times, it leaves a run reproducible, and a run resumed from one continues as this one does.
  double last_checkpoint = opt.resume ? t_start : -1;
  // probes.csv is flushed first: its rows up to the checkpoint are on disk before the checkpoint
  // is (a resumed run keeps those and appends). A checkpoint that cannot be written (disk full)
  // is logged, and the run goes on.
  auto write_checkpoint_now = [&] {
    try
      {
        out.flush_probes();
        sph::SimulationState state = sim->checkpoint();
        write_checkpoint(dir, {std::move(state.arrays), std::move(state.scalars), {}, parameters_text, program_version()});
        last_checkpoint = sim->time();
      }
    catch (const std::exception &e)
      {
        out.log(std::string("warning: checkpoint at t = ") + std::to_string(sim->time()) + " s not written: " + e.what());
      }
  };

  const auto t0 = std::chrono::steady_clock::now();
  double probe_seconds = 0; // evaluating the probes (outside step())
  // The cost of a step over each tenth of the simulated time (run.json "cost_by_tenth"): where a
  // run's time goes as the flow develops (in a dam break the walls cost more as the flow wets
  // them), and how much the machine's speed drifts during a run.
  nlohmann::json cost_by_tenth = nlohmann::json::array();
  sph::RunStatistics tenth_start = sim->statistics();
  double tenth_wall = 0;
  int tenth = 1;
  while (tenth < 10 && tenth * rs.end_time / 10 <= t_start + 1e-12) ++tenth; // resumed: the tenths still to come
  auto close_tenth = [&](double t) {
    const auto &a = sim->statistics();
    const double steps = static_cast<double>(a.steps - tenth_start.steps);
    if (steps <= 0) return;
    const double wall_now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto ms = [&](double now, double before) { return 1e3 * (now - before) / steps; };
    cost_by_tenth.push_back(
        {{"t_end", t}, {"steps", a.steps - tenth_start.steps},
         {"ms_per_step", 1e3 * (wall_now - tenth_wall) / steps},
         {"ms_momentum", ms(a.seconds_forces, tenth_start.seconds_forces)},
         {"ms_continuity", ms(a.seconds_continuity, tenth_start.seconds_continuity)},
         {"ms_walls", ms(a.seconds_walls, tenth_start.seconds_walls)},
         {"ms_neighbour_search", ms(a.seconds_neighbour, tenth_start.seconds_neighbour)},
         {"pairs_per_fluid_particle_step",
          double(a.pair_interactions - tenth_start.pair_interactions) / steps / double(sim->particles().n_fluid)}});
    tenth_start = a;
    tenth_wall = wall_now;
  };
  Progress progress(rs.end_time, out, opt.terminal);
  if (opt.resume) progress.resumed_at(t_start, sim->statistics().steps);
  double next_probe = rs.probe_interval, next_snap = rs.snapshot_interval, next_checkpoint = rs.checkpoint_interval;
  // Resumed: the next probe, snapshot and checkpoint times the stopped run had (the same sums).
  const double eps = 1e-12;
  advance_past(next_probe, rs.probe_interval, t_start, eps);
  advance_past(next_snap, rs.snapshot_interval, t_start, eps);
  advance_past(next_checkpoint, rs.checkpoint_interval, t_start, eps);
  std::optional<StopSignals> signals(std::in_place);
  try
    {
      while (code == 0 && sim->time() < rs.end_time - 1e-12)
        {
          sim->step();
          const double t = sim->time();
          if (t >= next_probe - eps)
            {
              const auto tp = std::chrono::steady_clock::now();
              const auto values = sim->probe_values();
              probe_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
              out.write_probes(t, values);
              advance_past(next_probe, rs.probe_interval, t, eps);
            }
          if (rs.snapshot_interval > 0 && t >= next_snap - eps)
            {
              write_output("a particle snapshot", [&] { write_snapshot(snapshots, *sim); });
              advance_past(next_snap, rs.snapshot_interval, t, eps);
            }
          if (rs.checkpoint_interval > 0 && t >= next_checkpoint - eps)
            {
              write_checkpoint_now();
              advance_past(next_checkpoint, rs.checkpoint_interval, t, eps);
            }
          progress.update(t, sim->statistics().steps);
          if (t >= tenth * rs.end_time / 10 - 1e-12)
            {
              close_tenth(t);
              while (tenth * rs.end_time / 10 <= t + 1e-12) ++tenth;
            }
          if (const int sig = signals->caught())
            {
              status = "interrupted";
              message = StopSignals::message(sig, t);
              code = 128 + sig;
              break;
            }
        }
    }
  catch (const sph::NumericalFailure &e)
    {
      status = "failed";
      message = std::string("numerical failure: ") + e.what();
      code = 3;
    }
  catch (const OutputError &e)
    {
      stop_for_output_failure(e);
    }
  signals.reset();
  progress.finish(sim->time(), sim->statistics().steps);
  if (code != 0 && code != 4 && rs.snapshot_interval > 0)
    {
      try { write_snapshot(snapshots, *sim); } catch (...) {}
    }
  // The end, or the interrupt, is a checkpoint too (not a failure: the last good one stays).
  // After the snapshot: the checkpoint re-sorts the particles.
  // A resumed run brings the checkpoint up to its end even without an interval of its own, so that
  // the next --resume does not go back to the old one and drop this part's rows.
  if ((rs.checkpoint_interval > 0 || opt.resume) && code != 3 && code != 4 && last_checkpoint != sim->time())
    write_checkpoint_now();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto &st = sim->statistics();
  run["status"] = status;
  run["message"] = message;
  run["simulated_time"] = sim->time();
  run["wall_seconds"] = wall;
  const double simulated = sim->time() - t_start;
  run["wall_seconds_per_simulated_second"] = simulated > 0 ? wall / simulated : 0.0;
  run["steps"] = st.steps;
  run["force_evaluations"] = st.force_evaluations;
  run["particle_steps_per_second"] = wall > 0 ? double(st.particle_steps - at_start.particle_steps) / wall : 0.0;
  run["particle_force_evaluations_per_second"] =
      wall > 0 ? double(st.particle_force_evaluations - at_start.particle_force_evaluations) / wall : 0.0;
  run["neighbour_rebuilds"] = st.neighbour_rebuilds;
  run["shifting_steps_beyond_limit"] = st.shifting_beyond_limit;
  run["splash_density_floorings"] = st.splash_floorings;
  run["spilled_particles"] = st.spilled_particles;
  run["spilled_mass"] = st.spilled_mass;
  run["neighbour_search_share"] = st.seconds_total > 0 ? st.seconds_neighbour / st.seconds_total : 0.0;
  run["time_shares"] = {{"neighbour_search", st.seconds_neighbour / std::max(wall, 1e-9)},
                        {"walls", st.seconds_walls / std::max(wall, 1e-9)},
                        {"momentum", st.seconds_forces / std::max(wall, 1e-9)},
                        {"continuity", st.seconds_continuity / std::max(wall, 1e-9)},
                        {"wall_motion_and_damping", st.seconds_motion / std::max(wall, 1e-9)},
                        {"rest_of_step", (st.seconds_total - st.seconds_neighbour - st.seconds_walls -
                                          st.seconds_forces - st.seconds_continuity - st.seconds_motion) /
                                             std::max(wall, 1e-9)},
                        {"probes", probe_seconds / std::max(wall, 1e-9)},
                        {"outside_step", (wall - st.seconds_total) / std::max(wall, 1e-9)}};
  if (sim->statistics().steps > tenth_start.steps) close_tenth(sim->time()); // a run stopped early
  run["cost_by_tenth"] = cost_by_tenth;
  run["snapshots"] = snapshots.count();
  run["pair_interactions"] = st.pair_interactions;
  const double pairs = double(st.pair_interactions - at_start.pair_interactions);
  run["ns_per_interaction"] = pairs > 0 ? 1e9 * (st.seconds_forces + st.seconds_continuity) / pairs : 0.0;
  run["neighbour_list_bytes"] = sim->neighbour_list_bytes();
  {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    run["peak_memory_bytes"] = static_cast<double>(ru.ru_maxrss) * 1024.0;
    run["peak_memory_bytes_per_particle"] = static_cast<double>(ru.ru_maxrss) * 1024.0 / ps.size();
  }
  run["particles_inside_walls"] = sim->particles_inside_walls();
  run["wall_reflections"] = st.wall_reflections;
  out.write_run_json(run);
  std::ostringstream tail;
  tail << (status == "ok" ? "done" : status) << ": t = " << sim->time() << " s, " << st.steps << " steps, "
       << wall << " s wall (" << (simulated > 0 ? wall / simulated : 0) << " s per simulated s), "
       << static_cast<double>(run["particle_steps_per_second"]) / 1e6 << " M particle-steps/s";
  if (st.spilled_particles > 0)
    tail << "; " << st.spilled_particles << " fluid particle(s), " << st.spilled_mass
         << " kg/m, spilled over the rim of the open tank and taken out (run.json: spilled_particles)";
  out.log(tail.str());
  if (!message.empty()) out.log(message);
  return code;
}

} // namespace hyflume::app
