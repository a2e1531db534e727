#pragma once
// Private to core/src: SSE2 helpers for scans stored as packed xyz floats (Eigen::Vector3f
// arrays), shared by the scan filter and the organised index. Four consecutive points are 12
// floats; these turn them into x, y and z lanes with five shuffles (and back with seven), so that
// a loop can test or measure four points at a time without first copying the scan into separate
// arrays. SSE2 is x86-64's baseline: no run-time dispatch. Elsewhere the callers use their scalar
// loops, which compute the same operations in the same order.
//
// All functions: inline, no allocation, O(1), pure; callable from any thread.

#if defined(__SSE2__)
#include <immintrin.h>

namespace saflip::core::sse {

/// Points f[0..3] (12 floats, any alignment) to x = (x0 x1 x2 x3), y and z.
inline void load4(const float* f, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(f);      // x0 y0 z0 x1
  const __m128 b = _mm_loadu_ps(f + 4);  // y1 z1 x2 y2
  const __m128 c = _mm_loadu_ps(f + 8);  // z2 x3 y3 z3
  const __m128 x2y2x3y3 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
  const __m128 y0z0y1z1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
  x = _mm_shuffle_ps(a, x2y2x3y3, _MM_SHUFFLE(2, 0, 3, 0));
  y = _mm_shuffle_ps(y0z0y1z1, x2y2x3y3, _MM_SHUFFLE(3, 1, 2, 0));
  z = _mm_shuffle_ps(y0z0y1z1, c, _MM_SHUFFLE(3, 0, 3, 1));
}

/// The inverse of load4: writes 12 floats.
inline void store4(float* f, __m128 x, __m128 y, __m128 z) {
  const __m128 x0y0x1y1 = _mm_unpacklo_ps(x, y);
  const __m128 x2y2x3y3 = _mm_unpackhi_ps(x, y);
  const __m128 z0z0x1x1 = _mm_shuffle_ps(z, x0y0x1y1, _MM_SHUFFLE(2, 2, 0, 0));
  const __m128 y1y1z1z1 = _mm_shuffle_ps(x0y0x1y1, z, _MM_SHUFFLE(1, 1, 3, 3));
  const __m128 z2z3x3y3 = _mm_shuffle_ps(z, x2y2x3y3, _MM_SHUFFLE(3, 2, 3, 2));
  _mm_storeu_ps(f, _mm_shuffle_ps(x0y0x1y1, z0z0x1x1, _MM_SHUFFLE(2, 0, 1, 0)));      // x0 y0 z0 x1
  _mm_storeu_ps(f + 4, _mm_shuffle_ps(y1y1z1z1, x2y2x3y3, _MM_SHUFFLE(1, 0, 2, 0)));  // y1 z1 x2 y2
  _mm_storeu_ps(f + 8, _mm_shuffle_ps(z2z3x3y3, z2z3x3y3, _MM_SHUFFLE(1, 3, 2, 0)));  // z2 x3 y3 z3
}

/// All ones in the lanes that are finite, 0 where NaN or inf.
inline __m128 finite_mask(__m128 v) {
  const __m128 d = _mm_sub_ps(v, v);
  return _mm_cmpeq_ps(d, d);
}

/// The four squared distances from q to points f[0..3], each in distance_sq's float expression
/// ((dx dx + dy dy) + dz dz, spatial_index.hpp), so they equal it to the bit.
inline __m128 distance_sq4(const float* f, __m128 qx, __m128 qy, __m128 qz) {
  __m128 x;
  __m128 y;
  __m128 z;
  load4(f, x, y, z);
  const __m128 dx = _mm_sub_ps(x, qx);
  const __m128 dy = _mm_sub_ps(y, qy);
  const __m128 dz = _mm_sub_ps(z, qz);
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
}

}  // namespace saflip::core::sse
#endif
