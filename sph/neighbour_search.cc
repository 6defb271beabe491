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

int CellGrid::cell_x(double x) const
{
  const int c = static_cast<int>(std::floor((x - box_.xmin) * inv_cs_));
  return c < 0 ? 0 : (c >= nx_ ? nx_ - 1 : c);
}

int CellGrid::cell_z(double z) const
{
  const int c = static_cast<int>(std::floor((z - box_.zmin) * inv_cs_));
  return c < 0 ? 0 : (c >= nz_ ? nz_ - 1 : c);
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
  sorted_cell_.resize(n);
  start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    {
      sorted_cell_[i] = static_cast<std::uint32_t>(cell_z(z[i]) * nx_ + cell_x(x[i]));
      ++start_[sorted_cell_[i] + 1];
    }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
}

void NeighbourList::build(const ParticleSet &ps, const CellGrid &grid, double radius, Around around)
{
  const std::size_t n = ps.size();
  radius_ = radius;
  count_.assign(n, 0);
  const double r2max = radius * radius;
  const auto &x = ps.x;
  const auto &z = ps.z;
  const auto &kind = ps.kind;
  (void)x; (void)z;

  // Pass over candidates; if some particle has more neighbours than the stride allows, grow the
  // stride and repeat (rare: only when particles are compressed far beyond the lattice).
  if (stride_ == 0)
    {
      const double per_area = 1.0 / std::pow(grid.cell_size() / 3.0, 2); // rough upper bound
      stride_ = std::max<std::size_t>(16, static_cast<std::size_t>(M_PI * r2max * per_area));
    }
  // Candidates of a row of three cells are contiguous in memory: the distance test runs over them
  // without branches (the index is always stored, the count advances only on a hit), into a local
  // buffer that is copied to the list.
  const double *px = x.data(), *pz = z.data();
  const ParticleKind *pk = kind.data();
  for (;;)
    {
      list_.resize(n * stride_);
      std::uint32_t max_count = 0;
#pragma omp parallel reduction(max : max_count)
      {
        std::vector<std::uint32_t> buffer(4096);
#pragma omp for schedule(static, 128)
        for (std::size_t i = 0; i < n; ++i)
          {
            const bool wall = pk[i] != ParticleKind::fluid;
            if (around == Around::wall_mirror && (!wall || ps.ghost_of[i] >= 0))
              {
                count_[i] = 0;
                continue;
              }
            const bool mirror = around == Around::wall_mirror;
            const double xi = mirror ? 2.0 * ps.xs[i] - px[i] : px[i];
            const double zi = mirror ? 2.0 * ps.zs[i] - pz[i] : pz[i];
            const int cx = grid.cell_x(xi), cz = grid.cell_z(zi);
            std::uint32_t c = 0;
            const int rc = grid.reach();
            for (int iz = std::max(0, cz - rc); iz <= std::min(grid.nz() - 1, cz + rc); ++iz)
              {
                const std::uint32_t b = grid.begin(std::max(0, cx - rc), iz);
                const std::uint32_t e = grid.end(std::min(grid.nx() - 1, cx + rc), iz);
                if (c + (e - b) > buffer.size()) buffer.resize(2 * (c + (e - b)));
                std::uint32_t *out = buffer.data();
                for (std::uint32_t j = b; j < e; ++j)
                  {
                    const double dx = xi - px[j], dz = zi - pz[j];
                    const bool hit = (dx * dx + dz * dz < r2max) & (j != i) &
                                     (!wall | (pk[j] == ParticleKind::fluid));
                    out[c] = j;
                    c += hit;
                  }
              }
            count_[i] = c;
            max_count = std::max(max_count, c);
            if (c <= stride_) std::copy(buffer.begin(), buffer.begin() + c, &list_[i * stride_]);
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
