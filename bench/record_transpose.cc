// Micro-benchmark of the neighbour-record load of the SPH sweeps (AVX-512 builds only).
//
// A sweep loads the 64-byte records of 8 neighbours and transposes them in registers, so that
// lane l of field f holds field f of neighbour l (sph/interactions.h, detail::load_transposed).
// This program times that load against the full in-register 8 x 8 transpose of 8 line loads it
// replaced (24 two-source shuffles; stop 18), on indices spread as in the cell-sorted arrays
// (+-200 around a moving index), with a throughput-bound use of all 8 fields. It checks that both
// give the same lanes, then prints ns per record for each, alternating, ROUNDS times.
//
//   build/bench/record_transpose [ROUNDS]
#include "sph/interactions.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#if defined(__AVX512F__)
namespace {
using namespace hyflume::sph;

/// The stop-18 load: 8 full-line loads, then an in-register 8 x 8 transpose.
[[gnu::always_inline]] inline void load_full_transpose(const double *rec, const std::uint32_t *j, __m512d r[8])
{
  constexpr __mmask8 all = 0xFF;
  for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(rec + NeighbourRecords::width * j[l]);
  const __m512d t0 = _mm512_mask_unpacklo_pd(r[0], all, r[0], r[1]), t1 = _mm512_mask_unpackhi_pd(r[0], all, r[0], r[1]);
  const __m512d t2 = _mm512_mask_unpacklo_pd(r[2], all, r[2], r[3]), t3 = _mm512_mask_unpackhi_pd(r[2], all, r[2], r[3]);
  const __m512d t4 = _mm512_mask_unpacklo_pd(r[4], all, r[4], r[5]), t5 = _mm512_mask_unpackhi_pd(r[4], all, r[4], r[5]);
  const __m512d t6 = _mm512_mask_unpacklo_pd(r[6], all, r[6], r[7]), t7 = _mm512_mask_unpackhi_pd(r[6], all, r[6], r[7]);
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

template <class Load>
double ns_per_record(const double *rec, const std::vector<std::uint32_t> &js, int reps, Load &&load, double &check)
{
  __m512d acc[4] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  const __m512d xi = _mm512_set1_pd(1.5);
  const auto t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < reps; ++rep)
    for (std::size_t k = 0; k < js.size(); k += 8)
      {
        __m512d r[8];
        load(rec, js.data() + k, r);
        // Independent sums of all 8 fields: throughput, not one dependency chain, bounds the loop.
        const __m512d dx = _mm512_sub_pd(r[0], xi), dz = _mm512_sub_pd(r[1], xi);
        acc[0] = _mm512_fmadd_pd(_mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dz, dz)), r[2], acc[0]);
        acc[1] = _mm512_fmadd_pd(r[3], r[4], acc[1]);
        acc[2] = _mm512_fmadd_pd(r[5], r[6], acc[2]);
        acc[3] = _mm512_add_pd(r[7], acc[3]);
      }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const __m512d &a : acc)
    {
      double lanes[8];
      _mm512_storeu_pd(lanes, a);
      for (double v : lanes) check += v;
    }
  return s / (static_cast<double>(reps) * static_cast<double>(js.size())) * 1e9;
}
} // namespace

int main(int argc, char **argv)
{
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 6;
  const std::size_t n = 40000, per_particle = 96;
  NeighbourRecords records;
  records.resize(n);
  double *rec = records.data();
  for (std::size_t i = 0; i < NeighbourRecords::width * n; ++i) rec[i] = 0.001 * static_cast<double>(i);
  std::vector<std::uint32_t> js(per_particle * 1000);
  std::mt19937 gen(1);
  for (std::size_t k = 0; k < js.size(); ++k)
    js[k] = static_cast<std::uint32_t>((20000 + (k / per_particle) * 8 + gen() % 400 - 200) % n);
  for (std::size_t k = 0; k < js.size(); k += 8)
    {
      __m512d a[8], b[8];
      detail::load_transposed(rec, js.data() + k, a);
      load_full_transpose(rec, js.data() + k, b);
      for (int f = 0; f < 8; ++f)
        for (int l = 0; l < 8; ++l)
          if (a[f][l] != b[f][l])
            {
              std::fprintf(stderr, "lanes differ at record %zu, field %d, lane %d\n", k, f, l);
              return 1;
            }
    }
  double check = 0;
  std::printf("ns per record: load_transposed (half lines, 4x4 per half) / 8 lines + 8x8 transpose\n");
  for (int round = 0; round < rounds; ++round)
    {
      // (Lambdas, so that each load is inlined into its loop as in the sweeps.)
      const double a = ns_per_record(rec, js, 2000, [](auto... args) { detail::load_transposed(args...); }, check);
      const double b = ns_per_record(rec, js, 2000, [](auto... args) { load_full_transpose(args...); }, check);
      std::printf("%.3f / %.3f\n", a, b);
    }
  return check == 12345.0; // keeps the sums alive
}
#else
int main()
{
  std::printf("record_transpose: an AVX-512 build only (the records are not used without it)\n");
  return 0;
}
#endif
