// The cell-linked list and Verlet list against brute force on random particle sets; the records' load.
#include "sph/neighbour_search.h"
#include "sph/interactions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace hyflume::sph;

namespace {

ParticleSet random_particles(std::size_t n, const Box &box, unsigned seed, double wall_fraction)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> ux(box.xmin, box.xmax), uz(box.zmin, box.zmax), u01(0, 1);
  ParticleSet ps;
  for (std::size_t i = 0; i < n; ++i)
    ps.add(u01(gen) < wall_fraction ? ParticleKind::wall : ParticleKind::fluid, ux(gen), uz(gen), 0, 0,
           1000, 1);
  ps.count_kinds();
  return ps;
}

void check_against_brute_force(std::size_t n, double radius, unsigned seed, int reach)
{
  const Box box{-0.1, -0.05, 1.3, 0.7};
  ParticleSet ps = random_particles(n, box, seed, 0.2);
  CellGrid grid;
  grid.setup(box, radius, reach);
  std::vector<std::uint32_t> perm;
  EXPECT_EQ(grid.sort(ps.x, ps.z, perm), 0u);
  ps.reorder(perm);
  grid.index_sorted(ps.x, ps.z);
  // The sort is a permutation and groups particles by cell.
  std::vector<std::uint32_t> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);
  for (std::size_t i = 1; i < n; ++i)
    {
      const long c0 = grid.cell_z(ps.z[i - 1]) * grid.nx() + grid.cell_x(ps.x[i - 1]);
      const long c1 = grid.cell_z(ps.z[i]) * grid.nx() + grid.cell_x(ps.x[i]);
      ASSERT_LE(c0, c1);
    }
  // The fluid sweeps' candidates: the rows of the cell block around each particle, filtered by
  // select_within, give exactly the particles within the radius (any kind, not itself).
  std::vector<std::uint32_t> bj(n + 8);
  for (std::size_t i = 0; i < n; ++i)
    {
      std::set<std::uint32_t> expect, got;
      for (std::size_t j = 0; j < n; ++j)
        {
          const double dx = ps.x[i] - ps.x[j], dz = ps.z[i] - ps.z[j];
          if (j != i && dx * dx + dz * dz < radius * radius) expect.insert(static_cast<std::uint32_t>(j));
        }
      std::size_t c = 0;
      grid.for_each_candidate_range(ps.x[i], ps.z[i], [&](std::uint32_t lo, std::uint32_t hi) {
        c = select_within(ps.x.data(), ps.z.data(), lo, hi, ps.x[i], ps.z[i], radius * radius,
                          static_cast<std::uint32_t>(i), bj.data(), c);
      });
      got.insert(bj.begin(), bj.begin() + static_cast<std::ptrdiff_t>(c));
      ASSERT_EQ(got, expect) << "particle " << i;
      ASSERT_EQ(got.size(), c) << "duplicates for particle " << i;
    }
  // The wall lists: each wall particle lists the fluid within the radius; fluid particles none.
  NeighbourList nl;
  nl.build(ps, grid, radius, NeighbourList::Around::wall);
  for (std::size_t i = 0; i < n; ++i)
    {
      std::set<std::uint32_t> expect, got;
      for (std::size_t j = 0; ps.kind[i] == ParticleKind::wall && j < n; ++j)
        {
          if (ps.kind[j] != ParticleKind::fluid) continue;
          const double dx = ps.x[i] - ps.x[j], dz = ps.z[i] - ps.z[j];
          if (dx * dx + dz * dz < radius * radius) expect.insert(static_cast<std::uint32_t>(j));
        }
      for (std::uint32_t k = 0; k < nl.count(i); ++k) got.insert(nl.neighbours(i)[k]);
      ASSERT_EQ(got, expect) << "particle " << i;
      ASSERT_EQ(got.size(), nl.count(i)) << "duplicates for particle " << i;
    }
  // Point queries.
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> ux(box.xmin, box.xmax), uz(box.zmin, box.zmax);
  for (int q = 0; q < 50; ++q)
    {
      const double px = ux(gen), pz = uz(gen);
      std::set<std::uint32_t> expect, got;
      for (std::size_t j = 0; j < n; ++j)
        {
          const double dx = px - ps.x[j], dz = pz - ps.z[j];
          if (dx * dx + dz * dz < radius * radius) expect.insert(static_cast<std::uint32_t>(j));
        }
      grid.for_each_near(ps.x, ps.z, px, pz, radius,
                         [&](std::uint32_t j, double, double, double) { got.insert(j); });
      ASSERT_EQ(got, expect);
    }
}

} // namespace

TEST(NeighbourSearch, EqualsBruteForceSparse)
{
  for (int reach = 1; reach <= CellGrid::max_reach; ++reach) check_against_brute_force(400, 0.07, 1, reach);
}
TEST(NeighbourSearch, EqualsBruteForceDense)
{
  for (int reach = 1; reach <= CellGrid::max_reach; ++reach) check_against_brute_force(3000, 0.03, 2, reach);
}
TEST(NeighbourSearch, EqualsBruteForceRadiusAboveBox) { check_against_brute_force(200, 0.9, 3, 2); }

// What Simulation::ensure_neighbours relies on between sorts: with the grid and the wall lists set
// up for R (1 + skin), the fluid sweeps' candidates hold every particle within R of a fluid
// particle while each particle has moved at most skin R since the sort, and a wall particle's list
// holds every fluid particle within R while the two have moved at most skin R together.
TEST(NeighbourSearch, CompleteWhileParticlesMoveWithinTheSkin)
{
  const double R = 0.03, skin = 0.3;
  const Box box{-0.1, -0.05, 1.3, 0.7};
  for (int reach = 1; reach <= CellGrid::max_reach; ++reach)
    {
      ParticleSet ps = random_particles(3000, box, 7, 0.2);
      CellGrid grid;
      grid.setup(box, R * (1 + skin), reach);
      std::vector<std::uint32_t> perm;
      grid.sort(ps.x, ps.z, perm);
      ps.reorder(perm);
      grid.index_sorted(ps.x, ps.z);
      NeighbourList walls;
      walls.build(ps, grid, R * (1 + skin), NeighbourList::Around::wall);
      // Fluid particles move by up to 0.6 skin R, wall particles by up to 0.4 skin R, in random
      // directions (kept inside the box).
      std::mt19937 gen(11);
      std::uniform_real_distribution<double> angle(0, 2 * M_PI), frac(0, 1);
      for (std::size_t i = 0; i < ps.size(); ++i)
        {
          const double d = (ps.kind[i] == ParticleKind::fluid ? 0.6 : 0.4) * skin * R * frac(gen), a = angle(gen);
          ps.x[i] = std::clamp(ps.x[i] + d * std::cos(a), box.xmin, box.xmax);
          ps.z[i] = std::clamp(ps.z[i] + d * std::sin(a), box.zmin, box.zmax);
        }
      std::vector<std::uint32_t> bj(ps.size() + 8);
      for (std::size_t i = 0; i < ps.size(); ++i)
        {
          std::set<std::uint32_t> expect, got;
          for (std::size_t j = 0; j < ps.size(); ++j)
            {
              const double dx = ps.x[i] - ps.x[j], dz = ps.z[i] - ps.z[j];
              if (j != i && dx * dx + dz * dz < R * R) expect.insert(static_cast<std::uint32_t>(j));
            }
          if (ps.kind[i] == ParticleKind::fluid)
            {
              std::size_t c = 0;
              grid.for_each_candidate_range(ps.x[i], ps.z[i], [&](std::uint32_t lo, std::uint32_t hi) {
                c = select_within(ps.x.data(), ps.z.data(), lo, hi, ps.x[i], ps.z[i], R * R,
                                  static_cast<std::uint32_t>(i), bj.data(), c);
              });
              got.insert(bj.begin(), bj.begin() + static_cast<std::ptrdiff_t>(c));
            }
          else
            {
              for (auto it = expect.begin(); it != expect.end();)
                it = ps.kind[*it] == ParticleKind::fluid ? std::next(it) : expect.erase(it);
              for (std::uint32_t k = 0; k < walls.count(i); ++k)
                {
                  const std::uint32_t j = walls.neighbours(i)[k];
                  const double dx = ps.x[i] - ps.x[j], dz = ps.z[i] - ps.z[j];
                  if (dx * dx + dz * dz < R * R) got.insert(j);
                }
            }
          ASSERT_EQ(got, expect) << "reach " << reach << ", particle " << i;
        }
    }
}

TEST(NeighbourSearch, CountsEscapedParticles)
{
  const Box box{0, 0, 1, 1};
  ParticleSet ps;
  ps.add(ParticleKind::fluid, 0.5, 0.5, 0, 0, 1000, 1);
  ps.add(ParticleKind::fluid, 1.5, 0.5, 0, 0, 1000, 1);
  CellGrid grid;
  grid.setup(box, 0.1);
  std::vector<std::uint32_t> perm;
  EXPECT_EQ(grid.sort(ps.x, ps.z, perm), 1u);
}

#if HYFLUME_NEIGHBOUR_RECORDS
// The sweeps read 8 neighbours' records at once, transposed in registers: lane l of field f must
// be field f of record j[l], for any 8 indices (repeated ones included, as in the padded lists).
TEST(NeighbourRecords, LoadTransposedPutsEachRecordInItsLane)
{
  NeighbourRecords records;
  const std::size_t n = 64;
  records.resize(n);
  double *rec = records.data();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t f = 0; f < NeighbourRecords::width; ++f) rec[NeighbourRecords::width * i + f] = 100.0 * i + f;
  std::mt19937 gen(5);
  std::uniform_int_distribution<std::uint32_t> pick(0, n - 1);
  for (int trial = 0; trial < 200; ++trial)
    {
      std::uint32_t j[8];
      for (auto &jl : j) jl = trial % 7 == 0 ? pick(gen) % 3 : pick(gen);
      __m512d r[8];
      detail::load_transposed(rec, j, r);
      for (int f = 0; f < 8; ++f)
        for (int l = 0; l < 8; ++l) ASSERT_EQ(r[f][l], 100.0 * j[l] + f) << "field " << f << ", lane " << l;
    }
}
#endif

// The water-level gauges' ranges (CellGrid::row_range_along_line, below_row): after the particles
// have moved by up to the largest displacement between sorts, the ranges of the rows hold every
// particle within the half width of a line (vertical or tilted), and every particle of the rows
// below a row lies under that row's bound. Checked with the default skin (0.3, one cell of margin)
// and a skin of 1.5 (two cells), against a scan of every particle.
TEST(CellGrid, GaugeRowRangesHoldEveryParticleNearTheLineAfterTheParticlesMoved)
{
  const Box box{-0.1, -0.05, 1.3, 0.7};
  const double R = 0.06;
  for (double skin : {0.3, 1.5})
    {
      ParticleSet ps = random_particles(3000, box, 17, 0.0);
      CellGrid grid;
      grid.setup(box, R * (1 + skin), 2);
      const double move = skin * R;
      grid.set_max_displacement(move);
      std::vector<std::uint32_t> perm;
      grid.sort(ps.x, ps.z, perm);
      ps.reorder(perm);
      grid.index_sorted(ps.x, ps.z);
      std::vector<int> row_at_sort(ps.size());
      for (std::size_t i = 0; i < ps.size(); ++i) row_at_sort[i] = grid.cell_z(ps.z[i]);
      // Every particle moves by up to `move` in a random direction (some leave the box: they stay in
      // their edge cells' ranges, as between sorts).
      std::mt19937 gen(5);
      std::uniform_real_distribution<double> ua(0, 2 * M_PI), ur(0, 1);
      for (std::size_t i = 0; i < ps.size(); ++i)
        {
          const double a = ua(gen), r = move * ur(gen);
          ps.x[i] += r * std::cos(a);
          ps.z[i] += r * std::sin(a);
        }
      for (const double slope : {0.0, 0.3, -0.6})
        for (const double x0 : {-0.1, 0.4, 1.25})
          {
            const double z0 = 0.1, half_width = R * std::sqrt(1 + slope * slope);
            std::vector<char> in_ranges(ps.size(), 0);
            for (int iz = 0; iz < grid.nz(); ++iz)
              {
                const auto [lo, hi] = grid.row_range_along_line(iz, x0, z0, slope, half_width);
                for (std::uint32_t j = lo; j < hi; ++j) in_ranges[j] = 1;
                // Every particle sorted into a row below iz is now under the bound.
                for (std::size_t j = 0; j < ps.size(); ++j)
                  {
                    if (row_at_sort[j] < iz)
                      {
                        ASSERT_LT(ps.z[j], grid.below_row(iz)) << "skin " << skin;
                      }
                  }
              }
            std::size_t near = 0;
            for (std::size_t j = 0; j < ps.size(); ++j)
              if (std::abs(ps.x[j] - (x0 + slope * (ps.z[j] - z0))) < half_width)
                {
                  ++near;
                  EXPECT_TRUE(in_ranges[j]) << "skin " << skin << ", slope " << slope << ", x0 " << x0 << ", particle " << j;
                }
            EXPECT_GT(near, 0u);
          }
    }
}
