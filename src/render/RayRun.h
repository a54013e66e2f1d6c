#pragma once
// The ray caster's hot loop, apart so that it can be built for more than one instruction set:
// the samples of one ray inside one block of the min-max grid, interpolated from the quantised
// codes in batches and composited front to back. Internal to the render layer.

#include <array>
#include <cstddef>
#include <cstdint>

namespace seisview::render::detail {

/// Everything the run needs about a ray and the volume. Positions are index coordinates: sample
/// k of the ray lies at start + k * step, computed from the ray's start for every sample.
struct RunInputs {
    const void* codes = nullptr;  // 8- or 16-bit codes, padded by kCodePadding elements
    int bits = 16;
    double start[3] = {0.0, 0.0, 0.0};
    double step[3] = {0.0, 0.0, 0.0};
    double first[3] = {0.0, 0.0, 0.0};     // positions clamp to [first, last]: the
    double last[3] = {0.0, 0.0, 0.0};      // volume's 0 and n - 1, or a brick's voxels
    std::int32_t maxIndex[3] = {0, 0, 0};  // max(n - 2, 0): the last cell's lower voxel
                                           // (a brick's last cell in a brick)
    // The voxel at codes[0] is (x, y, originInline) with x + y * strideY = originOffset: 0 for
    // a whole copy, a brick's first voxel for a brick's codes.
    std::int32_t originOffset = 0;
    std::int64_t originInline = 0;
    std::int64_t strideY = 0;                     // codes between crosslines
    std::int64_t strideZ = 0;                     // codes between inlines
    std::int64_t cornerY = 0;                     // strideY, or 0 for a single crossline
    std::int64_t cornerZ = 0;                     // strideZ, or 0 for a single inline
    const std::array<float, 4>* table = nullptr;  // premultiplied classification by code
    int tableShift = 0;                           // entry i of the table is code i << tableShift
    float threshold = 1.0f;                       // early ray termination opacity
    // Codes c (16.16) with c - transparentLow <= transparentSpan (unsigned) classify to exactly
    // zero: both table entries they read are transparent. The run composites only the others,
    // which changes nothing (they would add zeros) and saves most of the compositing where a
    // transfer function hides the amplitudes around zero.
    bool skipTransparent = false;
    std::uint32_t transparentLow = 0;
    std::uint32_t transparentSpan = 0;
};

/// Codes past the last sample that a quantised copy keeps, zeroed, so that a pair of
/// neighbouring codes can be read with one load at the volume's last voxel.
constexpr std::uint64_t kCodePadding = 8;

/// The lower voxel of the cell that sample k interpolates in along `axis`, exactly as the runs
/// compute it: where a ray's samples pass from one brick to the next.
std::int32_t sampleCell(const RunInputs& in, std::int64_t k, int axis);

/// Whether the run's 32-bit fixed-point positions hold the volume: fewer than 2^15 voxels on
/// every axis.
bool fitsFastRun(std::int64_t samples, std::int64_t crosslines, std::int64_t inlines);

/// The versions of the run: each computes the same integers and the same colours.
enum class RunKind {
    Portable,
    Avx2,    // eight lanes, 32-bit gathers of neighbouring code pairs
    Avx512,  // sixteen lanes: a whole batch a vector
};
/// Whether this CPU runs `kind`.
bool runAvailable(RunKind kind);
/// The fastest version this CPU runs: what the ray caster uses.
RunKind fastestRun();
const char* runName(RunKind kind);

/// A ray's colour while it is composited: premultiplied red, green and blue, and the
/// transmittance (1 - opacity), {0, 0, 0, 1} before the first sample. Carried as transmittance,
/// not opacity, so that where a ray's samples are split into runs and batches changes no bit
/// (1 - (1 - t) is not t in floating point).
inline float opacityOf(const float color[4]) {
    return 1.0f - color[3];
}

/// Composites samples [k, end) into `color` (see opacityOf), stopping after the sample at
/// which the opacity reaches the threshold. Returns the index of the next sample. A vector
/// version whose 32-bit gather offsets cannot hold a batch's span of the volume, or that the
/// CPU lacks, falls back to the next one down.
std::int64_t compositeRun(RunKind kind, const RunInputs& in, std::int64_t k, std::int64_t end,
                          float color[4]);
/// Asks for the cache lines that samples k, k + 8, ... below k + count interpolate from: where
/// a ray enters the visible part of the volume, its first batch would otherwise wait for them.
void prefetchSamples(const RunInputs& in, std::int64_t k, std::int64_t count);
/// The 16.16 fixed-point codes of samples k .. k + kBatch - 1 by `kind` (with the same
/// fallback): what the runs composite.
/// Sixteen samples a batch (two AVX2 vectors): measured 17 % faster than eight, the same as 32.
constexpr int kBatch = 16;
void interpolateCodes(RunKind kind, const RunInputs& in, std::int64_t k, std::uint32_t* code);
/// The widest range of 16.16 codes that classify to exactly zero with this table (every entry
/// they read is transparent; entry i stands for code i << shift), as the run's transparentLow
/// and transparentSpan; false where no two neighbouring entries are transparent.
bool widestTransparentCodes(const std::array<float, 4>* entries, std::size_t count, int shift,
                            std::uint32_t& low, std::uint32_t& span);

}  // namespace seisview::render::detail
