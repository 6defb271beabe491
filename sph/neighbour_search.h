// Neighbour search: a cell-linked list (Monaghan & Gingold 1983; seed thesis §3.11.2) whose cells
// are at least as large as the list radius, so every neighbour lies in the 3x3 block of cells
// around a particle. Particles are counting-sorted by cell (O(N)) and the particle arrays are
// reordered in that order, which keeps neighbours close in memory.
//
// The grid is binned with a margin (the skin): its cells are (radius + skin)/reach wide, so the
// (2 reach + 1)^2 block of cells around a particle's cell at the sort still holds all its
// neighbours until some particle has moved more than skin/2 since the sort. The fluid sweeps
// (sph/interactions.h) read their candidates straight from those blocks: each row of the block is
// a contiguous index range, filtered by distance in vector registers (select_within). Only the wall
// particles keep Verlet lists (their fluid neighbours, and those of their mirror point), built at
// each sort from the same rows.
//
// Measured (docs/performance.md, H/dp = 120 dam break): the Verlet list of every particle took 19 %
// of the run to build and its scalar filtering in the two sweeps another 19 %; the rows of a 5x5
// block hold twice as many candidates, but the vector filter over contiguous positions is cheaper
// than both.
#pragma once

#include "sph/particles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace hyflume::sph {

struct Box
{
  double xmin = 0, zmin = 0, xmax = 1, zmax = 1;
  bool contains(double x, double z) const { return x >= xmin && x <= xmax && z >= zmin && z <= zmax; }
};

class CellGrid
{
public:
  static constexpr int max_reach = 3;
  /// Sets the grid over `box` for neighbours within `radius`: cells of radius/reach, so that
  /// every neighbour lies within `reach` cells on each side. Finer cells (reach 2) give fewer
  /// candidates per particle (25/4 (R/d)^2... against 9 R^2 for reach 1).
  void setup(const Box &box, double radius, int reach = 1);
  int reach() const { return reach_; }
  /// Bins the particles; writes into `perm` the cell-sorted order (perm[new] = old). Returns the
  /// number of particles outside the box (they are clamped into the edge cells).
  std::size_t sort(const std::vector<double> &x, const std::vector<double> &z,
                   std::vector<std::uint32_t> &perm);
  /// After the particle arrays have been reordered with `perm`: rebuilds the cell ranges.
  void index_sorted(const std::vector<double> &x, const std::vector<double> &z);
  /// Calls f(begin, end) for each of the 2 reach + 1 contiguous index ranges (rows of the block
  /// of cells around the cell that holds the point (px, pz) now). They hold every particle that
  /// is within R of the point now and has moved at most reach x cell size - R since the sort: the
  /// block reaches reach x cell size beyond the point's cell on every side, and the ranges hold
  /// the particles by their cells at the sort.
  template <class F>
  void for_each_candidate_range(double px, double pz, F &&f) const
  {
    const int cx = cell_x(px), cz = cell_z(pz);
    const int ix0 = cx > reach_ - 1 ? cx - reach_ : 0, ix1 = cx + reach_ < nx_ ? cx + reach_ : nx_ - 1;
    const int iz0 = cz > reach_ - 1 ? cz - reach_ : 0, iz1 = cz + reach_ < nz_ ? cz + reach_ : nz_ - 1;
    for (int iz = iz0; iz <= iz1; ++iz) f(begin(ix0, iz), end(ix1, iz));
  }

  /// The most a particle moves between sorts (the neighbour skin, skin R): the probes' row and
  /// column ranges reach that many cells beyond where the particles were sorted (1 cell for a
  /// skin below 1 with cells of R (1 + skin)/2).
  void set_max_displacement(double d) { move_cells_ = std::max(1, static_cast<int>(std::ceil(d / cs_))); }

  /// The index range of row iz (cells [ix0, ix1] of it, contiguous) that holds every particle of
  /// that row now within horizontal distance `half_width` of the line x = x0 + slope (z - z0):
  /// a particle moves at most move_cells_ cells between sorts, so the row's particles lie within
  /// that of it, and their cells at the sort within that of where they are. The edge rows also
  /// hold the particles clamped into them from beyond the box, at any height: there a tilted line
  /// takes the whole row.
  std::pair<std::uint32_t, std::uint32_t> row_range_along_line(int iz, double x0, double z0, double slope,
                                                               double half_width) const
  {
    int ix0 = 0, ix1 = nx_ - 1;
    if (slope == 0.0 || (iz > 0 && iz < nz_ - 1))
      {
        const int m = move_cells_;
        const double za = box_.zmin + (iz - m) * cs_, zb = box_.zmin + (iz + 1 + m) * cs_;
        const double xa = x0 + slope * (za - z0), xb = x0 + slope * (zb - z0);
        ix0 = std::max(cell_x(std::min(xa, xb) - half_width) - m, 0);
        ix1 = std::min(cell_x(std::max(xa, xb) + half_width) + m, nx_ - 1);
      }
    return {begin(ix0, iz), end(ix1, iz)};
  }
  /// Every particle sorted into a row below iz is now lower than this: -infinity for iz = 0, and
  /// +infinity above the top row, which holds the particles clamped into it from above the box.
  double below_row(int iz) const
  {
    if (iz <= 0) return -std::numeric_limits<double>::infinity();
    if (iz >= nz_) return std::numeric_limits<double>::infinity();
    return box_.zmin + (iz + move_cells_) * cs_;
  }

  /// The cell column and row of a point, clamped into the grid (inline: the sweeps and the probes
  /// call them for every particle and sample point).
  int cell_x(double x) const
  {
    const int c = static_cast<int>(std::floor((x - box_.xmin) * inv_cs_));
    return c < 0 ? 0 : (c >= nx_ ? nx_ - 1 : c);
  }
  int cell_z(double z) const
  {
    const int c = static_cast<int>(std::floor((z - box_.zmin) * inv_cs_));
    return c < 0 ? 0 : (c >= nz_ ? nz_ - 1 : c);
  }
  int nx() const { return nx_; }
  int nz() const { return nz_; }
  double cell_size() const { return cs_; }
  /// Sorted particle range [begin, end) of cell (ix, iz).
  std::uint32_t begin(int ix, int iz) const { return start_[iz * nx_ + ix]; }
  std::uint32_t end(int ix, int iz) const { return start_[iz * nx_ + ix + 1]; }

  /// Calls f(j, dx, dz, r2) for each particle j within `radius` of (px, pz), dx = px - x_j.
  /// Valid while radius + max displacement since the sort <= reach x cell size.
  template <class F>
  void for_each_near(const std::vector<double> &x, const std::vector<double> &z, double px,
                     double pz, double radius, F &&f) const
  {
    const int cx = cell_x(px), cz = cell_z(pz);
    const double r2max = radius * radius;
    for (int iz = (cz > reach_ - 1 ? cz - reach_ : 0); iz <= (cz + reach_ < nz_ ? cz + reach_ : nz_ - 1); ++iz)
      {
        const int ix0 = cx > reach_ - 1 ? cx - reach_ : 0, ix1 = cx + reach_ < nx_ ? cx + reach_ : nx_ - 1;
        const std::uint32_t b = begin(ix0, iz), e = end(ix1, iz); // row is contiguous
        for (std::uint32_t j = b; j < e; ++j)
          {
            const double dx = px - x[j], dz = pz - z[j], r2 = dx * dx + dz * dz;
            if (r2 < r2max) f(j, dx, dz, r2);
          }
      }
  }

private:
  Box box_;
  int reach_ = 1, move_cells_ = 1;
  double cs_ = 1, inv_cs_ = 1;
  int nx_ = 1, nz_ = 1;
  std::vector<std::uint32_t> start_, count_, cell_of_;
};

/// Appends to oj, from slot c on, the indices j in [b, e), j != self, closer than sqrt(r2max) to
/// (px, pz); returns the new count. It may write up to 8 slots past the returned count: size the
/// array for that. With AVX-512 the distance test and the compaction run on 8 candidates per
/// instruction (the register form of vpcompressd: the memory form is slow on AMD Zen 4); else a
/// branch-free loop. Only indices are compacted: the sweeps recompute r_ij in their own vector
/// loop, which costs less than compacting three more arrays. Internal linkage (static): a
/// translation unit built without AVX-512 gets its own copy, not one of another unit's.
static inline std::size_t select_within(const double *x, const double *z, std::uint32_t b, std::uint32_t e,
                                 double px, double pz, double r2max, std::uint32_t self,
                                 std::uint32_t *oj, std::size_t c)
{
#if defined(__AVX512F__) && defined(__AVX512VL__)
  const __m512d vx = _mm512_set1_pd(px), vz = _mm512_set1_pd(pz), vr = _mm512_set1_pd(r2max);
  const __m256i vself = _mm256_set1_epi32(static_cast<int>(self)), eight = _mm256_set1_epi32(8);
  __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(b)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  for (std::uint32_t j = b; j < e; j += 8)
    {
      const __mmask8 live = e - j >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << (e - j)) - 1u);
      const __m512d dx = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(live, x + j));
      const __m512d dz = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(live, z + j));
      const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_mul_pd(dx, dx));
      const __mmask8 m = _mm512_mask_cmp_pd_mask(live, r2, vr, _CMP_LT_OQ) & _mm256_cmpneq_epi32_mask(idx, vself);
      _mm256_storeu_si256(reinterpret_cast<__m256i *>(oj + c), _mm256_maskz_compress_epi32(m, idx));
      c += static_cast<std::size_t>(__builtin_popcount(m));
      idx = _mm256_add_epi32(idx, eight);
    }
#else
  for (std::uint32_t j = b; j < e; ++j)
    {
      const double dx = px - x[j], dz = pz - z[j];
      oj[c] = j;
      c += (dx * dx + dz * dz < r2max) & (j != self);
    }
#endif
  return c;
}

/// Verlet neighbour list with a fixed stride per particle.
class NeighbourList
{
public:
  /// Where the neighbours of a particle are looked for.
  enum class Around {
    wall,        ///< wall particles (not ghosts) list the fluid around them; fluid: none
    wall_mirror  ///< wall particles list the fluid around their point mirrored across the wall
                 ///< surface, 2 r_s - r (Marrone et al. 2013 interpolation node); fluid: none
  };
  void build(const ParticleSet &ps, const CellGrid &grid, double radius, Around around);

  std::uint32_t count(std::size_t i) const { return count_[i]; }
  const std::uint32_t *neighbours(std::size_t i) const { return &list_[i * stride_]; }
  std::size_t stride() const { return stride_; }
  double radius() const { return radius_; }
  std::size_t total_pairs() const;
  std::size_t memory_bytes() const { return list_.capacity() * 4 + count_.capacity() * 4; }

private:
  std::size_t stride_ = 0;
  double radius_ = 0;
  std::vector<std::uint32_t> list_, count_;
};

} // namespace hyflume::sph
