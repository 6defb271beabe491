// The frozen Zhou dam-break state the SPH sweep benchmarks time (sweep_ab, single_precision_sweeps):
// the case of cases/dambreak_zhou.prm run to a given time, then copied and re-sorted so that each
// variant of a benchmark sweeps its own copy of the same particles.
#pragma once

#include "sph/config.h"
#include "sph/geometry.h"
#include "sph/neighbour_search.h"
#include "sph/simulation.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace hyflume::bench {

/// cases/dambreak_zhou.prm: H = 0.6 m, W = 1.2 m, tank 3.22 m x 1.8 m, open top, c0 = 10 sqrt(gH);
/// the other settings are the solver's defaults, as in the case file.
inline sph::SphConfig zhou_config(double dp)
{
  sph::SphConfig c;
  c.dp = dp;
  c.tank_length = 3.22;
  c.tank_height = 1.8;
  c.tank_closed_top = false;
  c.fluid_blocks = {{0, 0, 1.2, 0.6}};
  c.sound_speed = 10 * std::sqrt(9.81 * 0.6);
  return c;
}

/// One copy of a simulation's particles, sorted on its own grid of the given reach, with the wall
/// lists and the full wall update of a momentum sweep done.
struct FrozenState
{
  sph::ParticleSet ps;
  sph::CellGrid grid;
  sph::NeighbourList walls, mirror;

  FrozenState(const sph::Simulation &sim, const sph::SphConfig &c, int reach) : ps(sim.particles())
  {
    const double list_radius = sim.scheme().support_radius() * (1.0 + c.skin);
    grid.setup(sph::domain_box(c), list_radius, reach);
    std::vector<std::uint32_t> perm;
    grid.sort(ps.x, ps.z, perm);
    ps.reorder(perm);
    grid.index_sorted(ps.x, ps.z);
    walls.build(ps, grid, list_radius, sph::NeighbourList::Around::wall);
    mirror.build(ps, grid, list_radius, sph::NeighbourList::Around::wall_mirror);
    sim.scheme().equation_of_state(ps);
    sim.scheme().wall_boundary(ps, walls, mirror, false);
  }
};

} // namespace hyflume::bench
