// Interleaved A/B timing of the SPH sweeps on one frozen state of the Zhou dam break.
//
// The VM this project is measured on changes speed by 10-20 % from one minute to the next
// (docs/performance.md), more than most changes to a sweep gain, so whole runs side by side
// (scripts/bench_side_by_side.py) cannot resolve a few per cent. This program freezes one state
// of the dam break (run to --at seconds), prepares it once for each variant, and then times the
// variants' sweeps in turn, many times over, so that every variant sees the same spells of the
// machine; it reports the fastest and the median of each. Variants: the neighbour grid's reach
// (cells of R (1 + skin) / reach; a fluid particle's candidates come from the (2 reach + 1)^2
// cells around it). Sweeps timed: the density-gradient + shifting + momentum sweep, the
// continuity sweep, and the full wall update, as a step runs them.
//
//   build/bench/sweep_ab [--spacing 0.005] [--at 0.5] [--reps 40] [--threads 2] [--reach 1,2,3]
//   (bad options: exit code 2 with CLI11's message)
#include "bench/frozen_zhou.h"

#include <CLI/CLI.hpp>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

using namespace hyflume::sph;

namespace {
struct Variant
{
  int reach = 2;
  hyflume::bench::FrozenState state;
  std::vector<double> momentum, continuity, wall_update; // seconds per repetition
  std::size_t pairs = 0;
  Variant(const Simulation &sim, const SphConfig &c, int r) : reach(r), state(sim, c, r) {}
};

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double seconds_of(const std::function<void()> &f)
{
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char **argv)
{
  double dp = 0.005, at = 0.5;
  int reps = 40, threads = 2;
  std::vector<int> reaches{1, 2, 3};
  CLI::App app{"Interleaved timing of the SPH sweeps on one frozen state of the Zhou dam break"};
  app.add_option("--spacing", dp, "particle spacing [m] (H = 0.6 m)")->check(CLI::Range(0.002, 0.1));
  app.add_option("--at", at, "time of the frozen state [s]")->check(CLI::Range(0.0, 2.0));
  app.add_option("--reps", reps, "timed repetitions of each variant")->check(CLI::Range(1, 100000));
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  app.add_option("--reach", reaches, "grid reaches to compare")->delimiter(',')->check(CLI::Range(1, CellGrid::max_reach));
  try
    {
      app.parse(argc, argv);
    }
  catch (const CLI::ParseError &e)
    {
      return app.exit(e) == 0 ? 0 : 2; // --help: 0; a bad option: 2, as hyflume
    }
  omp_set_num_threads(threads);
  const SphConfig c = hyflume::bench::zhou_config(dp);
  Simulation sim(c);
  while (sim.time() < at) sim.step();
  std::printf("Zhou dam break, dp = %g m, state at t = %.3f s: %zu fluid + %zu wall particles, %d threads\n", dp,
              sim.time(), sim.particles().n_fluid, sim.particles().n_wall, threads);

  std::vector<Variant> variants;
  variants.reserve(reaches.size());
  for (const int reach : reaches) variants.emplace_back(sim, c, reach);
  // Warm-up, then the variants in turn, the order rotated every repetition.
  for (int r = -3; r < reps; ++r)
    for (std::size_t q = 0; q < variants.size(); ++q)
      {
        Variant &v = variants[(q + static_cast<std::size_t>(std::max(r, 0))) % variants.size()];
        const double tw = seconds_of([&] { sim.scheme().wall_boundary(v.state.ps, v.state.walls, v.state.mirror, false); });
        std::size_t pairs = 0;
        const double tm = seconds_of([&] { pairs += sim.scheme().density_gradient_and_momentum(v.state.ps, v.state.grid); });
        const double tc = seconds_of([&] { pairs += sim.scheme().continuity(v.state.ps, v.state.grid); });
        if (r < 0) continue;
        v.wall_update.push_back(tw);
        v.momentum.push_back(tm);
        v.continuity.push_back(tc);
        v.pairs = pairs;
      }
  const double nf = static_cast<double>(sim.particles().n_fluid);
  std::printf("%-6s %-26s %-26s %-26s %s\n", "reach", "momentum sweep [ns/fluid]", "continuity sweep", "wall update", "pairs/fluid");
  std::printf("%-6s %-26s %-26s %-26s\n", "", "fastest / median", "fastest / median", "fastest / median");
  for (const Variant &v : variants)
    {
      auto col = [nf](const std::vector<double> &t) {
        char b[64];
        std::snprintf(b, sizeof b, "%.1f / %.1f", *std::min_element(t.begin(), t.end()) / nf * 1e9, median(t) / nf * 1e9);
        return std::string(b);
      };
      std::printf("%-6d %-26s %-26s %-26s %.1f\n", v.reach, col(v.momentum).c_str(), col(v.continuity).c_str(),
                  col(v.wall_update).c_str(), static_cast<double>(v.pairs) / nf);
    }
  return 0;
}
