#pragma once
/// \file Spatial_SinCos.hpp
/// Sines and cosines of many angles at once, by glibc's vector math library
/// (libmvec, within 4 ulp) where the build targets AVX-512 or AVX2: one
/// scalar sincos per revolute joint was a tenth of the O(n) recursion. Every
/// angle goes through the same routine, whatever the count and its place in
/// it, so a joint's sine does not depend on how the system is cut.
#include <algorithm>
#include <cmath>

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
extern "C" {
#if defined(__AVX512F__)
__m512d _ZGVeN8v_sin(__m512d);
__m512d _ZGVeN8v_cos(__m512d);
#else
__m256d _ZGVdN4v_sin(__m256d);
__m256d _ZGVdN4v_cos(__m256d);
#endif
}
#endif

namespace catena::spatial {

/// s[i] = sin(x[i]) and c[i] = cos(x[i]) for i < n.
inline void sinCos(const double* x, int n, double* s, double* c)
{
#if defined(__AVX512F__) || defined(__AVX2__)
#if defined(__AVX512F__)
  constexpr int kLanes = 8;
  const auto run = [](const double* in, double* so, double* co) {
    const __m512d v = _mm512_loadu_pd(in);
    _mm512_storeu_pd(so, _ZGVeN8v_sin(v));
    _mm512_storeu_pd(co, _ZGVeN8v_cos(v));
  };
#else
  constexpr int kLanes = 4;
  const auto run = [](const double* in, double* so, double* co) {
    const __m256d v = _mm256_loadu_pd(in);
    _mm256_storeu_pd(so, _ZGVdN4v_sin(v));
    _mm256_storeu_pd(co, _ZGVdN4v_cos(v));
  };
#endif
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) run(x + i, s + i, c + i);
  if (i < n) {  // the tail through the same routine, padded with zeros
    double in[kLanes] = {}, so[kLanes], co[kLanes];
    std::copy(x + i, x + n, in);
    run(in, so, co);
    std::copy(so, so + (n - i), s + i);
    std::copy(co, co + (n - i), c + i);
  }
#else
  for (int i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
#endif
}

}  // namespace catena::spatial
