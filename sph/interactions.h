// Pairwise interaction terms and the sweep that applies them.
//
// Each physical effect is a small struct (a "term"): `own(i)` takes what it needs of particle i,
// `pair(sums, own, p)` adds the contribution of one neighbour (or of a vector of neighbours) to
// its running sums, and `finish(i, own, sums)` stores the result once all neighbours of i are in.
// The pair code is written once as a template on the value type V: `double` for one pair, or
// lanes::vec, a GCC vector of vector_doubles pairs.
//
// `for_each_fluid_pair()` applies any pack of terms in one sweep: for each fluid particle it
// selects the neighbours inside the support from the rows of cells around the particle
// (contiguous in the cell-sorted arrays, filtered by select_within; no per-particle list is
// built or stored), then walks them a vector at a time, computing the pair geometry and kernel
// values once for all terms and handing them to each term. With AVX-512 the neighbours' fields
// come from per-particle 64-byte records, one cache-line load per neighbour and an in-register
// transpose, and everything the terms see of a pair stays in registers (no pair block is
// written or read back; measured in docs/performance.md). Without AVX-512 the pair geometry and
// kernel values go through a small block of arrays and the neighbours' fields are read from the
// particle arrays. The sweep is a gather (each particle sums over its own neighbours, no
// atomics) parallelised with OpenMP. Everything is inlined: no virtual call or std::function
// runs per pair.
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
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace hyflume::sph {

#if defined(__AVX512F__)
/// With AVX-512 the sweeps read every field of a neighbour from its record (below). Without it,
/// gathers from the particle arrays cost less than a copy into records (measured with SSE2 and
/// AVX2 on this machine).
#define HYFLUME_NEIGHBOUR_RECORDS 1
#else
#define HYFLUME_NEIGHBOUR_RECORDS 0
#endif
/// Doubles per vector register of the build (the pair lists are padded to whole vectors).
#if defined(__AVX512F__)
inline constexpr std::size_t vector_doubles = 8; // also the 8 lines of a record transpose
#elif defined(__AVX__)
inline constexpr std::size_t vector_doubles = 4;
#else
inline constexpr std::size_t vector_doubles = 2;
#endif

namespace lanes {
/// vector_doubles pairs side by side (GCC vector extension; with AVX-512 the same type as __m512d).
typedef double vec __attribute__((vector_size(8 * vector_doubles)));
inline double min(double a, double b) { return std::min(a, b); }
inline vec min(vec a, double b)
{
  const vec bv = vec{} + b;
  return bv < a ? bv : a; // std::min(a, b) lane by lane
}
inline double sum(double v) { return v; }
inline double sum(const vec &v)
{
  double s = 0;
  for (std::size_t l = 0; l < vector_doubles; ++l) s += v[l];
  return s;
}
} // namespace lanes

/// Neighbour fields a term may read besides position, volume, density and kind (bit mask).
enum NeighbourField : unsigned {
  nf_velocity = 1,  ///< u, w
  nf_prho2 = 2,     ///< p/rho^2
  nf_uv = 4,        ///< uv, wv (laminar viscous velocity; a fluid particle's is its velocity u, w,
  nf_wv = 8,        ///< DeltaSphScheme::wall_boundary)
  nf_gx = 16,       ///< renormalised density gradient
  nf_gz = 32,
  nf_velocity_div = 64, ///< u, w of the pair taken from u_div, w_div: the velocity the divergence
                        ///< sees (a dummy wall particle: the wall's own). One sweep sees one velocity.
};
/// Fields with a place of their own in a neighbour record's two free slots, in the order they
/// claim them.
inline constexpr NeighbourField optional_fields[] = {nf_prho2, nf_uv, nf_wv, nf_gx, nf_gz};
inline constexpr int n_optional_fields = 5;

constexpr int optional_slot(NeighbourField f)
{
  for (int s = 0; s < n_optional_fields; ++s)
    if (optional_fields[s] == f) return s;
  return -1;
}

/// What a term sees of one pair (V = double) or of vector_doubles pairs (V = lanes::vec): the
/// geometry, the kernel values, the neighbour's volume, density, kind and velocity, and the
/// optional fields its pack of terms asked for.
template <class V>
struct Pair
{
  V dx, dz, r2; // r_ij = r_i - r_j and |r_ij|^2
  V F, W;       // W'(r)/r and W(r) (W only when a term needs it)
  V vol, rho;   // V_j and rho_j
  V fluid;      // 1 (fluid) or 0 (wall)
  V u, w;       // u_j
  V opt[n_optional_fields];
  template <NeighbourField f>
  const V &field() const
  {
    static_assert(optional_slot(f) >= 0);
    return opt[optional_slot(f)];
  }
};

/// Without records: the neighbours of one particle inside the kernel support, their pair
/// geometry, kernel values, volume and density, computed once per sweep for all terms. With
/// records only `j` is used.
struct PairBlock
{
  std::vector<std::uint32_t> j;
  std::vector<double> dx, dz, r2, F, W, vol, rho;
  void reserve(std::size_t m)
  {
    if (j.size() >= m) return;
    j.resize(m);
    if (!HYFLUME_NEIGHBOUR_RECORDS)
      for (auto *v : {&dx, &dz, &r2, &F, &W, &vol, &rho}) v->resize(m);
  }
};

namespace detail {
#if defined(__AVX512F__)
/// Loads the 8 records rec[j[0..7]] (8 doubles each) transposed: lane l of r[f] is field f of
/// record j[l]. The first step of the transpose is done by the loads: each register is built from
/// the halves of two records (a 256-bit load and a 256-bit insert), so that only a 4 x 4 transpose
/// within the 256-bit halves is left: in-lane unpacks, then single-source 128-bit block shuffles
/// and blends, where a full 8 x 8 transpose of 8 line loads takes 24 two-source shuffles. Measured
/// 0.47 against 0.70 ns per record on this machine (AMD Zen 5; build/bench/record_transpose,
/// docs/performance.md). The masked forms with all lanes set compile to the plain
/// instructions; they avoid GCC 12's false -Wmaybe-uninitialized on the unmasked intrinsics.
inline void load_transposed(const double *rec, const std::uint32_t *j, __m512d r[8])
{
  static_assert(NeighbourRecords::width == 8);
  constexpr __mmask8 all = 0xFF;
  __m512d lo[4], hi[4]; // lo[l]: fields 0-3 of record j[l] (low half) and of j[l + 4] (high half)
#pragma GCC unroll 4
  for (int l = 0; l < 4; ++l)
    {
      const double *a = rec + NeighbourRecords::width * j[l], *b = rec + NeighbourRecords::width * j[l + 4];
      const __m512d a_lo = _mm512_castpd256_pd512(_mm256_load_pd(a));
      const __m512d a_hi = _mm512_castpd256_pd512(_mm256_load_pd(a + 4));
      lo[l] = _mm512_mask_insertf64x4(a_lo, all, a_lo, _mm256_load_pd(b), 1);
      hi[l] = _mm512_mask_insertf64x4(a_hi, all, a_hi, _mm256_load_pd(b + 4), 1);
    }
  // 4 x 4 transpose in each 256-bit half: out[f] = field f of records 0-3 | of records 4-7.
  auto transpose4 = [all](const __m512d *x, __m512d *out) {
    const __m512d s0 = _mm512_mask_unpacklo_pd(x[0], all, x[0], x[1]); // f0 of x0 x1, f2 of x0 x1
    const __m512d s1 = _mm512_mask_unpackhi_pd(x[0], all, x[0], x[1]); // f1, f3
    const __m512d s2 = _mm512_mask_unpacklo_pd(x[2], all, x[2], x[3]);
    const __m512d s3 = _mm512_mask_unpackhi_pd(x[2], all, x[2], x[3]);
    // 128-bit blocks: out[0] = (s0.0, s2.0, s0.2, s2.2), out[2] = (s0.1, s2.1, s0.3, s2.3).
    out[0] = _mm512_mask_blend_pd(0xCC, s0, _mm512_mask_shuffle_f64x2(s2, all, s2, s2, 0xA0));
    out[1] = _mm512_mask_blend_pd(0xCC, s1, _mm512_mask_shuffle_f64x2(s3, all, s3, s3, 0xA0));
    out[2] = _mm512_mask_blend_pd(0xCC, _mm512_mask_shuffle_f64x2(s0, all, s0, s0, 0xF5), s2);
    out[3] = _mm512_mask_blend_pd(0xCC, _mm512_mask_shuffle_f64x2(s1, all, s1, s1, 0xF5), s3);
  };
  transpose4(lo, r);
  transpose4(hi, r + 4);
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

namespace detail {
/// Hands one pair (or one vector of pairs) to every term of a sweep, with its own sums.
template <class V, class Owns, class Sums, class... Terms, std::size_t... I>
inline void add_pair(std::index_sequence<I...>, const Pair<V> &p, const Owns &owns, Sums &sums,
                     const Terms &...terms)
{
  (terms.pair(std::get<I>(sums).data(), std::get<I>(owns), p), ...);
}
/// Adds up each term's vector sums and lets the terms store their results, in the order of the
/// pack (a later term may read what an earlier one stored for the same particle).
template <class Owns, class Sums, class... Terms, std::size_t... I>
inline void finish_terms(std::index_sequence<I...>, std::size_t i, const Owns &owns, const Sums &sums,
                         const Terms &...terms)
{
  auto finish = [i](const auto &term, const auto &own, const auto &vsums) {
    std::array<double, std::tuple_size_v<std::decay_t<decltype(vsums)>>> s;
    for (std::size_t n = 0; n < s.size(); ++n) s[n] = lanes::sum(vsums[n]);
    term.finish(i, own, s.data());
  };
  (finish(terms, std::get<I>(owns), std::get<I>(sums)), ...);
}
/// Kernel values of vector_doubles pairs (F and/or W, as asked): in vector form where the kernel
/// has one (Wendland C2, the default), lane by lane otherwise.
template <bool need_F, bool need_W, class Kernel>
inline void kernel_values(const Kernel &kernel, const lanes::vec &r, lanes::vec &F, lanes::vec &W)
{
  if constexpr (Kernel::vector_form)
    {
      if constexpr (need_F) F = kernel.F_in(r);
      if constexpr (need_W) W = kernel.W_in(r);
    }
  else
    {
      double f[vector_doubles] = {}, w[vector_doubles] = {};
      for (std::size_t l = 0; l < vector_doubles; ++l)
        {
          if constexpr (need_F) f[l] = kernel.F_in(r[l]);
          if constexpr (need_W) w[l] = kernel.W_in(r[l]);
        }
      std::memcpy(&F, f, sizeof F);
      std::memcpy(&W, w, sizeof W);
    }
}
inline lanes::vec load(const double *p)
{
  lanes::vec v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline lanes::vec gather(const double *src, const std::uint32_t *j)
{
  lanes::vec v;
  for (std::size_t l = 0; l < vector_doubles; ++l) v[l] = src[j[l]];
  return v;
}
} // namespace detail

/// Returns the number of particle-neighbour interactions evaluated (pairs inside the support).
/// `grid` must hold the current particle order (CellGrid::index_sorted) with cells at least
/// (support radius + the largest displacement since the sort)/reach wide: the candidates come from
/// the block of cells around each particle's current cell (CellGrid::for_each_candidate_range).
///
/// Neighbour fields travel in records: before the sweep every particle's x, z, +-V (negative for a
/// wall particle), rho, u, w and the first two optional fields the terms need are written to one
/// 64-byte line (ps.sweep.records). The sweep then loads 8 neighbours' lines at once and transposes
/// them in registers, instead of one 8-wide gather per field (measured 2.2 times cheaper for 8
/// fields on this machine); the remaining optional fields are gathered. Without AVX-512 every
/// field is gathered from its array (no records).
template <class Kernel, class... Terms>
std::size_t for_each_fluid_pair(const ParticleSet &ps, SweepScratch &scratch, const CellGrid &grid,
                                const Kernel &kernel_ref, const Terms &...terms)
{
  constexpr bool need_W = (Terms::needs_kernel_value || ...);
  constexpr unsigned need = (Terms::neighbour_fields | ... | 0u);
  constexpr bool use_records = HYFLUME_NEIGHBOUR_RECORDS;
  // The neighbours' u, w: their velocity, or the velocity the divergence sees (nf_velocity_div).
  constexpr bool div_velocity = (need & nf_velocity_div) != 0;
  static_assert(!(div_velocity && (need & nf_velocity)), "a sweep sees one velocity of its neighbours");
  const double *u_source = div_velocity ? ps.u_div.data() : ps.u.data();
  const double *w_source = div_velocity ? ps.w_div.data() : ps.w.data();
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
      const double *u = u_source, *w = w_source;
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
  const auto term_index = std::index_sequence_for<Terms...>{};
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
    const ParticleKind *kind = ps.kind.data();
    const auto optional_source = optional_sources();
    [[maybe_unused]] const double *rec = scratch.records.data();
    PairBlock b;
    for (std::size_t i = first; i < last; ++i)
      {
        if (kind[i] != ParticleKind::fluid) continue;
        const double xi = x[i], zi = z[i];
        std::size_t c = 0;
        grid.for_each_candidate_range(xi, zi, [&](std::uint32_t lo, std::uint32_t hi) {
          // select_within writes up to 8 slots past the count; grow by doubling (rare after the start).
          if (c + (hi - lo) + 8 > b.j.size()) b.reserve(2 * (c + (hi - lo) + 8));
          c = select_within(x, z, lo, hi, xi, zi, R2, static_cast<std::uint32_t>(i), b.j.data(), c);
        });
        interactions += c;
        // Pad the list to whole vectors with the particle itself: r_ii = 0 and u_i - u_i = 0, so
        // every term adds exact zeros there, and no loop has a scalar remainder. One store of a
        // whole vector of copies past the count (select_within leaves 8 slots there): a loop up
        // to the padded count, 0-7 copies, mispredicted its end for most particles (7 % of the
        // continuity sweep in `perf`; docs/performance.md).
        const std::size_t padded = (c + vector_doubles - 1) & ~(vector_doubles - 1);
        std::uint32_t *pad = b.j.data() + c;
#pragma GCC unroll 8
        for (std::size_t k = 0; k < vector_doubles; ++k) pad[k] = static_cast<std::uint32_t>(i);
        c = padded;
        const std::uint32_t *bj = b.j.data();
        const auto owns = std::make_tuple(terms.own(i)...);
        std::tuple<std::array<lanes::vec, Terms::n_sums>...> sums{};
#if HYFLUME_NEIGHBOUR_RECORDS
        // Everything a term sees of 8 pairs is computed in registers from the 8 records.
        const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
        for (std::size_t k = 0; k < c; k += 8)
          {
            __m512d r[8];
            detail::load_transposed(rec, bj + k, r);
            Pair<lanes::vec> p;
            p.dx = xi - r[0];
            p.dz = zi - r[1];
            p.r2 = p.dx * p.dx + p.dz * p.dz;
            // The record's signed volume: negative for a wall particle.
            const __mmask8 fluid_lanes = _mm512_cmp_pd_mask(r[2], zero, _CMP_GT_OQ);
            p.fluid = _mm512_maskz_mov_pd(fluid_lanes, one);
            p.vol = _mm512_abs_pd(r[2]);
            p.rho = r[3];
            p.u = r[4];
            p.w = r[5];
            if constexpr (slots[0] >= 0) p.opt[slots[0]] = r[6];
            if constexpr (slots[1] >= 0) p.opt[slots[1]] = r[7];
            const __m256i jv = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(bj + k));
            auto gather_rest = [&](auto field) {
              constexpr int f = decltype(field)::value;
              constexpr NeighbourField nf = optional_fields[f];
              if constexpr ((need & nf) && f != slots[0] && f != slots[1])
                {
                  if constexpr ((nf == nf_uv || nf == nf_wv) && (need & nf_velocity))
                    {
                      // A fluid neighbour's viscous velocity is its velocity, already in the
                      // record: gather the wall lanes only, and only when there are any (most
                      // particles have no wall neighbour; the 8-wide gather cost 5 % of the
                      // momentum sweep).
                      const lanes::vec velocity = nf == nf_uv ? p.u : p.w; // the neighbour's
                      const __mmask8 walls = static_cast<__mmask8>(~fluid_lanes);
                      p.opt[f] = walls ? _mm512_mask_i32gather_pd(velocity, walls, jv, optional_source[f], 8) : velocity;
                    }
                  else
                    p.opt[f] = _mm512_mask_i32gather_pd(zero, 0xFF, jv, optional_source[f], 8);
                }
            };
            gather_rest(std::integral_constant<int, 0>{});
            gather_rest(std::integral_constant<int, 1>{});
            gather_rest(std::integral_constant<int, 2>{});
            gather_rest(std::integral_constant<int, 3>{});
            gather_rest(std::integral_constant<int, 4>{});
            static_assert(n_optional_fields == 5);
            detail::kernel_values<true, need_W>(kernel, _mm512_mask_sqrt_pd(zero, 0xFF, p.r2), p.F, p.W);
            detail::add_pair(term_index, p, owns, sums, terms...);
          }
#else
        double *bdx = b.dx.data(), *bdz = b.dz.data(), *br2 = b.r2.data(), *bF = b.F.data(), *bW = b.W.data();
        double *bvol = b.vol.data(), *brho = b.rho.data();
        const double *vol = ps.vol.data(), *rho = ps.rho.data();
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
        for (std::size_t k = 0; k < c; k += vector_doubles)
          {
            Pair<lanes::vec> p;
            p.dx = detail::load(bdx + k);
            p.dz = detail::load(bdz + k);
            p.r2 = detail::load(br2 + k);
            p.F = detail::load(bF + k);
            if constexpr (need_W) p.W = detail::load(bW + k);
            p.vol = detail::load(bvol + k);
            p.rho = detail::load(brho + k);
            p.fluid = detail::gather(ps.fluid.data(), bj + k);
            if constexpr ((need & (nf_velocity | nf_velocity_div)) != 0)
              {
                p.u = detail::gather(u_source, bj + k);
                p.w = detail::gather(w_source, bj + k);
              }
            for (int f = 0; f < n_optional_fields; ++f)
              if (need & optional_fields[f]) p.opt[f] = detail::gather(optional_source[f], bj + k);
            detail::add_pair(term_index, p, owns, sums, terms...);
          }
#endif
        detail::finish_terms(term_index, i, owns, sums, terms...);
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
  static constexpr std::size_t n_sums = 5; // L^-1 (xx, xz, zz) and the gradient sum (x, z)
  const double *rho;
  double *gx, *gz, *lambda;
  struct Own
  {
    double ri;
  };
  Own own(std::size_t i) const { return {rho[i]}; }
  template <class V>
  void pair(V *s, const Own &o, const Pair<V> &p) const
  {
    const V vf = p.vol * p.F;
    // r_ji (x) grad_i W = -F r_ij (x) r_ij: symmetric positive definite.
    s[0] -= vf * p.dx * p.dx;
    s[1] -= vf * p.dx * p.dz;
    s[2] -= vf * p.dz * p.dz;
    const V d = (p.rho - o.ri) * vf;
    s[3] += d * p.dx;
    s[4] += d * p.dz;
  }
  void finish(std::size_t i, const Own &, const double *s) const
  {
    const double bxx = s[0], bxz = s[1], bzz = s[2], sx = s[3], sz = s[4];
    const double det = bxx * bzz - bxz * bxz;
    const double tr = bxx + bzz, lmin = 0.5 * tr - std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    lambda[i] = lmin;
    // Too few neighbours (a splash droplet) to invert: no gradient correction there.
    if (lmin < lone_particle_lambda)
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
  static constexpr std::size_t n_sums = 2; // grad C
  static constexpr double surface_lambda = 0.9, splash_lambda = 0.4;
  const double *lambda;
  double *sx, *sz;
  double inv_w_dp; // 1 / W(dp)
  struct Own
  {
  };
  Own own(std::size_t) const { return {}; }
  /// Sun et al.'s weight of a pair, 1 + R q^n with q = W_ij/W(dp), R = 0.2, n = 4 (also in the
  /// lattice stability analysis of DeltaSphScheme::shifting_stiffness).
  template <class V>
  static V pair_weight(V q)
  {
    const V q2 = q * q;
    return 1.0 + 0.2 * q2 * q2;
  }
  template <class V>
  void pair(V *s, const Own &, const Pair<V> &p) const
  {
    const V c = pair_weight(p.W * inv_w_dp) * p.vol * p.F;
    s[0] += c * p.dx;
    s[1] += c * p.dz;
  }
  void finish(std::size_t i, const Own &, const double *s) const
  {
    const double cx = s[0], cz = s[1];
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
  static constexpr std::size_t n_sums = 4; // acceleration (x, z), XSPH correction (x, z)
  // prho2: p/rho^2 of fluid particles, max(p, 0)/rho^2 of wall particles; prho2_push: max(p, 0)/rho^2.
  const double *rho, *prho2, *prho2_push, *u, *w, *uv, *wv;
  double *ax, *az, *xu, *xw;
  double h, c0, alpha, beta, nu, xsph, gravity;
  struct Own
  {
    double ri, ui, wi, uvi, wvi, pi, pushi;
  };
  Own own(std::size_t i) const { return {rho[i], u[i], w[i], uv[i], wv[i], prho2[i], prho2_push[i]}; }
  template <class V>
  void pair(V *s, const Own &o, const Pair<V> &p) const
  {
    const double eta2 = 0.01 * h * h, ac = alpha * c0;
    const V fj = p.fluid, rj = p.rho, mj = p.vol * rj;
    // Fluid pair: p_i/rho_i^2 + p_j/rho_j^2; wall pair: their positive parts.
    const V pij = p.template field<nf_prho2>() + fj * o.pi + (1.0 - fj) * o.pushi;
    const V inv_rr = 1.0 / (p.r2 + eta2), inv_rs = 1.0 / (o.ri + rj);
    const V udx = o.ui - p.u, wdz = o.wi - p.w;
    // Monaghan artificial viscosity, only for approaching pairs.
    const V mu = h * lanes::min(udx * p.dx + wdz * p.dz, 0.0) * inv_rr;
    const V PI = (-ac * mu + beta * mu * mu) * 2.0 * inv_rs;
    const V coeff = -mj * (pij + PI) * p.F;
    s[0] += coeff * p.dx;
    s[1] += coeff * p.dz;
    if constexpr (laminar)
      {
        const V visc = 4.0 * nu * mj * inv_rs * p.F * p.r2 * inv_rr;
        s[0] += visc * (o.uvi - p.template field<nf_uv>());
        s[1] += visc * (o.wvi - p.template field<nf_wv>());
      }
    const V cx = xsph * fj * mj * 2.0 * inv_rs * p.W;
    s[2] -= cx * udx;
    s[3] -= cx * wdz;
  }
  void finish(std::size_t i, const Own &, const double *s) const
  {
    ax[i] = s[0];
    az[i] = s[1] - gravity;
    xu[i] = s[2];
    xw[i] = s[3];
  }
};

/// Continuity equation with the delta-SPH diffusive term (seed eq. 3.38; Antuono et al. 2010,
/// Marrone et al. 2011):
///   D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij + delta h c0 sum_j psi_ij . grad_i W_ij V_j,
///   psi_ij = 2 (rho_j - rho_i) r_ji/|r_ji|^2 - (<grad rho>^L_i + <grad rho>^L_j).
/// With grad_i W = F r_ij the first part of psi.gradW is -2 F (rho_j - rho_i): no division by r^2.
/// A wall neighbour has no gradient of its own; it takes that of i, which keeps the term zero for a
/// linear (hydrostatic) density field. The neighbour's velocity is its divergence velocity u_div:
/// a dummy wall particle shows the wall's own velocity, with which it moves, so that the sum is the
/// time derivative of sum_j m_j W_ij at walls too (docs/theory.md, "Walls").
struct ContinuityTerm
{
  static constexpr bool needs_kernel_value = false;
  static constexpr unsigned neighbour_fields = nf_velocity_div | nf_gx | nf_gz;
  static constexpr std::size_t n_sums = 1;
  const double *rho, *u, *w, *gx, *gz;
  double *drho;
  double diffusion; // delta h c0
  struct Own
  {
    double ri, ui, wi, gxi, gzi;
  };
  Own own(std::size_t i) const { return {rho[i], u[i], w[i], gx[i], gz[i]}; }
  template <class V>
  void pair(V *s, const Own &o, const Pair<V> &p) const
  {
    const V fj = p.fluid;
    const V gsx = o.gxi + fj * p.template field<nf_gx>() + (1.0 - fj) * o.gxi;
    const V gsz = o.gzi + fj * p.template field<nf_gz>() + (1.0 - fj) * o.gzi;
    const V psi_dot = -2.0 * (p.rho - o.ri) - (gsx * p.dx + gsz * p.dz);
    // m_j = V_j rho_j.
    s[0] += p.vol * (p.rho * ((o.ui - p.u) * p.dx + (o.wi - p.w) * p.dz) + diffusion * psi_dot) * p.F;
  }
  void finish(std::size_t i, const Own &, const double *s) const { drho[i] = s[0]; }
};
} // namespace hyflume::sph
