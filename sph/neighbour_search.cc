#include "sph/neighbour_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hyflume::sph {

void CellGrid::setup(const Box &box, double radius, int reach)
{
  box_ = box;
  reach_ = std::clamp(reach, 1, max_reach);
  const double cell_size = radius / reach_;
  nx_ = std::max(1, static_cast<int>(std::floor((box.xmax - box.xmin) / cell_size)));
  nz_ = std::max(1, static_cast<int>(std::floor((box.zmax - box.zmin) / cell_size)));
  // Cells at least cell_size wide: stretch them to tile the box exactly.
  cs_ = std::max((box.xmax - box.xmin) / nx_, (box.zmax - box.zmin) / nz_);
  cs_ = std::max(cs_, cell_size);
  inv_cs_ = 1.0 / cs_;
  start_.assign(static_cast<std::size_t>(nx_) * nz_ + 1, 0);
}

std::size_t CellGrid::sort(const std::vector<double> &x, const std::vector<double> &z,
                           std::vector<std::uint32_t> &perm)
{
  const std::size_t n = x.size(), nc = static_cast<std::size_t>(nx_) * nz_;
  cell_of_.resize(n);
  std::size_t outside = 0;
#pragma omp parallel for schedule(static) reduction(+ : outside)
  for (std::size_t i = 0; i < n; ++i)
    {
      if (!box_.contains(x[i], z[i]) || !std::isfinite(x[i]) || !std::isfinite(z[i]))
        ++outside;
      const double xi = std::isfinite(x[i]) ? x[i] : box_.xmin;
      const double zi = std::isfinite(z[i]) ? z[i] : box_.zmin;
      cell_of_[i] = static_cast<std::uint32_t>(cell_z(zi) * nx_ + cell_x(xi));
    }
  // Counting sort, stable: keeps the previous order inside a cell.
  count_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++count_[cell_of_[i] + 1];
  std::partial_sum(count_.begin(), count_.end(), count_.begin());
  start_.assign(count_.begin(), count_.end());
  perm.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    perm[count_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  return outside;
}

void CellGrid::index_sorted(const std::vector<double> &x, const std::vector<double> &z)
{
  const std::size_t n = x.size(), nc = static_cast<std::size_t>(nx_) * nz_;
  start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start_[static_cast<std::size_t>(cell_z(z[i]) * nx_ + cell_x(x[i])) + 1];
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
}

void NeighbourList::build(const ParticleSet &ps, const CellGrid &grid, double radius, Around around)
{
  const std::size_t n = ps.size();
  radius_ = radius;
  count_.assign(n, 0);
  const double r2max = radius * radius;
  const double *px = ps.x.data(), *pz = ps.z.data();
  const ParticleKind *pk = ps.kind.data();

  // If some particle has more neighbours than the stride allows, grow the stride and repeat
  // (rare: only when particles are compressed far beyond the lattice).
  if (stride_ == 0)
    {
      const double per_area = 1.0 / std::pow(grid.cell_size() * grid.reach() / 3.0, 2); // rough upper bound
      stride_ = std::max<std::size_t>(16, static_cast<std::size_t>(M_PI * r2max * per_area));
    }
  const bool mirror = around == Around::wall_mirror;
  for (;;)
    {
      list_.resize(n * stride_);
      std::uint32_t max_count = 0;
#pragma omp parallel reduction(max : max_count)
      {
        // Candidates within the radius (any kind), then the fluid among them.
        std::vector<std::uint32_t> bj(1024);
#pragma omp for schedule(static, 64)
        for (std::size_t i = 0; i < n; ++i)
          {
            if (pk[i] == ParticleKind::fluid || ps.ghost_of[i] >= 0) continue;
            const double xi = mirror ? 2.0 * ps.xs[i] - px[i] : px[i];
            const double zi = mirror ? 2.0 * ps.zs[i] - pz[i] : pz[i];
            const int cx = grid.cell_x(xi), cz = grid.cell_z(zi), rc = grid.reach();
            const int ix0 = std::max(0, cx - rc), ix1 = std::min(grid.nx() - 1, cx + rc);
            std::size_t c = 0;
            for (int iz = std::max(0, cz - rc); iz <= std::min(grid.nz() - 1, cz + rc); ++iz)
              {
                const std::uint32_t b = grid.begin(ix0, iz), e = grid.end(ix1, iz);
                const std::size_t need = c + (e - b) + 8;
                if (need > bj.size()) bj.resize(2 * need);
                c = select_within(px, pz, b, e, xi, zi, r2max, static_cast<std::uint32_t>(i), bj.data(), c);
              }
            std::uint32_t f = 0;
            for (std::size_t k = 0; k < c; ++k)
              {
                bj[f] = bj[k];
                f += pk[bj[k]] == ParticleKind::fluid;
              }
            count_[i] = f;
            max_count = std::max(max_count, f);
            if (f <= stride_) std::copy(bj.begin(), bj.begin() + f, &list_[i * stride_]);
          }
      }
      if (max_count <= stride_) break;
      stride_ = static_cast<std::size_t>(max_count * 1.25) + 4;
    }
}

std::size_t NeighbourList::total_pairs() const
{
  return std::accumulate(count_.begin(), count_.end(), std::size_t(0));
}

} // namespace hyflume::sph
