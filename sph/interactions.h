// Pairwise interaction terms and the sweep that applies them.
//
// Each physical effect is a small struct (a "term") whose `block(i, pairs)` adds up the
// contributions of particle i's neighbours inside the kernel support and stores the result.
// `for_each_fluid_pair()` applies any pack of terms in one sweep: for each fluid particle it first
// gathers the neighbours inside the support with their geometry and kernel values into a small
// contiguous block (computed once for all terms), then hands the block to each term, whose loop
// over it is branch-free and vectorised (`omp simd` reductions). The candidates come straight from
// the rows of cells around the particle (contiguous in the cell-sorted arrays, filtered by
// select_within); no per-particle list is built or stored. With AVX-512 the neighbours' fields
// come from per-particle 64-byte records, one cache-line load per neighbour and an in-register
// transpose instead of one gather per field. The sweep is a gather (each particle sums over its
// own neighbours, no atomics) parallelised with OpenMP.
// Everything is inlined: no virtual call or std::function runs per pair.
//
// Notation (seed thesis ch. 3): r_ij = r_i - r_j, grad_i W_ij = F(r) r_ij, V_j = m_j / rho_j.
#pragma once

#include "sph/neighbour_search.h"
#include "sph/particles.h"

#include <algorithm>
#include <array>
#include <omp.h>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hyflume::sph {

#if defined(__AVX512F__)
/// With AVX-512 the sweeps copy every field the terms read of a neighbour into the pair block
/// (from the neighbour records, below), and the terms read slot k. Without it, gathers cost less
/// than the copy (measured with SSE2 and AVX2 on this machine): the terms read the neighbour's
/// fields from the particle arrays at index j.
#define HYFLUME_NEIGHBOUR_RECORDS 1
#define HYFLUME_NEIGHBOUR_INDEX(k, j) (k)
#else
#define HYFLUME_NEIGHBOUR_RECORDS 0
#define HYFLUME_NEIGHBOUR_INDEX(k, j) (j)
#endif
/// Doubles per vector register of the build (the pair blocks are padded to whole vectors).
#if defined(__AVX512F__)
inline constexpr std::size_t vector_doubles = 8; // also the 8 lines of a record transpose
#elif defined(__AVX__)
inline constexpr std::size_t vector_doubles = 4;
#else
inline constexpr std::size_t vector_doubles = 2;
#endif

/// Neighbour fields a term may read besides position, volume, density and kind (bit mask).
enum NeighbourField : unsigned {
  nf_velocity = 1,  ///< u, w
  nf_prho2 = 2,     ///< p/rho^2
  nf_uv = 4,        ///< uv, wv (laminar viscous velocity)
  nf_wv = 8,
  nf_gx = 16,       ///< renormalised density gradient
  nf_gz = 32,
};
/// Fields with a place of their own in a neighbour record's two free slots, in the order they
/// claim them.
inline constexpr NeighbourField optional_fields[] = {nf_prho2, nf_uv, nf_wv, nf_gx, nf_gz};
inline constexpr int n_optional_fields = 5;

/// The neighbours of one particle inside the kernel support: index, pair geometry, kernel values,
/// the neighbour's volume and density (computed or fetched once for all terms of a sweep), and
/// where the terms find the neighbour's other fields: pointers read at HYFLUME_NEIGHBOUR_INDEX(k,
/// j), into the block's own copies (records) or into the particle arrays.
struct PairBlock
{
  std::size_t n = 0;
  std::vector<std::uint32_t> j;
  std::vector<double> dx, dz, r2; // r_ij = r_i - r_j and |r_ij|^2
  std::vector<double> F, W;       // W'(r)/r and W(r)
  std::vector<double> vol, rho;   // V_j and rho_j
  const double *fluid = nullptr, *u = nullptr, *w = nullptr; // 1 (fluid) or 0 (wall); u_j
  const double *opt[n_optional_fields] = {};                 // optional_fields
  const double *field(NeighbourField f) const
  {
    for (int s = 0; s < n_optional_fields; ++s)
      if (optional_fields[s] == f) return opt[s];
    return nullptr;
  }
  // The block's copies of the neighbour fields (records) and r_j.
  std::vector<double> xj_copy, zj_copy, fluid_copy, u_copy, w_copy, opt_copy[n_optional_fields];
  void reserve(std::size_t m)
  {
    if (j.size() >= m) return;
    j.resize(m);
    for (auto *v : {&dx, &dz, &r2, &F, &W, &vol, &rho}) v->resize(m);
    if (HYFLUME_NEIGHBOUR_RECORDS)
      {
        for (auto *v : {&xj_copy, &zj_copy, &fluid_copy, &u_copy, &w_copy}) v->resize(m);
        for (auto &v : opt_copy) v.resize(m);
        // The terms read the copies.
        fluid = fluid_copy.data();
        u = u_copy.data();
        w = w_copy.data();
        for (int s = 0; s < n_optional_fields; ++s) opt[s] = opt_copy[s].data();
      }
  }
};

/// Loop over the pairs of block b, vectorised with the given OpenMP reduction clause: k is the
/// slot in the block, m = HYFLUME_NEIGHBOUR_INDEX(k, j) where the neighbour's own fields are read.
#define HYFLUME_FOR_EACH_PAIR(b, REDUCTION, ...)                                           \
  {                                                                                        \
    [[maybe_unused]] const std::uint32_t *jj_ = (b).j.data();                              \
    const std::size_t n_ = (b).n;                                                          \
    _Pragma(REDUCTION) for (std::size_t k = 0; k < n_; ++k)                                \
    {                                                                                      \
      [[maybe_unused]] const auto m = HYFLUME_NEIGHBOUR_INDEX(k, static_cast<std::int32_t>(jj_[k])); \
      __VA_ARGS__                                                                          \
    }                                                                                      \
  }

namespace detail {
#if defined(__AVX512F__)
/// In-register transpose of 8 rows of 8 doubles (row l becomes lane l of every output).
inline void transpose8x8(__m512d r[8])
{
  const __m512d t0 = _mm512_shuffle_pd(r[0], r[1], 0x00), t1 = _mm512_shuffle_pd(r[0], r[1], 0xFF);
  const __m512d t2 = _mm512_shuffle_pd(r[2], r[3], 0x00), t3 = _mm512_shuffle_pd(r[2], r[3], 0xFF);
  const __m512d t4 = _mm512_shuffle_pd(r[4], r[5], 0x00), t5 = _mm512_shuffle_pd(r[4], r[5], 0xFF);
  const __m512d t6 = _mm512_shuffle_pd(r[6], r[7], 0x00), t7 = _mm512_shuffle_pd(r[6], r[7], 0xFF);
  const __m512i i0 = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), i1 = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512d u0 = _mm512_permutex2var_pd(t0, i0, t2), u1 = _mm512_permutex2var_pd(t1, i0, t3);
  const __m512d u2 = _mm512_permutex2var_pd(t0, i1, t2), u3 = _mm512_permutex2var_pd(t1, i1, t3);
  const __m512d u4 = _mm512_permutex2var_pd(t4, i0, t6), u5 = _mm512_permutex2var_pd(t5, i0, t7);
  const __m512d u6 = _mm512_permutex2var_pd(t4, i1, t6), u7 = _mm512_permutex2var_pd(t5, i1, t7);
  const __m512i k0 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), k1 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  r[0] = _mm512_permutex2var_pd(u0, k0, u4);
  r[1] = _mm512_permutex2var_pd(u1, k0, u5);
  r[2] = _mm512_permutex2var_pd(u2, k0, u6);
  r[3] = _mm512_permutex2var_pd(u3, k0, u7);
  r[4] = _mm512_permutex2var_pd(u0, k1, u4);
  r[5] = _mm512_permutex2var_pd(u1, k1, u5);
  r[6] = _mm512_permutex2var_pd(u2, k1, u6);
  r[7] = _mm512_permutex2var_pd(u3, k1, u7);
}
#endif
} // namespace detail

/// Boundaries [part[t], part[t + 1]) of contiguous index runs holding the fractions share[t] of
/// the particles of kind `k` (a serial pass over the kinds, a few microseconds). A thread that
/// sweeps one run of the cell-sorted particles finds its neighbours in its own core's cache.
inline std::vector<std::size_t> kind_partition(const ParticleKind *kind, std::size_t n, ParticleKind k,
                                               const std::vector<double> &share)
{
  const std::size_t nt = share.size();
  std::vector<std::size_t> part(nt + 1, n);
  part[0] = 0;
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += kind[i] == k;
  std::size_t seen = 0, t = 1;
  double upto = share[0] * static_cast<double>(total); // particles of kind k before boundary t
  for (std::size_t i = 0; i < n && t < nt; ++i)
    if (kind[i] == k && static_cast<double>(++seen) > upto)
      {
        part[t] = i;
        upto += share[t++] * static_cast<double>(total);
      }
  return part;
}

/// Calls body(lo, hi) once on every thread of a parallel team, with [lo, hi) that thread's run of
/// kind_partition(kind, n, k, balance shares), and feeds each thread's time back to `balance`
/// (ThreadBalance, sph/particles.h). body returns a count; the sum over the threads is returned.
template <class Body>
std::size_t for_each_balanced_run(const ParticleKind *kind, std::size_t n, ParticleKind k, ThreadBalance &balance,
                                  Body &&body)
{
  std::vector<std::size_t> part;
  std::size_t total = 0;
#pragma omp parallel reduction(+ : total)
  {
#pragma omp single
    part = kind_partition(kind, n, k, balance.shares(static_cast<std::size_t>(omp_get_num_threads())));
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const double started = omp_get_wtime();
    total += body(part[t], part[t + 1]);
    balance.record(t, omp_get_wtime() - started);
  }
  balance.update();
  return total;
}

/// Returns the number of particle-neighbour interactions evaluated (pairs inside the support).
/// `grid` must hold the current particle order (CellGrid::index_sorted) with cells at least
/// (support radius + twice the largest displacement since the sort)/reach wide.
///
/// Neighbour fields travel in records: before the sweep every particle's x, z, +-V (negative for a
/// wall particle), rho, u, w and the first two optional fields the terms need are written to one
/// 64-byte line (ps.sweep.records). The block then loads each neighbour's line at once and transposes 8
/// lines in registers, instead of one 8-wide gather per field (measured 2.2 times cheaper for 8
/// fields on this machine); the remaining optional fields are gathered. Without AVX-512 every
/// field is gathered from its array (no records).
template <class Kernel, class... Terms>
std::size_t for_each_fluid_pair(const ParticleSet &ps, SweepScratch &scratch, const CellGrid &grid,
                                const Kernel &kernel_ref, const Terms &...terms)
{
  constexpr bool need_W = (Terms::needs_kernel_value || ...);
  constexpr unsigned need = (Terms::neighbour_fields | ... | 0u);
  constexpr bool use_records = HYFLUME_NEIGHBOUR_RECORDS;
  // Optional fields in record slots 6 and 7 (index into optional_fields, -1: none), the rest gathered.
  constexpr auto slots = [] {
    std::array<int, 2> sl{-1, -1};
    int used = 0;
    for (int f = 0; f < n_optional_fields && used < 2 && use_records; ++f)
      if (need & optional_fields[f]) sl[used++] = f;
    return sl;
  }();
  const std::size_t n = ps.size();
  // The optional fields by pointer, for the record fill and the sweep.
  auto optional_sources = [&ps] {
    return std::array<const double *, n_optional_fields>{ps.prho2.data(), ps.uv.data(), ps.wv.data(),
                                                         ps.gx.data(), ps.gz.data()};
  };
  if constexpr (use_records)
    {
      scratch.records.resize(n);
      double *rec = scratch.records.data();
      const double *x = ps.x.data(), *z = ps.z.data(), *vol = ps.vol.data(), *rho = ps.rho.data();
      const double *u = ps.u.data(), *w = ps.w.data();
      const ParticleKind *kind = ps.kind.data();
      const auto optional_source = optional_sources();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          double *line = rec + NeighbourRecords::width * i;
          line[0] = x[i];
          line[1] = z[i];
          line[2] = kind[i] == ParticleKind::fluid ? vol[i] : -vol[i];
          line[3] = rho[i];
          line[4] = u[i];
          line[5] = w[i];
          line[6] = slots[0] >= 0 ? optional_source[slots[0]][i] : 0.0;
          line[7] = slots[1] >= 0 ? optional_source[slots[1]][i] : 0.0;
        }
    }

  // Each thread takes one contiguous run of the cell-sorted particles: its neighbours' records
  // then stay in its own core's cache (interleaved chunks of 128 particles ran 1.25-1.35 times
  // slower on two threads at H/dp = 120). The runs hold the fluid shares of scratch.fluid_balance,
  // fed back from each thread's time in the sweeps before. This is for_each_balanced_run written
  // out: the sweep as the helper's lambda body ran 3-5 % slower (H/dp = 60, side by side).
  std::vector<std::size_t> part;
  ThreadBalance &balance = scratch.fluid_balance;
  std::size_t interactions = 0;
#pragma omp parallel reduction(+ : interactions)
  {
#pragma omp single
    part = kind_partition(ps.kind.data(), n, ParticleKind::fluid,
                          balance.shares(static_cast<std::size_t>(omp_get_num_threads())));
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const double started = omp_get_wtime();
    const std::size_t first = part[t], last = part[t + 1];
    const Kernel kernel = kernel_ref; // a local copy: its constants stay in registers
    const double R2 = kernel.radius * kernel.radius;
    const double *x = ps.x.data(), *z = ps.z.data();
    [[maybe_unused]] const double *vol = ps.vol.data(), *rho = ps.rho.data(); // without records
    const ParticleKind *kind = ps.kind.data();
    const auto optional_source = optional_sources();
    [[maybe_unused]] const double *rec = scratch.records.data();
    PairBlock b;
#if !HYFLUME_NEIGHBOUR_RECORDS
    // The terms read the particle arrays at j.
    b.fluid = ps.fluid.data();
    b.u = ps.u.data();
    b.w = ps.w.data();
    for (int f = 0; f < n_optional_fields; ++f) b.opt[f] = optional_source[f];
#endif
    for (std::size_t i = first; i < last; ++i)
      {
        if (kind[i] != ParticleKind::fluid) continue;
        const double xi = x[i], zi = z[i];
        std::size_t c = 0;
        grid.for_each_candidate_range(i, [&](std::uint32_t lo, std::uint32_t hi) {
          // select_within writes up to 8 slots past the count; grow by doubling (rare after the start).
          if (c + (hi - lo) + 8 > b.j.size()) b.reserve(2 * (c + (hi - lo) + 8));
          c = select_within(x, z, lo, hi, xi, zi, R2, static_cast<std::uint32_t>(i), b.j.data(), c);
        });
        interactions += c;
        // Pad the block to whole vectors with the particle itself: r_ii = 0 and u_i - u_i = 0, so
        // every term adds exact zeros there, and no loop has a scalar remainder.
        const std::size_t padded = (c + vector_doubles - 1) & ~(vector_doubles - 1);
        for (std::size_t k = c; k < padded; ++k) b.j[k] = static_cast<std::uint32_t>(i);
        c = padded;
        b.n = c;
        const std::uint32_t *bj = b.j.data();
        double *bdx = b.dx.data(), *bdz = b.dz.data(), *br2 = b.r2.data(), *bF = b.F.data(), *bW = b.W.data();
        double *bvol = b.vol.data(), *brho = b.rho.data();
#if HYFLUME_NEIGHBOUR_RECORDS
        {
          double *bxj = b.xj_copy.data(), *bzj = b.zj_copy.data(), *bfl = b.fluid_copy.data();
          // Slots 6 and 7 without a field of their own land in dx, dz, which are written below.
          double *out[8] = {bxj, bzj, bvol, brho, b.u_copy.data(), b.w_copy.data(),
                            slots[0] >= 0 ? b.opt_copy[slots[0]].data() : bdx,
                            slots[1] >= 0 ? b.opt_copy[slots[1]].data() : bdz};
          for (std::size_t k = 0; k < c; k += 8)
            {
              __m512d r[8];
#pragma GCC unroll 8
              for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(rec + NeighbourRecords::width * bj[k + l]);
              detail::transpose8x8(r);
#pragma GCC unroll 8
              for (int s = 0; s < 8; ++s) _mm512_storeu_pd(out[s] + k, r[s]);
            }
          for (int f = 0; f < n_optional_fields; ++f)
            if ((need & optional_fields[f]) && f != slots[0] && f != slots[1])
              {
                const double *src = optional_source[f];
                double *dst = b.opt_copy[f].data();
#pragma omp simd
                for (std::size_t k = 0; k < c; ++k) dst[k] = src[static_cast<std::int32_t>(bj[k])];
              }
#pragma omp simd
          for (std::size_t k = 0; k < c; ++k)
            {
              const double dx = xi - bxj[k], dz = zi - bzj[k], r2 = dx * dx + dz * dz;
              bdx[k] = dx;
              bdz[k] = dz;
              br2[k] = r2;
              // The record's signed volume: negative for a wall particle.
              const double v = bvol[k];
              bfl[k] = v > 0.0 ? 1.0 : 0.0;
              bvol[k] = std::abs(v);
              const double r = std::sqrt(r2);
              bF[k] = kernel.F_in(r);
              if constexpr (need_W) bW[k] = kernel.W_in(r);
            }
        }
#else
#pragma omp simd
        for (std::size_t k = 0; k < c; ++k)
          {
            const std::int32_t j = static_cast<std::int32_t>(bj[k]);
            const double dx = xi - x[j], dz = zi - z[j], r2 = dx * dx + dz * dz;
            bdx[k] = dx;
            bdz[k] = dz;
            br2[k] = r2;
            bvol[k] = vol[j];
            brho[k] = rho[j];
            const double r = std::sqrt(r2);
            bF[k] = kernel.F_in(r);
            if constexpr (need_W) bW[k] = kernel.W_in(r);
          }
#endif
        (terms.block(i, b), ...);
      }
    balance.record(t, omp_get_wtime() - started);
  }
  balance.update();
  return interactions;
}

/// Renormalised density gradient <grad rho>^L_i = L_i sum_j (rho_j - rho_i) grad_i W_ij V_j with
/// L_i = [sum_j r_ji (x) grad_i W_ij V_j]^-1 (Randles & Libersky 1996; Antuono et al. 2010;
/// used in the delta-SPH diffusive term, seed eq. 3.39). Also stores lambda_i, the smallest
/// eigenvalue of L_i^-1: 1 in the bulk, about 1/2 at the free surface, 0 for a lone particle.
struct DensityGradientTerm
{
  static constexpr bool needs_kernel_value = false;
  static constexpr unsigned neighbour_fields = 0;
  const double *rho;
  double *gx, *gz, *lambda;
  void block(std::size_t i, const PairBlock &b) const
  {
    double bxx = 0, bxz = 0, bzz = 0, sx = 0, sz = 0;
    const double ri = rho[i];
    const double *DX = b.dx.data(), *DZ = b.dz.data(), *F = b.F.data();
    const double *VOL = b.vol.data(), *RHO = b.rho.data();
    HYFLUME_FOR_EACH_PAIR(b, "omp simd reduction(+ : bxx, bxz, bzz, sx, sz)", {
      const double vf = VOL[k] * F[k], dx = DX[k], dz = DZ[k];
      // r_ji (x) grad_i W = -F r_ij (x) r_ij: symmetric positive definite.
      bxx -= vf * dx * dx;
      bxz -= vf * dx * dz;
      bzz -= vf * dz * dz;
      const double d = (RHO[k] - ri) * vf;
      sx += d * dx;
      sz += d * dz;
    })
    const double det = bxx * bzz - bxz * bxz;
    const double tr = bxx + bzz, lmin = 0.5 * tr - std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    lambda[i] = lmin;
    // Too few neighbours (a splash droplet) to invert: no gradient correction there.
    if (lmin < 0.1)
      {
        gx[i] = gz[i] = 0;
        return;
      }
    const double inv = 1.0 / det;
    gx[i] = inv * (bzz * sx - bxz * sz);
    gz[i] = inv * (-bxz * sx + bxx * sz);
  }
};

/// Particle shifting of the delta+-SPH model (Sun, Colagrossi, Marrone & Zhang 2017, CMAME 315):
/// the shifting direction -grad C_i with grad C_i = sum_j [1 + R (W_ij/W(dp))^n] grad_i W_ij V_j,
/// R = 0.2, n = 4, over fluid and wall neighbours, so that particles drift from crowded to sparse
/// regions and away from walls they come too close to. With lambda_i from DensityGradientTerm
/// (which must come first in the same sweep): lambda >= 0.9, bulk: full shift; 0.4 <= lambda <
/// 0.9, the free-surface zone: shift projected on the surface tangent (the normal n = grad C/|grad C|
/// points into the fluid), so that no particle is pushed out of the surface and thin jets are not
/// stretched; lambda < 0.4, splash: none. (Sun et al. use 0.55 plus the neighbours of surface
/// particles; a single wider threshold needs no second sweep.)
struct ShiftingTerm
{
  static constexpr bool needs_kernel_value = true;
  static constexpr unsigned neighbour_fields = 0;
  static constexpr double surface_lambda = 0.9, splash_lambda = 0.4;
  const double *lambda;
  double *sx, *sz;
  double inv_w_dp; // 1 / W(dp)
  void block(std::size_t i, const PairBlock &b) const
  {
    double cx = 0, cz = 0;
    const double *DX = b.dx.data(), *DZ = b.dz.data(), *F = b.F.data(), *W = b.W.data();
    const double *VOL = b.vol.data();
    HYFLUME_FOR_EACH_PAIR(b, "omp simd reduction(+ : cx, cz)", {
      const double q = W[k] * inv_w_dp, q2 = q * q;
      const double c = (1.0 + 0.2 * q2 * q2) * VOL[k] * F[k];
      cx += c * DX[k];
      cz += c * DZ[k];
    })
    const double l = lambda[i];
    double dx = -cx, dz = -cz;
    if (l < splash_lambda)
      dx = dz = 0;
    else if (l < surface_lambda)
      {
        const double n2 = cx * cx + cz * cz;
        if (n2 > 0)
          {
            const double inv = 1.0 / std::sqrt(n2), nx = cx * inv, nz = cz * inv;
            const double dn = dx * nx + dz * nz;
            dx -= dn * nx;
            dz -= dn * nz;
          }
      }
    sx[i] = dx;
    sz[i] = dz;
  }
};

/// Momentum equation (seed eq. 3.29): symmetric pressure gradient (eq. 3.14), Monaghan artificial
/// viscosity (eq. 3.32), Morris et al. (1997) laminar viscosity (eq. 3.28) when `laminar`, gravity,
/// and the XSPH velocity correction (eq. 3.33). Uses the per-particle p/rho^2 prepared by the
/// scheme; in a fluid-wall pair only positive pressures act (walls push and never pull), or a thin
/// jet in tension would be sucked into the dummy layers.
template <bool laminar>
struct MomentumTerm
{
  static constexpr bool needs_kernel_value = true; // for XSPH
  static constexpr unsigned neighbour_fields = nf_velocity | nf_prho2 | (laminar ? nf_uv | nf_wv : 0u);
  // prho2: p/rho^2 of fluid particles, max(p, 0)/rho^2 of wall particles; prho2_push: max(p, 0)/rho^2.
  const double *rho, *prho2, *prho2_push, *u, *w, *uv, *wv;
  double *ax, *az, *xu, *xw;
  double h, c0, alpha, beta, nu, xsph, gravity;
  void block(std::size_t i, const PairBlock &b) const
  {
    double sax = 0, saz = 0, sxu = 0, sxw = 0;
    const double ri = rho[i], ui = u[i], wi = w[i], uvi = uv[i], wvi = wv[i];
    const double pi = prho2[i], pushi = prho2_push[i];
    const double eta2 = 0.01 * h * h, ac = alpha * c0;
    const double *DX = b.dx.data(), *DZ = b.dz.data(), *R2 = b.r2.data(), *F = b.F.data(),
                 *W = b.W.data();
    const double *VOL = b.vol.data(), *RHO = b.rho.data(), *FL = b.fluid, *U = b.u, *WJ = b.w,
                 *P = b.field(nf_prho2);
    [[maybe_unused]] const double *UV = b.field(nf_uv), *WV = b.field(nf_wv);
    HYFLUME_FOR_EACH_PAIR(b, "omp simd reduction(+ : sax, saz, sxu, sxw)", {
        const double fj = FL[m], rj = RHO[k], mj = VOL[k] * rj;
        const double dx = DX[k], dz = DZ[k], r2 = R2[k], Fk = F[k];
        // Fluid pair: p_i/rho_i^2 + p_j/rho_j^2; wall pair: their positive parts.
        const double pij = P[m] + fj * pi + (1.0 - fj) * pushi;
        const double inv_rr = 1.0 / (r2 + eta2), inv_rs = 1.0 / (ri + rj);
        const double udx = ui - U[m], wdz = wi - WJ[m];
        // Monaghan artificial viscosity, only for approaching pairs.
        const double mu = h * std::min(udx * dx + wdz * dz, 0.0) * inv_rr;
        const double PI = (-ac * mu + beta * mu * mu) * 2.0 * inv_rs;
        const double coeff = -mj * (pij + PI) * Fk;
        sax += coeff * dx;
        saz += coeff * dz;
        if constexpr (laminar)
          {
            const double visc = 4.0 * nu * mj * inv_rs * Fk * r2 * inv_rr;
            sax += visc * (uvi - UV[m]);
            saz += visc * (wvi - WV[m]);
          }
        const double cx = xsph * fj * mj * 2.0 * inv_rs * W[k];
        sxu -= cx * udx;
        sxw -= cx * wdz;
    })
    ax[i] = sax;
    az[i] = saz - gravity;
    xu[i] = sxu;
    xw[i] = sxw;
  }
};

/// Continuity equation with the delta-SPH diffusive term (seed eq. 3.38; Antuono et al. 2010,
/// Marrone et al. 2011):
///   D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij + delta h c0 sum_j psi_ij . grad_i W_ij V_j,
///   psi_ij = 2 (rho_j - rho_i) r_ji/|r_ji|^2 - (<grad rho>^L_i + <grad rho>^L_j).
/// With grad_i W = F r_ij the first part of psi.gradW is -2 F (rho_j - rho_i): no division by r^2.
/// A wall neighbour has no gradient of its own; it takes that of i, which keeps the term zero for a
/// linear (hydrostatic) density field.
struct ContinuityTerm
{
  static constexpr bool needs_kernel_value = false;
  static constexpr unsigned neighbour_fields = nf_velocity | nf_gx | nf_gz;
  const double *rho, *u, *w, *gx, *gz;
  double *drho;
  double diffusion; // delta h c0
  void block(std::size_t i, const PairBlock &b) const
  {
    double d = 0;
    const double ri = rho[i], ui = u[i], wi = w[i], gxi = gx[i], gzi = gz[i];
    const double *DX = b.dx.data(), *DZ = b.dz.data(), *F = b.F.data();
    const double *VOL = b.vol.data(), *RHO = b.rho.data(), *FL = b.fluid, *U = b.u, *WJ = b.w,
                 *GX = b.field(nf_gx), *GZ = b.field(nf_gz);
    HYFLUME_FOR_EACH_PAIR(b, "omp simd reduction(+ : d)", {
        const double fj = FL[m], dx = DX[k], dz = DZ[k];
        const double gsx = gxi + fj * GX[m] + (1.0 - fj) * gxi;
        const double gsz = gzi + fj * GZ[m] + (1.0 - fj) * gzi;
        const double psi_dot = -2.0 * (RHO[k] - ri) - (gsx * dx + gsz * dz);
        // m_j = V_j rho_j.
        d += VOL[k] * (RHO[k] * ((ui - U[m]) * dx + (wi - WJ[m]) * dz) + diffusion * psi_dot) * F[k];
    })
    drho[i] = d;
  }
};
} // namespace hyflume::sph
