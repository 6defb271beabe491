// hyflume: the command-line program.
//   hyflume run CASE.prm [--set "Section/entry=value"]... [--out DIR] [--threads N] [--resume]
//   hyflume check CASE.prm [--set ...]
//   hyflume list | doc [--solver sph|fnpt] | reference FIELD [...]
// Exit codes: 0 done, 2 bad input (refused before any computation), 3 numerical failure or
// (FNPT) wave breaking detected, 130 / 143 stopped by SIGINT / SIGTERM (outputs closed, a
// checkpoint written if the case asks for them).
#include "app/case_file.h"
#include "app/hdf5_quiet.h"
#include "app/run_output.h"
#include "app/sph_runner.h"
#include "waves/analytic_waves.h"
#include "waves/wavemaker.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#ifndef HYFLUME_CASES_DIR
#define HYFLUME_CASES_DIR "cases"
#endif

namespace fs = std::filesystem;
using namespace hyflume::app;

namespace {

std::string cases_directory()
{
  if (const char *env = std::getenv("HYFLUME_CASES_DIR")) return env;
  return HYFLUME_CASES_DIR;
}

/// A case given by name ("dambreak_zhou") resolves to the bundled case file (also where a folder
/// of that name, a run's output for example, is in the working directory). Neither a file nor a
/// bundled case: refused, with the nearest bundled name.
std::string resolve_case(const std::string &arg)
{
  std::error_code ec;
  const bool a_name = fs::path(arg).parent_path().empty();
  const std::string name = fs::path(arg).extension() == ".prm" ? fs::path(arg).stem().string() : arg;
  const fs::path bundled = fs::path(cases_directory()) / (name + ".prm");
  if (fs::exists(arg, ec) && !(fs::is_directory(arg, ec) && a_name && fs::exists(bundled, ec))) return arg;
  if (!a_name) // a path, not a name: no bundled case stands in for it
    throw InputError("case file '" + arg + "' does not exist or is not a file");
  if (fs::exists(bundled, ec)) return bundled.string();
  std::vector<std::string> names;
  for (const auto &e : fs::directory_iterator(cases_directory(), ec))
    if (e.path().extension() == ".prm") names.push_back(e.path().stem().string());
  throw InputError("case file '" + arg + "' does not exist, and no bundled case is named '" + name + "'" +
                   did_you_mean(name, names) + " (`hyflume list` lists the bundled cases)");
}

std::vector<Override> parse_overrides(const std::vector<std::string> &sets)
{
  std::vector<Override> o;
  for (const auto &s : sets) o.push_back(parse_override(s));
  return o;
}

} // namespace

namespace {
/// Ends the program with `code` without the exit handlers, after a write failed or a damaged
/// checkpoint was read (hdf5_left_unclean, app/hdf5_quiet.h): HDF5 (1.10) would crash or loop in
/// its exit handler. Every file of the run is closed by then (MPI is finalised by its
/// at_quick_exit handler).
[[noreturn]] void exit_without_handlers(int code)
{
  std::cout.flush();
  std::cerr.flush();
  std::quick_exit(code);
}
} // namespace

int main(int argc, char **argv)
{
  CLI::App app{"hyflume " + program_version() +
               ": numerical wave flume with a delta-SPH and an FNPT (deal.II) solver, each standalone in this version"};
  app.set_version_flag("--version", program_version());
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;

  auto *run = app.add_subcommand("run", "Run a case and write its outputs");
  run->add_option("case", case_path, "Case file (.prm) or the name of a bundled case")->required();
  run->add_option("--set", sets, "Override an entry: \"Section/Subsection/entry=value\" (repeatable; one value each)")
    ->allow_extra_args(false);
  run->add_option("--out", out_dir, "Output folder (default: Output/Directory, else runs/<name>-<time>)");
  bool resume = false;
  run->add_flag("--resume", resume,
                "Continue the run in the output folder from its checkpoint.h5 (same case and --set, "
                "a later Time/End time allowed); its probes.csv, snapshots and log are continued");
  run->add_option("--threads", threads, "threads: OpenMP for SPH, TBB (assembly, vector operations) for FNPT (default: all cores)")->check(CLI::Range(1, 1024));

  auto *check = app.add_subcommand("check", "Validate a case and print every resolved parameter");
  check->add_option("case", case_path, "Case file (.prm) or the name of a bundled case")->required();
  check->add_option("--set", sets, "Override an entry: \"Section/Subsection/entry=value\" (repeatable; one value each)")
    ->allow_extra_args(false);

  auto *list = app.add_subcommand("list", "List the bundled cases");

  // Analytic references from waves/ as CSV time series at a point.
  std::string ref_field;
  double ref_L = 2, ref_d = 1, ref_a = 0.05, ref_omega = 1, ref_H = 0.1, ref_T = 2, ref_x = 0, ref_z = 0,
         ref_x0 = 0, ref_tend = 10, ref_dt = 0.01;
  int ref_modes = 50, ref_mode = 1;
  auto *ref = app.add_subcommand("reference", "Print an analytic wave field at a point as CSV (t, eta, u, w, p)");
  ref->option_defaults()->always_capture_default(); // --help shows each option's default
  ref->add_option("field", ref_field, "sloshing | standing | airy | stokes2 | solitary")->required()
    ->check(CLI::IsMember({"sloshing", "standing", "airy", "stokes2", "solitary"}));
  ref->add_option("--length", ref_L, "tank length L [m] (sloshing, standing)");
  ref->add_option("--depth", ref_d, "still-water depth d [m]");
  ref->add_option("--amplitude", ref_a, "tank-motion amplitude (sloshing) or wave amplitude (standing) [m]");
  ref->add_option("--omega", ref_omega, "tank-motion angular frequency [rad/s] (sloshing)");
  ref->add_option("--modes", ref_modes, "modes of the sloshing series");
  ref->add_option("--mode", ref_mode, "standing-wave mode");
  ref->add_option("--height", ref_H, "wave height H [m] (airy, stokes2, solitary)");
  ref->add_option("--period", ref_T, "wave period T [s] (airy, stokes2)");
  ref->add_option("--x0", ref_x0, "initial crest position [m] (solitary)");
  ref->add_option("--x", ref_x, "x of the point [m] (tank frame from the left wall for sloshing/standing)");
  ref->add_option("--z", ref_z, "z of the point above the still-water level [m] (for u, w, p)");
  ref->add_option("--t-end", ref_tend, "end time [s]");
  ref->add_option("--dt", ref_dt, "time step of the table [s]")->check(CLI::PositiveNumber);

  std::string doc_solver = "sph";
  auto *doc = app.add_subcommand("doc", "Print the case-file reference of a solver (Markdown)");
  doc->add_option("--solver", doc_solver, "Solver whose sections to describe: sph (the default) or fnpt");

  try
    {
      app.parse(argc, argv);
    }
  catch (const CLI::ParseError &e)
    {
      const int code = app.exit(e);
      return code == 0 ? 0 : 2;
    }

  std::string path; // the case file, once resolved (for the messages of its refusal)
  try
    {
      if (*list)
        {
          std::vector<fs::path> files;
          if (fs::is_directory(cases_directory()))
            for (const auto &e : fs::directory_iterator(cases_directory()))
              if (e.path().extension() == ".prm") files.push_back(e.path());
          std::sort(files.begin(), files.end());
          std::cout << "bundled cases in " << cases_directory() << ":\n";
          for (const auto &f : files)
            {
              const auto [name, description] = CaseFile::summary(f.string());
              std::cout << "  " << f.stem().string();
              for (std::size_t k = f.stem().string().size(); k < 26; ++k) std::cout << ' ';
              std::cout << description << '\n';
            }
          return 0;
        }
      if (*ref)
        {
          std::unique_ptr<hyflume::waves::WaveField> f;
          if (!(ref_tend >= 0) || !(ref_tend / ref_dt <= 1e8))
            {
              std::ostringstream msg;
              msg << "hyflume reference: --t-end " << ref_tend << " with --dt " << ref_dt
                  << "; allowed: 0 <= t-end, at most 1e8 rows (t-end / dt)";
              throw InputError(msg.str());
            }
          try
            {
              if (ref_field == "sloshing")
                f = std::make_unique<hyflume::waves::LinearSloshingTank>(ref_a, ref_omega, ref_L, ref_d, ref_modes);
              else if (ref_field == "standing")
                f = std::make_unique<hyflume::waves::LinearStandingWave>(ref_a, ref_mode, ref_L, ref_d);
              else if (ref_field == "airy")
                f = std::make_unique<hyflume::waves::AiryWave>(ref_H, ref_T, ref_d);
              else if (ref_field == "stokes2")
                f = std::make_unique<hyflume::waves::StokesSecondOrderWave>(ref_H, ref_T, ref_d);
              else
                {
                  if (ref_H > hyflume::waves::max_solitary_height_over_depth * ref_d)
                    {
                      std::ostringstream msg;
                      msg << "hyflume reference solitary: --height " << ref_H << " m over --depth " << ref_d
                          << " m; allowed: 0 < height <= 0.6 x depth (the range of the weakly nonlinear "
                             "solitary-wave theory)";
                      throw InputError(msg.str());
                    }
                  f = std::make_unique<hyflume::waves::SolitaryWave>(ref_H, ref_d, ref_x0);
                }
            }
          catch (const std::invalid_argument &e)
            {
              // The wave theories check their own parameters (positive lengths, a mode >= 1, ...).
              throw InputError("hyflume reference " + ref_field + ": " + e.what());
            }
          std::cout << "t,eta,u,w,p\n";
          std::cout.precision(10);
          const long n = static_cast<long>(std::floor(ref_tend / ref_dt + 1e-9));
          for (long k = 0; k <= n; ++k)
            {
              const double t = k * ref_dt;
              const auto s = f->sample(ref_x, ref_z, t);
              // + 0.0 turns a negative zero (printed "-0") into 0.
              std::cout << t << ',' << f->elevation(ref_x, t) + 0.0 << ',' << s.u + 0.0 << ',' << s.w + 0.0 << ','
                        << s.p + 0.0 << '\n';
            }
          return 0;
        }
      if (*doc)
        {
          std::cout << CaseFile::reference_markdown(doc_solver);
          return 0;
        }
      path = resolve_case(case_path);
      const CaseFile cf = CaseFile::load(path, parse_overrides(sets));
      if (*check)
        {
          // The initial state too, so that a case `check` calls valid is not refused by `run`
          // (built first: a refused case prints only the refusal).
          const std::string initial_state = check_case_setup(cf);
          std::cout << cf.describe();
          for (const std::string &note : cf.settings().notes) std::cout << "note: " << note << '\n';
          std::cout << initial_state << '\n';
          std::cout << "ok: " << path << " is a valid case\n";
          return 0;
        }
      RunOptions opt;
      opt.output_directory = out_dir;
      opt.threads = threads;
      opt.resume = resume;
      opt.terminal = isatty(STDOUT_FILENO);
      const int code = run_case(cf, opt);
      // The runner has logged the reason (a numerical failure, or breaking detected by the FNPT
      // tank); run.json holds it in "message".
      if (code == 3) std::cerr << "hyflume: the run stopped early (see the message in run.json)\n";
      if (code == 4 || hyflume::app::hdf5_left_unclean) exit_without_handlers(code);
      return code;
    }
  catch (const InputError &e)
    {
      // Where the refused value came from: a --set, or the line of the case file that set it (in
      // the case file's checks and the runners' alike).
      const std::string msg = path.empty() ? std::string(e.what()) : locate_refusal(e.what(), path, sets);
      std::cerr << "hyflume: error: " << msg << std::endl;
      if (hyflume::app::hdf5_left_unclean) exit_without_handlers(2); // a damaged checkpoint
      return 2;
    }
  catch (const OutputError &e)
    {
      // The run could not write its output (run.json keeps its last complete state).
      std::cerr << "hyflume: error: output failure: " << e.what() << std::endl;
      exit_without_handlers(4);
    }
  catch (const std::bad_alloc &)
    {
      std::cerr << "hyflume: error: out of memory (a finer particle spacing or mesh than this machine holds?)"
                << std::endl;
      return 4;
    }
  catch (const std::filesystem::filesystem_error &e)
    {
      // Typically a path the user may not read or write, or a symbolic-link loop.
      std::cerr << "hyflume: error: " << e.what() << std::endl;
      return 2;
    }
  catch (const std::exception &e)
    {
      std::cerr << "hyflume: internal error: " << e.what() << std::endl;
      return 1;
    }
}
