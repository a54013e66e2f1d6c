#include "RayRun.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SEISVIEW_AVX2_RUN 1
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*, which -W(maybe-)uninitialized reports
// inside the header once inlined (GCC bug 105593, fixed in 13).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
#if defined(__GNUC__)
#define SEISVIEW_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define SEISVIEW_ALWAYS_INLINE inline
#endif

namespace seisview::render::detail {
namespace {

constexpr int kFraction = 16;
constexpr std::uint32_t kUnit = 1u << kFraction;
constexpr std::uint64_t kHalf = kUnit >> 1;

// The colour being composited, in locals: through a pointer, every sample would store and
// reload it. Kept as colour and transmittance (1 - opacity), as the caller keeps it: from one
// sample to the next the transmittance takes one multiplication, where the opacity
// (a += (1 - a) alpha) takes a subtraction, a multiplication and an addition.
struct Composite {
    float r;
    float g;
    float b;
    float transmittance;

    explicit Composite(const float color[4])
        : r(color[0]), g(color[1]), b(color[2]), transmittance(color[3]) {}
    void store(float color[4]) const {
        color[0] = r;
        color[1] = g;
        color[2] = b;
        color[3] = transmittance;
    }
    float opacity() const { return 1.0f - transmittance; }
    // One classified sample, front to back: the table is indexed by the code's position among
    // its entries and interpolated by the fraction.
    SEISVIEW_ALWAYS_INLINE void add(const RunInputs& in, std::uint32_t code) {
        const std::uint32_t position = code >> in.tableShift;  // 16.16, in entries
        const float* e0 = in.table[position >> kFraction].data();
        const float* e1 = in.table[(position >> kFraction) + 1].data();
        const float f = static_cast<float>(position & (kUnit - 1)) * (1.0f / kUnit);
        const float alpha = e0[3] + (e1[3] - e0[3]) * f;
        r += transmittance * (e0[0] + (e1[0] - e0[0]) * f);
        g += transmittance * (e0[1] + (e1[1] - e0[1]) * f);
        b += transmittance * (e0[2] + (e1[2] - e0[2]) * f);
        transmittance *= 1.0f - alpha;
    }
};

SEISVIEW_ALWAYS_INLINE bool classifiesTransparent(const RunInputs& in, std::uint32_t code) {
    return in.skipTransparent && code - in.transparentLow <= in.transparentSpan;
}

// Composites up to `count` samples. Returns how many it took: fewer when the opacity reached
// the threshold.
SEISVIEW_ALWAYS_INLINE int compositeBatch(const RunInputs& in, const std::uint32_t* code, int count,
                                          float color[4]) {
    Composite c(color);
    int taken = 0;
    while (taken < count) {
        const std::uint32_t sample = code[taken++];
        if (classifiesTransparent(in, sample)) {
            continue;
        }
        c.add(in, sample);
        if (c.opacity() >= in.threshold) {
            break;
        }
    }
    c.store(color);
    return taken;
}

// The codes of samples k .. k + kBatch - 1, in 16.16 fixed point. Positions past the run's end
// are clamped to the volume like any other, so reading them is safe.
template <typename Code>
SEISVIEW_ALWAYS_INLINE void interpolateBatch(const RunInputs& in, std::int64_t k,
                                             std::uint32_t code[kBatch]) {
    const Code* const codes = static_cast<const Code*>(in.codes);
    const std::int64_t y = in.cornerY;
    const std::int64_t z = in.cornerZ;
    // Fixed-point positions, 16 fraction bits rounded to nearest, each from the ray's start.
    std::int32_t index[3][kBatch];
    std::uint32_t weight[3][kBatch];
    for (int a = 0; a < 3; ++a) {
        for (int i = 0; i < kBatch; ++i) {
            const double p = std::min(
                std::max(in.start[a] + static_cast<double>(k + i) * in.step[a], in.first[a]),
                in.last[a]);
            const auto fixed = static_cast<std::int32_t>(p * double{kUnit} + 0.5);
            const std::int32_t below = std::min(fixed >> kFraction, in.maxIndex[a]);
            index[a][i] = below;
            // 0 .. 2^16: the last voxel of an axis is reached with weight one.
            weight[a][i] = static_cast<std::uint32_t>(fixed - (below << kFraction));
        }
    }
    // Trilinear interpolation: weights w0 = 2^16 - w1 summing exactly to one, each stage
    // rounded to nearest.
    for (int i = 0; i < kBatch; ++i) {
        const Code* c = codes + (index[0][i] + index[1][i] * in.strideY - in.originOffset +
                                 (index[2][i] - in.originInline) * in.strideZ);
        const std::uint32_t wx1 = weight[0][i];
        const std::uint32_t wx0 = kUnit - wx1;
        const std::uint64_t wy1 = weight[1][i];
        const std::uint64_t wy0 = kUnit - wy1;
        const std::uint64_t wz1 = weight[2][i];
        const std::uint64_t wz0 = kUnit - wz1;
        const std::uint32_t x00 = c[0] * wx0 + c[1] * wx1;
        const std::uint32_t x10 = c[y] * wx0 + c[y + 1] * wx1;
        const std::uint32_t x01 = c[z] * wx0 + c[z + 1] * wx1;
        const std::uint32_t x11 = c[y + z] * wx0 + c[y + z + 1] * wx1;
        const std::uint64_t y0 = (x00 * wy0 + x10 * wy1 + kHalf) >> kFraction;
        const std::uint64_t y1 = (x01 * wy0 + x11 * wy1 + kHalf) >> kFraction;
        code[i] = static_cast<std::uint32_t>((y0 * wz0 + y1 * wz1 + kHalf) >> kFraction);
    }
}

// Asks for the four cache lines (pairs along the samples) that sample k interpolates from.
template <typename Code>
SEISVIEW_ALWAYS_INLINE void prefetchSample(const RunInputs& in, std::int64_t k) {
    std::int64_t offset = 0;
    const std::int64_t stride[3] = {1, in.strideY, in.strideZ};
    for (int a = 0; a < 3; ++a) {
        const double p = std::min(
            std::max(in.start[a] + static_cast<double>(k) * in.step[a], in.first[a]), in.last[a]);
        offset += static_cast<std::int64_t>(p) * stride[a];
    }
    offset -= in.originOffset + in.originInline * in.strideZ;
    // Addresses as integers: at the last voxel the far corners lie past the codes, which a
    // prefetch may ask for but pointer arithmetic may not form.
    const std::uintptr_t c = reinterpret_cast<std::uintptr_t>(in.codes) +
                             static_cast<std::uintptr_t>(offset) * sizeof(Code);
    const auto y = static_cast<std::uintptr_t>(in.cornerY) * sizeof(Code);
    const auto z = static_cast<std::uintptr_t>(in.cornerZ) * sizeof(Code);
    for (const std::uintptr_t at : {c, c + y, c + z, c + y + z}) {
        __builtin_prefetch(reinterpret_cast<const void*>(at));
    }
}

// Asks for the cache lines that the batch after next will read, at two of its samples: rays
// cross inlines and crosslines, which the hardware's stream prefetchers do not follow. Measured
// 20-30 % faster on a typical 256^3 frame, ahead by two batches or by four.
template <typename Code>
SEISVIEW_ALWAYS_INLINE void prefetchAhead(const RunInputs& in, std::int64_t next,
                                          std::int64_t end) {
    for (const std::int64_t k : {next + 2 * kBatch, next + 2 * kBatch + kBatch / 2}) {
        if (k < end) {
            prefetchSample<Code>(in, k);
        }
    }
}

template <typename Code>
std::int64_t runPortable(const RunInputs& in, std::int64_t k, std::int64_t end, float color[4]) {
    while (k < end && opacityOf(color) < in.threshold) {
        std::uint32_t code[kBatch];
        prefetchAhead<Code>(in, k, end);
        interpolateBatch<Code>(in, k, code);
        const int count = static_cast<int>(std::min<std::int64_t>(kBatch, end - k));
        k += compositeBatch(in, code, count, color);
    }
    return k;
}

#if SEISVIEW_AVX2_RUN
#define SEISVIEW_AVX2 __attribute__((target("avx2")))

// Composite with the colour's channels in one SSE vector: the same operations on each channel
// in the same order, so the same colours, in half the instructions.
struct CompositeSse {
    __m128 rgb;            // the fourth lane is not used
    __m128 transmittance;  // in every lane

    explicit CompositeSse(const float color[4])
        : rgb(_mm_loadu_ps(color)), transmittance(_mm_set1_ps(color[3])) {}
    void store(float color[4]) const {
        _mm_storeu_ps(color, rgb);
        color[3] = _mm_cvtss_f32(transmittance);
    }
    float opacity() const { return 1.0f - _mm_cvtss_f32(transmittance); }
    SEISVIEW_ALWAYS_INLINE void add(const RunInputs& in, std::uint32_t code) {
        const std::uint32_t position = code >> in.tableShift;
        const __m128 e0 = _mm_loadu_ps(in.table[position >> kFraction].data());
        const __m128 e1 = _mm_loadu_ps(in.table[(position >> kFraction) + 1].data());
        const __m128 f = _mm_set1_ps(static_cast<float>(position & (kUnit - 1)) * (1.0f / kUnit));
        const __m128 sample = _mm_add_ps(e0, _mm_mul_ps(_mm_sub_ps(e1, e0), f));
        rgb = _mm_add_ps(rgb, _mm_mul_ps(transmittance, sample));
        const __m128 alpha = _mm_shuffle_ps(sample, sample, _MM_SHUFFLE(3, 3, 3, 3));
        transmittance = _mm_mul_ps(transmittance, _mm_sub_ps(_mm_set1_ps(1.0f), alpha));
    }
};

// Composites the samples of the batch whose bits are set in `visible`, lowest first, up to
// `count`; the others add exact zeros. Returns how many samples it took: fewer than `count` when
// the opacity reached the threshold.
SEISVIEW_ALWAYS_INLINE int compositeLanes(const RunInputs& in, const std::uint32_t* code,
                                          std::uint32_t visible, int count, float color[4]) {
    if (visible == 0) {
        return count;
    }
    CompositeSse c(color);
    while (visible != 0) {
        const int i = __builtin_ctz(visible);
        visible &= visible - 1;
        c.add(in, code[i]);
        if (c.opacity() >= in.threshold) {
            c.store(color);
            return i + 1;
        }
    }
    c.store(color);
    return count;
}

// (a wa + b wb + 2^15) >> 16 in each 32-bit lane, through 64-bit products: the even lanes, then
// the odd ones shifted down. The result fits 32 bits because wa + wb = 2^16.
SEISVIEW_AVX2 inline __m256i lerpRound(__m256i a, __m256i b, __m256i wa, __m256i wb) {
    const __m256i half = _mm256_set1_epi64x(static_cast<long long>(kHalf));
    __m256i even = _mm256_add_epi64(_mm256_mul_epu32(a, wa), _mm256_mul_epu32(b, wb));
    even = _mm256_srli_epi64(_mm256_add_epi64(even, half), kFraction);
    __m256i odd =
        _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), _mm256_srli_epi64(wa, 32)),
                         _mm256_mul_epu32(_mm256_srli_epi64(b, 32), _mm256_srli_epi64(wb, 32)));
    odd = _mm256_slli_epi64(_mm256_srli_epi64(_mm256_add_epi64(odd, half), kFraction), 32);
    return _mm256_blend_epi32(even, odd, 0xAA);
}

// A code and its neighbour along the fastest axis, from one 32-bit gather.
template <typename Code>
SEISVIEW_AVX2 inline void pairAt(const Code* base, __m256i offset, __m256i& low, __m256i& high) {
    const __m256i mask = _mm256_set1_epi32(sizeof(Code) == 2 ? 0xFFFF : 0xFF);
    const __m256i pair =
        _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), offset, sizeof(Code));
    low = _mm256_and_si256(pair, mask);
    high = _mm256_and_si256(_mm256_srli_epi32(pair, 8 * sizeof(Code)), mask);
}

// The same integers as interpolateBatch, eight lanes at once: positions in double (the same
// operations in the same order), 32-bit gathers that read a code and its neighbour along the
// fastest axis together, and the interpolation in integer lanes.
template <typename Code>
SEISVIEW_AVX2 inline void interpolateLanesAvx2(const RunInputs& in, std::int64_t k,
                                               std::uint32_t code[8]) {
    static_assert(sizeof(Code) == 1 || sizeof(Code) == 2, "8- or 16-bit codes");
    const __m256d lanesLow = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    const __m256d lanesHigh = _mm256_set_pd(7.0, 6.0, 5.0, 4.0);
    const __m256d unit = _mm256_set1_pd(double{kUnit});
    const __m256d roundHalf = _mm256_set1_pd(0.5);
    const __m256i one = _mm256_set1_epi32(static_cast<int>(kUnit));
    const auto cornerY = static_cast<std::int32_t>(in.cornerY);
    const auto cornerZ = static_cast<std::int32_t>(in.cornerZ);
    __m256i index[3];
    __m256i weight[3];
    const __m256d first = _mm256_set1_pd(static_cast<double>(k));
    for (int a = 0; a < 3; ++a) {
        const __m256d start = _mm256_set1_pd(in.start[a]);
        const __m256d step = _mm256_set1_pd(in.step[a]);
        const __m256d low = _mm256_set1_pd(in.first[a]);
        const __m256d last = _mm256_set1_pd(in.last[a]);
        __m128i fixedHalves[2];
        for (int h = 0; h < 2; ++h) {
            const __m256d s = _mm256_add_pd(first, h == 0 ? lanesLow : lanesHigh);
            __m256d p = _mm256_add_pd(start, _mm256_mul_pd(s, step));
            p = _mm256_min_pd(_mm256_max_pd(p, low), last);
            fixedHalves[h] = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(p, unit), roundHalf));
        }
        const __m256i fixed =
            _mm256_inserti128_si256(_mm256_castsi128_si256(fixedHalves[0]), fixedHalves[1], 1);
        index[a] = _mm256_min_epi32(_mm256_srai_epi32(fixed, kFraction),
                                    _mm256_set1_epi32(in.maxIndex[a]));
        weight[a] = _mm256_sub_epi32(fixed, _mm256_slli_epi32(index[a], kFraction));
    }
    // Offsets from the first lane's inline: small enough for 32-bit gather indices.
    const std::int32_t inlineBase = _mm_cvtsi128_si32(_mm256_castsi256_si128(index[2]));
    const Code* base = static_cast<const Code*>(in.codes) +
                       (static_cast<std::int64_t>(inlineBase) - in.originInline) * in.strideZ;
    const __m256i offset = _mm256_sub_epi32(
        _mm256_add_epi32(
            _mm256_add_epi32(
                index[0],
                _mm256_mullo_epi32(index[1], _mm256_set1_epi32(static_cast<int>(in.strideY)))),
            _mm256_mullo_epi32(_mm256_sub_epi32(index[2], _mm256_set1_epi32(inlineBase)),
                               _mm256_set1_epi32(static_cast<int>(in.strideZ)))),
        _mm256_set1_epi32(in.originOffset));
    const __m256i wx1 = weight[0];
    const __m256i wx0 = _mm256_sub_epi32(one, wx1);
    __m256i x[4];
    const std::int32_t corners[4] = {0, cornerY, cornerZ, cornerY + cornerZ};
    for (int c = 0; c < 4; ++c) {
        __m256i low;
        __m256i high;
        pairAt(base, _mm256_add_epi32(offset, _mm256_set1_epi32(corners[c])), low, high);
        x[c] = _mm256_add_epi32(_mm256_mullo_epi32(low, wx0), _mm256_mullo_epi32(high, wx1));
    }
    const __m256i wy0 = _mm256_sub_epi32(one, weight[1]);
    const __m256i wz0 = _mm256_sub_epi32(one, weight[2]);
    const __m256i y0 = lerpRound(x[0], x[1], wy0, weight[1]);
    const __m256i y1 = lerpRound(x[2], x[3], wy0, weight[1]);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(code), lerpRound(y0, y1, wz0, weight[2]));
}

template <typename Code>
SEISVIEW_AVX2 inline void interpolateBatchAvx2(const RunInputs& in, std::int64_t k,
                                               std::uint32_t code[kBatch]) {
    static_assert(kBatch % 8 == 0, "whole vectors");
    for (int lane = 0; lane < kBatch; lane += 8) {
        interpolateLanesAvx2<Code>(in, k + lane, code + lane);
    }
}

// Runs of a few samples (small features, the edges of transparent blocks) take one vector.
template <typename Code>
SEISVIEW_AVX2 inline void interpolateUpTo(const RunInputs& in, std::int64_t k,
                                          std::int64_t remaining, std::uint32_t code[kBatch]) {
    if (remaining <= 8) {
        interpolateLanesAvx2<Code>(in, k, code);
    } else {
        interpolateBatchAvx2<Code>(in, k, code);
    }
}

// Which of the batch's first `count` samples do not classify to zero, a bit each.
SEISVIEW_AVX2 inline std::uint32_t visibleSamples(const RunInputs& in, const std::uint32_t* code,
                                                  int count) {
    const std::uint32_t all = count >= 32 ? 0xFFFFFFFFu : (1u << count) - 1u;
    if (!in.skipTransparent) {
        return all;
    }
    const __m256i low = _mm256_set1_epi32(static_cast<int>(in.transparentLow));
    const __m256i span = _mm256_set1_epi32(static_cast<int>(in.transparentSpan));
    std::uint32_t transparent = 0;
    for (int lane = 0; lane < kBatch; lane += 8) {
        const __m256i offset =
            _mm256_sub_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(code + lane)), low);
        // offset <= span, unsigned: max(offset, span) == span.
        const __m256i inside = _mm256_cmpeq_epi32(_mm256_max_epu32(offset, span), span);
        transparent |= static_cast<std::uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(inside)))
                       << lane;
    }
    return ~transparent & all;
}

// compositeBatch, visiting only the samples that add something: their bits, lowest first.
SEISVIEW_AVX2 inline int compositeVisible(const RunInputs& in, const std::uint32_t* code, int count,
                                          float color[4]) {
    return compositeLanes(in, code, visibleSamples(in, code, count), count, color);
}

template <typename Code>
SEISVIEW_AVX2 std::int64_t runAvx2(const RunInputs& in, std::int64_t k, std::int64_t end,
                                   float color[4]) {
    if (!(k < end && opacityOf(color) < in.threshold)) {
        return k;
    }
    // Pipelined: the next batch is interpolated before this one is composited, so that its
    // gathers do not wait for the compositing (the last one may be wasted).
    alignas(32) std::uint32_t codes[2][kBatch];
    int current = 0;
    interpolateUpTo<Code>(in, k, end - k, codes[current]);
    for (;;) {
        const int count = static_cast<int>(std::min<std::int64_t>(kBatch, end - k));
        if (count == kBatch && k + kBatch < end) {
            prefetchAhead<Code>(in, k + kBatch, end);
            interpolateUpTo<Code>(in, k + kBatch, end - k - kBatch, codes[1 - current]);
        }
        k += compositeVisible(in, codes[current], count, color);
        if (k >= end || opacityOf(color) >= in.threshold) {
            return k;  // the run's end, or the threshold reached (at the batch's last lane too)
        }
        current = 1 - current;
    }
}

SEISVIEW_AVX2 void interpolateAvx2(const RunInputs& in, std::int64_t k, std::uint32_t* code) {
    in.bits == 8 ? interpolateBatchAvx2<std::uint8_t>(in, k, code)
                 : interpolateBatchAvx2<std::uint16_t>(in, k, code);
}

#define SEISVIEW_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2")))

// lerpRound on sixteen lanes.
SEISVIEW_AVX512 inline __m512i lerpRound512(__m512i a, __m512i b, __m512i wa, __m512i wb) {
    const __m512i half = _mm512_set1_epi64(static_cast<long long>(kHalf));
    __m512i even = _mm512_add_epi64(_mm512_mul_epu32(a, wa), _mm512_mul_epu32(b, wb));
    even = _mm512_srli_epi64(_mm512_add_epi64(even, half), kFraction);
    __m512i odd =
        _mm512_add_epi64(_mm512_mul_epu32(_mm512_srli_epi64(a, 32), _mm512_srli_epi64(wa, 32)),
                         _mm512_mul_epu32(_mm512_srli_epi64(b, 32), _mm512_srli_epi64(wb, 32)));
    odd = _mm512_slli_epi64(_mm512_srli_epi64(_mm512_add_epi64(odd, half), kFraction), 32);
    return _mm512_mask_blend_epi32(0xAAAA, even, odd);
}

// The same integers as interpolateBatch for a whole batch in one vector: positions in double
// (eight lanes a half, the same operations in the same order), 32-bit gathers of code pairs.
template <typename Code>
SEISVIEW_AVX512 inline __m512i interpolateBatchAvx512(const RunInputs& in, std::int64_t k) {
    static_assert(kBatch == 16, "one 512-bit vector of 32-bit codes a batch");
    const __m512d lanesLow = _mm512_set_pd(7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0);
    const __m512d lanesHigh = _mm512_set_pd(15.0, 14.0, 13.0, 12.0, 11.0, 10.0, 9.0, 8.0);
    const __m512d unit = _mm512_set1_pd(double{kUnit});
    const __m512d roundHalf = _mm512_set1_pd(0.5);
    const __m512i one = _mm512_set1_epi32(static_cast<int>(kUnit));
    const __m512d first = _mm512_set1_pd(static_cast<double>(k));
    __m512i index[3];
    __m512i weight[3];
    for (int a = 0; a < 3; ++a) {
        const __m512d start = _mm512_set1_pd(in.start[a]);
        const __m512d step = _mm512_set1_pd(in.step[a]);
        const __m512d low = _mm512_set1_pd(in.first[a]);
        const __m512d last = _mm512_set1_pd(in.last[a]);
        __m256i fixedHalves[2];
        for (int h = 0; h < 2; ++h) {
            const __m512d s = _mm512_add_pd(first, h == 0 ? lanesLow : lanesHigh);
            __m512d p = _mm512_add_pd(start, _mm512_mul_pd(s, step));
            p = _mm512_min_pd(_mm512_max_pd(p, low), last);
            fixedHalves[h] = _mm512_cvttpd_epi32(_mm512_add_pd(_mm512_mul_pd(p, unit), roundHalf));
        }
        const __m512i fixed =
            _mm512_inserti64x4(_mm512_castsi256_si512(fixedHalves[0]), fixedHalves[1], 1);
        index[a] = _mm512_min_epi32(_mm512_srai_epi32(fixed, kFraction),
                                    _mm512_set1_epi32(in.maxIndex[a]));
        weight[a] = _mm512_sub_epi32(fixed, _mm512_slli_epi32(index[a], kFraction));
    }
    const std::int32_t inlineBase = _mm_cvtsi128_si32(_mm512_castsi512_si128(index[2]));
    const Code* base = static_cast<const Code*>(in.codes) +
                       (static_cast<std::int64_t>(inlineBase) - in.originInline) * in.strideZ;
    const __m512i offset = _mm512_sub_epi32(
        _mm512_add_epi32(
            _mm512_add_epi32(
                index[0],
                _mm512_mullo_epi32(index[1], _mm512_set1_epi32(static_cast<int>(in.strideY)))),
            _mm512_mullo_epi32(_mm512_sub_epi32(index[2], _mm512_set1_epi32(inlineBase)),
                               _mm512_set1_epi32(static_cast<int>(in.strideZ)))),
        _mm512_set1_epi32(in.originOffset));
    const __m512i wx1 = weight[0];
    const __m512i wx0 = _mm512_sub_epi32(one, wx1);
    const __m512i mask = _mm512_set1_epi32(sizeof(Code) == 2 ? 0xFFFF : 0xFF);
    const auto cornerY = static_cast<std::int32_t>(in.cornerY);
    const auto cornerZ = static_cast<std::int32_t>(in.cornerZ);
    const std::int32_t corners[4] = {0, cornerY, cornerZ, cornerY + cornerZ};
    __m512i x[4];
    for (int c = 0; c < 4; ++c) {
        // A code and its neighbour along the fastest axis, from one 32-bit gather.
        const __m512i pair = _mm512_i32gather_epi32(
            _mm512_add_epi32(offset, _mm512_set1_epi32(corners[c])), base, sizeof(Code));
        const __m512i low = _mm512_and_si512(pair, mask);
        const __m512i high = _mm512_and_si512(_mm512_srli_epi32(pair, 8 * sizeof(Code)), mask);
        x[c] = _mm512_add_epi32(_mm512_mullo_epi32(low, wx0), _mm512_mullo_epi32(high, wx1));
    }
    const __m512i wy0 = _mm512_sub_epi32(one, weight[1]);
    const __m512i wz0 = _mm512_sub_epi32(one, weight[2]);
    const __m512i y0 = lerpRound512(x[0], x[1], wy0, weight[1]);
    const __m512i y1 = lerpRound512(x[2], x[3], wy0, weight[1]);
    return lerpRound512(y0, y1, wz0, weight[2]);
}

// compositeVisible, with the batch in a register: the transparent lanes from one compare.
SEISVIEW_AVX512 inline int compositeVisible512(const RunInputs& in, __m512i batch, int count,
                                               float color[4]) {
    std::uint32_t visible = count >= 16 ? 0xFFFFu : (1u << count) - 1u;
    if (in.skipTransparent) {
        const __m512i offset =
            _mm512_sub_epi32(batch, _mm512_set1_epi32(static_cast<int>(in.transparentLow)));
        visible &= ~static_cast<std::uint32_t>(_mm512_cmple_epu32_mask(
            offset, _mm512_set1_epi32(static_cast<int>(in.transparentSpan))));
    }
    if (visible == 0) {
        return count;
    }
    alignas(64) std::uint32_t code[16];
    _mm512_store_si512(code, batch);
    return compositeLanes(in, code, visible, count, color);
}

template <typename Code>
SEISVIEW_AVX512 std::int64_t runAvx512(const RunInputs& in, std::int64_t k, std::int64_t end,
                                       float color[4]) {
    if (!(k < end && opacityOf(color) < in.threshold)) {
        return k;
    }
    // Pipelined as runAvx2: the next batch's gathers start before this one is composited.
    __m512i current = interpolateBatchAvx512<Code>(in, k);
    for (;;) {
        const int count = static_cast<int>(std::min<std::int64_t>(kBatch, end - k));
        __m512i next = current;
        if (count == kBatch && k + kBatch < end) {
            prefetchAhead<Code>(in, k + kBatch, end);
            next = interpolateBatchAvx512<Code>(in, k + kBatch);
        }
        k += compositeVisible512(in, current, count, color);
        if (k >= end || opacityOf(color) >= in.threshold) {
            return k;  // the run's end, or the threshold reached (at the batch's last lane too)
        }
        current = next;
    }
}

SEISVIEW_AVX512 void interpolateAvx512(const RunInputs& in, std::int64_t k, std::uint32_t* code) {
    const __m512i batch = in.bits == 8 ? interpolateBatchAvx512<std::uint8_t>(in, k)
                                       : interpolateBatchAvx512<std::uint16_t>(in, k);
    _mm512_storeu_si512(code, batch);
}
#endif

}  // namespace

std::int32_t sampleCell(const RunInputs& in, std::int64_t k, int axis) {
    const double p =
        std::min(std::max(in.start[axis] + static_cast<double>(k) * in.step[axis], in.first[axis]),
                 in.last[axis]);
    const auto fixed = static_cast<std::int32_t>(p * double{kUnit} + 0.5);
    return std::min(fixed >> kFraction, in.maxIndex[axis]);
}

bool fitsFastRun(std::int64_t samples, std::int64_t crosslines, std::int64_t inlines) {
    constexpr std::int64_t kLimit = std::int64_t{1} << (31 - kFraction);
    return samples < kLimit && crosslines < kLimit && inlines < kLimit;
}

bool widestTransparentCodes(const std::array<float, 4>* entries, std::size_t count, int shift,
                            std::uint32_t& low, std::uint32_t& span) {
    std::size_t bestFirst = 0;
    std::size_t bestLast = 0;
    for (std::size_t i = 0; i < count;) {
        if (entries[i][3] > 0.0f) {
            ++i;
            continue;
        }
        std::size_t last = i;
        while (last + 1 < count && !(entries[last + 1][3] > 0.0f)) {
            ++last;
        }
        if (last - i > bestLast - bestFirst) {
            bestFirst = i;
            bestLast = last;
        }
        i = last + 1;
    }
    if (bestLast == bestFirst) {
        return false;
    }
    // Positions (16.16, in entries) from bestFirst to exactly bestLast read only transparent
    // entries: at bestLast itself the entry above has weight zero.
    const std::uint64_t first = std::uint64_t{bestFirst} << (kFraction + shift);
    const std::uint64_t last = std::min<std::uint64_t>(
        (((std::uint64_t{bestLast} << kFraction) + 1) << shift) - 1, 0xFFFFFFFFu);
    low = static_cast<std::uint32_t>(first);
    span = static_cast<std::uint32_t>(last - first);
    return true;
}

bool runAvailable(RunKind kind) {
#if SEISVIEW_AVX2_RUN
    static const bool avx2 = __builtin_cpu_supports("avx2") != 0;
    static const bool avx512 =
        avx2 && __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512bw") != 0 &&
        __builtin_cpu_supports("avx512dq") != 0 && __builtin_cpu_supports("avx512vl") != 0;
    switch (kind) {
        case RunKind::Portable:
            return true;
        case RunKind::Avx2:
            return avx2;
        case RunKind::Avx512:
            return avx512;
    }
    return false;
#else
    return kind == RunKind::Portable;
#endif
}

RunKind fastestRun() {
    return runAvailable(RunKind::Avx512) ? RunKind::Avx512
           : runAvailable(RunKind::Avx2) ? RunKind::Avx2
                                         : RunKind::Portable;
}

const char* runName(RunKind kind) {
    switch (kind) {
        case RunKind::Portable:
            return "portable";
        case RunKind::Avx2:
            return "avx2";
        case RunKind::Avx512:
            return "avx512";
    }
    return "unknown";
}

namespace {

// The version that runs `kind` here: where the CPU lacks it, or a batch's 32-bit gather offsets
// (from the inline of its first sample) cannot span the inlines it reaches, the next one down.
RunKind runnable(RunKind kind, const RunInputs& in) {
    const auto fits = [&](int lanes) {
        const double inlinesSpanned = std::fabs(in.step[2]) * lanes + 2.0;
        return static_cast<double>(in.strideZ) * inlinesSpanned < 2147483647.0;
    };
    if (kind == RunKind::Avx512 && !(runAvailable(RunKind::Avx512) && fits(16))) {
        kind = RunKind::Avx2;
    }
    if (kind == RunKind::Avx2 && !(runAvailable(RunKind::Avx2) && fits(8))) {
        kind = RunKind::Portable;
    }
    return kind;
}

}  // namespace

std::int64_t compositeRun(RunKind kind, const RunInputs& in, std::int64_t k, std::int64_t end,
                          float color[4]) {
    switch (runnable(kind, in)) {
#if SEISVIEW_AVX2_RUN
        case RunKind::Avx512:
            if (end - k > 8) {  // a shorter run takes one AVX2 vector, not sixteen lanes
                return in.bits == 8 ? runAvx512<std::uint8_t>(in, k, end, color)
                                    : runAvx512<std::uint16_t>(in, k, end, color);
            }
            [[fallthrough]];
        case RunKind::Avx2:
            return in.bits == 8 ? runAvx2<std::uint8_t>(in, k, end, color)
                                : runAvx2<std::uint16_t>(in, k, end, color);
#endif
        default:
            return in.bits == 8 ? runPortable<std::uint8_t>(in, k, end, color)
                                : runPortable<std::uint16_t>(in, k, end, color);
    }
}

void prefetchSamples(const RunInputs& in, std::int64_t k, std::int64_t count) {
    for (std::int64_t i = 0; i < count; i += 8) {
        in.bits == 8 ? prefetchSample<std::uint8_t>(in, k + i)
                     : prefetchSample<std::uint16_t>(in, k + i);
    }
}

void interpolateCodes(RunKind kind, const RunInputs& in, std::int64_t k, std::uint32_t* code) {
    switch (runnable(kind, in)) {
#if SEISVIEW_AVX2_RUN
        case RunKind::Avx512:
            interpolateAvx512(in, k, code);
            return;
        case RunKind::Avx2:
            interpolateAvx2(in, k, code);
            return;
#endif
        default:
            in.bits == 8 ? interpolateBatch<std::uint8_t>(in, k, code)
                         : interpolateBatch<std::uint16_t>(in, k, code);
    }
}

}  // namespace seisview::render::detail
