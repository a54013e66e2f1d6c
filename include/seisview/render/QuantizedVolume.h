#pragma once
// The copy of a volume the fast ray caster reads: 8- or 16-bit codes with the mapping recorded
// (value = offset + code * scale), code 0 kept for samples that are not finite. Made once per
// volume and quantisation, and kept by the ray caster.

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/volume/Volume.h"

namespace seisview::render {

enum class Quantization { Bits8, Bits16, Float };

const char* quantizationName(Quantization q);

/// How codes (1 .. maxCode, with fractions) stand for values: code 1 is the smallest finite
/// value, maxCode the largest. The fast ray caster's tables are indexed by codes whatever the
/// quantisation (a float volume uses the 16-bit mapping without rounding its values).
struct CodeMapping {
    double offset = 0.0;  // value of code 1
    double scale = 0.0;   // value step between codes; 0 for a constant volume
    std::uint32_t maxCode = 65535;

    double valueOf(double code) const { return offset + (code - 1.0) * scale; }
    /// The code of a value, clamped to [1, maxCode].
    double codeOf(double value) const;
    double maximum() const { return offset + (maxCode - 1.0) * scale; }
};

class ThreadPool;

/// Progress of making a quantised copy: the fraction done, 0..1 (both passes over the volume).
/// Called after each chunk of 2^20 samples, from the pool's threads but never two at once;
/// returning false stops the construction with QuantizationCancelled.
using QuantizeProgress = std::function<bool(double)>;

/// The mapping of a volume's finite range onto codes of `bits` bits (on the pool's threads
/// where one is given), with progress and cancel (QuantizationCancelled) where given.
CodeMapping codeMapping(const volume::Volume& volume, int bits, ThreadPool* pool = nullptr,
                        const QuantizeProgress& progress = {});

/// `progress` mapped onto [start, start + share] of its range: the bar of one step of a larger
/// piece of work. Empty where `progress` is; holds it by reference (it must outlive the result).
QuantizeProgress progressPart(const QuantizeProgress& progress, double start, double share);

class QuantizationCancelled : public std::runtime_error {
  public:
    QuantizationCancelled() : std::runtime_error("the quantisation of the volume was cancelled") {}

  protected:
    explicit QuantizationCancelled(const char* what) : std::runtime_error(what) {}
};

class QuantizedVolume {
  public:
    /// `bits` is 8 or 16. Finite samples map linearly onto codes 1 .. 2^bits - 1 over their
    /// range (a constant volume maps to code 1); NaN and infinities to code 0.
    QuantizedVolume(const volume::Volume& volume, int bits, ThreadPool* pool = nullptr,
                    const QuantizeProgress& progress = {});

    const volume::Dims& dims() const { return dims_; }
    int bits() const { return bits_; }
    std::uint32_t maxCode() const { return mapping_.maxCode; }
    const CodeMapping& mapping() const { return mapping_; }
    double minimum() const { return mapping_.offset; }
    double maximum() const { return mapping_.maximum(); }
    std::uint64_t nonFiniteCount() const { return nonFinite_; }

    const std::uint8_t* codes8() const { return codes8_.get(); }
    const std::uint16_t* codes16() const { return codes16_.get(); }

    /// Reads the copy that writeCache left in `file` for these dimensions, bits and key: null
    /// where the file is missing, stale (another key or shape) or not what writeCache writes
    /// (truncated, extended, foreign, or damaged: its checksum, verified as it is read, differs).
    /// Progress and cancel as for the constructor (one pass).
    static std::unique_ptr<QuantizedVolume> readCache(const std::string& file,
                                                      const std::string& key,
                                                      const volume::Dims& dims, int bits,
                                                      const QuantizeProgress& progress = {});
    /// Writes the copy and `key` to `file` (its folder made where missing) through a temporary
    /// file renamed into place: a crash leaves the old file or none, never half of one. Throws
    /// std::runtime_error naming the file.
    void writeCache(const std::string& file, const std::string& key) const;
    /// Whether this copy was read from a cache rather than made from the volume.
    bool fromCache() const { return fromCache_; }

  private:
    QuantizedVolume(const volume::Dims& dims, int bits) : dims_(dims), bits_(bits) {}

    volume::Dims dims_;
    int bits_;
    CodeMapping mapping_;
    std::uint64_t nonFinite_ = 0;
    bool fromCache_ = false;
    std::unique_ptr<std::uint8_t[]> codes8_;
    std::unique_ptr<std::uint16_t[]> codes16_;
};

}  // namespace seisview::render
