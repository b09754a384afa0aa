#include "compositor/depth_select.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

#include "core/errors.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CL_DEPTH_AVX2 1
#include <immintrin.h>
#endif

namespace cl::compositor {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

template <bool OtherInFront>
bool takes(float zAcc, float zOther) {
  return OtherInFront ? zOther < zAcc || (zOther == zAcc && zOther != kInf) : zOther < zAcc;
}

// Portable: the pixel size a template parameter for the common layouts, the pixel moved as 32-bit
// words selected without a branch (depths of neighbouring fragments often alternate
// unpredictably, and a mispredicted branch per pixel costs more than the select).
template <std::size_t Stride, bool OtherInFront>
void portableWords(std::size_t z, std::byte* acc, const std::byte* other, std::size_t pixels) {
  static_assert(Stride % 4 == 0);
  constexpr std::size_t kWords = Stride / 4;
  for (std::size_t i = 0; i < pixels; ++i, acc += Stride, other += Stride) {
    float za, zo;
    std::memcpy(&za, acc + z, 4);
    std::memcpy(&zo, other + z, 4);
    const std::uint32_t mask = 0u - static_cast<std::uint32_t>(takes<OtherInFront>(za, zo));
    std::uint32_t a[kWords], o[kWords];
    std::memcpy(a, acc, Stride);
    std::memcpy(o, other, Stride);
    for (std::size_t k = 0; k < kWords; ++k) a[k] = (a[k] & ~mask) | (o[k] & mask);
    std::memcpy(acc, a, Stride);
  }
}

// Any other pixel size: a branch and a copy.
template <bool OtherInFront>
void portableAny(std::size_t z, std::size_t stride, std::byte* acc, const std::byte* other,
                 std::size_t pixels) {
  for (std::size_t i = 0; i < pixels; ++i, acc += stride, other += stride) {
    float za, zo;
    std::memcpy(&za, acc + z, 4);
    std::memcpy(&zo, other + z, 4);
    if (takes<OtherInFront>(za, zo)) std::memcpy(acc, other, stride);
  }
}

template <bool OtherInFront>
void portable(std::size_t stride, std::size_t z, std::byte* acc, const std::byte* other,
              std::size_t pixels) {
  switch (stride) {
    case 12:
      return portableWords<12, OtherInFront>(z, acc, other, pixels);
    case 16:
      return portableWords<16, OtherInFront>(z, acc, other, pixels);
    case 20:
      return portableWords<20, OtherInFront>(z, acc, other, pixels);
    case 24:
      return portableWords<24, OtherInFront>(z, acc, other, pixels);
    case 28:
      return portableWords<28, OtherInFront>(z, acc, other, pixels);
    default:
      return portableAny<OtherInFront>(z, stride, acc, other, pixels);
  }
}

#ifdef CL_DEPTH_AVX2

// Eight pixels of W words are W vectors of 8 words. Word 8j + l of the group (vector j, lane l)
// belongs to pixel (8j + l) / W; pixel p's Z is word pW + zWord. Tables, built per call:
//  - spread[j]: for vector j, the pixel of each lane (to spread the 8 pixel masks over the words);
//  - zLane[j], zFrom[j]: the lane of vector j that holds pixel p's Z, and whether vector j holds
//  it.
template <int W>
struct Tables {
  alignas(32) std::int32_t spread[W][8];
  alignas(32) std::int32_t zLane[W][8];
  alignas(32) std::int32_t zFrom[W][8];
  unsigned holdsZ = 0;  // bit j: vector j holds some pixel's Z

  explicit Tables(int zWord) {
    for (int j = 0; j < W; ++j)
      for (int l = 0; l < 8; ++l) {
        spread[j][l] = (8 * j + l) / W;
        zLane[j][l] = 0;
        zFrom[j][l] = 0;
      }
    for (int p = 0; p < 8; ++p) {
      const int word = p * W + zWord;
      zLane[word / 8][p] = word % 8;
      zFrom[word / 8][p] = -1;
      holdsZ |= 1u << (word / 8);
    }
  }
};

template <int W>
__attribute__((target("avx2"))) inline __m256 gatherZ(const __m256i (&v)[W], const Tables<W>& t) {
  __m256 z = _mm256_setzero_ps();
  for (int j = 0; j < W; ++j) {
    if (!(t.holdsZ & (1u << j))) continue;
    const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.zLane[j]));
    const __m256i from = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.zFrom[j]));
    z = _mm256_blendv_ps(z, _mm256_castsi256_ps(_mm256_permutevar8x32_epi32(v[j], lanes)),
                         _mm256_castsi256_ps(from));
  }
  return z;
}

template <int W, bool OtherInFront>
__attribute__((target("avx2"))) void avx2Words(std::size_t zOffset, std::byte* acc,
                                               const std::byte* other, std::size_t pixels) {
  const Tables<W> t(static_cast<int>(zOffset / 4));
  const __m256 inf = _mm256_set1_ps(kInf);
  constexpr std::size_t kGroup = 8 * 4 * W;  // bytes of 8 pixels
  std::size_t i = 0;
  for (; i + 8 <= pixels; i += 8, acc += kGroup, other += kGroup) {
    __m256i a[W], o[W];
    for (int j = 0; j < W; ++j) {
      a[j] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(acc + 32 * j));
      o[j] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(other + 32 * j));
    }
    const __m256 za = gatherZ<W>(a, t), zo = gatherZ<W>(o, t);
    __m256 take = _mm256_cmp_ps(zo, za, _CMP_LT_OQ);
    if constexpr (OtherInFront)
      take = _mm256_or_ps(take, _mm256_and_ps(_mm256_cmp_ps(zo, za, _CMP_EQ_OQ),
                                              _mm256_cmp_ps(zo, inf, _CMP_NEQ_OQ)));
    if (_mm256_movemask_ps(take) == 0) continue;  // the accumulator keeps all eight
    const __m256i mask = _mm256_castps_si256(take);
    for (int j = 0; j < W; ++j) {
      const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.spread[j]));
      const __m256i words = _mm256_permutevar8x32_epi32(mask, lanes);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(acc + 32 * j),
                          _mm256_blendv_epi8(a[j], o[j], words));
    }
  }
  portable<OtherInFront>(4 * W, zOffset, acc, other, pixels - i);
}

template <bool OtherInFront>
void avx2(std::size_t stride, std::size_t z, std::byte* acc, const std::byte* other,
          std::size_t pixels) {
  switch (stride / 4) {
#define CL_CASE(W) \
  case W:          \
    return avx2Words<W, OtherInFront>(z, acc, other, pixels);
    CL_CASE(1)
    CL_CASE(2)
    CL_CASE(3)
    CL_CASE(4)
    CL_CASE(5)
    CL_CASE(6)
    CL_CASE(7)
    CL_CASE(8)
    CL_CASE(9)
    CL_CASE(10)
    CL_CASE(11)
    CL_CASE(12)
    CL_CASE(13)
    CL_CASE(14)
    CL_CASE(15)
    CL_CASE(16)
#undef CL_CASE
    default:
      return portable<OtherInFront>(stride, z, acc, other, pixels);
  }
}

#endif  // CL_DEPTH_AVX2

}  // namespace

DepthKernel fastestDepthKernel() {
#ifdef CL_DEPTH_AVX2
  static const bool kHasAvx2 = __builtin_cpu_supports("avx2");
  if (kHasAvx2) return DepthKernel::kAvx2;
#endif
  return DepthKernel::kPortable;
}

void depthSelect(std::size_t stride, std::size_t zOffset, std::byte* acc, const std::byte* other,
                 std::size_t pixels, bool otherInFront, DepthKernel kernel) {
  if (kernel == DepthKernel::kAvx2) {
    if (fastestDepthKernel() != DepthKernel::kAvx2)
      throw InternalError("the AVX2 depth kernel was asked for on a CPU without AVX2");
#ifdef CL_DEPTH_AVX2
    if (stride % 4 == 0 && zOffset % 4 == 0 && stride <= 64) {
      if (otherInFront)
        avx2<true>(stride, zOffset, acc, other, pixels);
      else
        avx2<false>(stride, zOffset, acc, other, pixels);
      return;
    }
#endif
  }
  if (otherInFront)
    portable<true>(stride, zOffset, acc, other, pixels);
  else
    portable<false>(stride, zOffset, acc, other, pixels);
}

}  // namespace cl::compositor
