#include "seisview/volume/Volume.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>

#include "seisview/segy/Error.h"
#include "seisview/segy/MappedFile.h"
#include "seisview/volume/SliceCopy.h"

namespace seisview::volume {

// The one mapping code of seisview (segy::MappedFile), guarded against truncation.
struct Volume::Mapping {
    segy::MappedFile file;
    void* address() const { return const_cast<std::uint8_t*>(file.data()); }
};

bool Dims::valid() const {
    if (samples <= 0 || crosslines <= 0 || inlines <= 0) {
        return false;
    }
    std::uint64_t product = 0;
    std::uint64_t bytes = 0;
    return !__builtin_mul_overflow(static_cast<std::uint64_t>(samples),
                                   static_cast<std::uint64_t>(crosslines), &product) &&
           !__builtin_mul_overflow(product, static_cast<std::uint64_t>(inlines), &product) &&
           !__builtin_mul_overflow(product, std::uint64_t{4}, &bytes) &&
           bytes < (std::uint64_t{1} << 62);
}

Volume Volume::fromSamples(const Dims& dims, std::vector<float> samples) {
    if (!dims.valid() || samples.size() != dims.count()) {
        throw VolumeError("a volume of " + std::to_string(dims.samples) + " x " +
                          std::to_string(dims.crosslines) + " x " + std::to_string(dims.inlines) +
                          " needs that many samples, not " + std::to_string(samples.size()));
    }
    Volume v;
    v.dims_ = dims;
    auto memory = std::make_shared<const std::vector<float>>(std::move(samples));
    v.data_ = memory->data();
    v.memory_ = std::move(memory);
    return v;
}

Volume Volume::withDerivedCache(DerivedCache cache) const {
    Volume volume = *this;
    volume.derivedCache_ = std::move(cache);
    return volume;
}

Volume Volume::withSliceCopy(std::shared_ptr<const SliceCopy> copy) const {
    const Dims& d = copy->dims();
    if (d.samples != dims_.samples || d.crosslines != dims_.crosslines ||
        d.inlines != dims_.inlines) {
        throw VolumeError(copy->path() + ": a slice copy of another shape than the volume");
    }
    Volume volume = *this;
    volume.sliceCopy_ = std::move(copy);
    return volume;
}

bool Volume::hasSliceCopy() const {
    return sliceCopy_ != nullptr && !sliceCopy_->damaged();
}

Volume Volume::mapFile(const std::string& path, std::uint64_t offset, const Dims& dims) {
    if (!dims.valid()) {
        throw VolumeError(path + ": a volume of " + std::to_string(dims.samples) + " x " +
                          std::to_string(dims.crosslines) + " x " + std::to_string(dims.inlines) +
                          " samples cannot be");
    }
    std::shared_ptr<Mapping> mapping;
    try {
        mapping = std::make_shared<Mapping>(Mapping{segy::MappedFile(path)});
    } catch (const segy::SegyError& e) {
        if (e.message() == "is empty (0 bytes)") {  // refused below, as any file too short
            mapping.reset();
        } else {
            throw VolumeError(path + ": cannot open: " + e.message());
        }
    }
    const std::uint64_t bytes = dims.count() * sizeof(float);
    const std::uint64_t size = mapping != nullptr ? mapping->file.size() : 0;
    if (offset > size || bytes > size - offset || offset % alignof(float) != 0) {
        throw VolumeError(path + ": is " + std::to_string(size) + " bytes, too short for " +
                          std::to_string(dims.count()) + " samples at byte " +
                          std::to_string(offset));
    }
    // Slices jump through the file: read what they touch, not the pages around it.
    ::madvise(mapping->address(), size, MADV_RANDOM);
    Volume v;
    v.dims_ = dims;
    v.data_ = reinterpret_cast<const float*>(mapping->file.data() + offset);
    v.mapping_ = std::move(mapping);
    return v;
}

bool Volume::damaged() const {
    return mapping_ != nullptr && mapping_->file.damaged();
}

void Volume::throwIfDamaged() const {
    if (damaged()) {
        try {
            mapping_->file.throwIfDamaged();
        } catch (const segy::SegyError& e) {
            throw VolumeError(e.what());
        }
    }
}

const std::string& Volume::mappedPath() const {
    static const std::string none;
    return mapping_ != nullptr ? mapping_->file.path() : none;
}

const float* Volume::inlineSlice(std::int64_t inlineIndex) const {
    if (inlineIndex < 0 || inlineIndex >= dims_.inlines) {
        throw VolumeError("inline index " + std::to_string(inlineIndex) + " outside 0.." +
                          std::to_string(dims_.inlines - 1));
    }
    const float* slice = data_ + index(0, 0, inlineIndex);
    if (mapping_ != nullptr) {
        // The map reads at random (time slices); an inline is one contiguous run: read it ahead.
        const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
        const auto start = reinterpret_cast<std::uintptr_t>(slice) & ~(page - 1);
        const auto end = reinterpret_cast<std::uintptr_t>(
            slice + static_cast<std::uint64_t>(dims_.samples) * dims_.crosslines);
        ::madvise(reinterpret_cast<void*>(start), end - start, MADV_WILLNEED);
    }
    return slice;
}

std::vector<float> Volume::crosslineSlice(std::int64_t crosslineIndex) const {
    if (crosslineIndex < 0 || crosslineIndex >= dims_.crosslines) {
        throw VolumeError("crossline index " + std::to_string(crosslineIndex) + " outside 0.." +
                          std::to_string(dims_.crosslines - 1));
    }
    const auto ns = static_cast<std::size_t>(dims_.samples);
    std::vector<float> slice(static_cast<std::size_t>(dims_.inlines) * ns);
    if (hasSliceCopy() && mapping_ != nullptr) {
        // Pages touched, expected: a run of L bytes at a random offset spans 1 + L / page.
        const double page = static_cast<double>(::sysconf(_SC_PAGESIZE));
        const double here = static_cast<double>(dims_.inlines) * (1.0 + 4.0 * ns / page);
        const double there = static_cast<double>(dims_.samples) *
                             (1.0 + static_cast<double>(sliceCopy_->runBytes()) / page);
        if (there < here && sliceCopy_->crosslineSlice(crosslineIndex, slice.data())) {
            return slice;
        }
    }
    for (std::int64_t il = 0; il < dims_.inlines; ++il) {
        std::memcpy(slice.data() + static_cast<std::size_t>(il) * ns,
                    data_ + index(0, crosslineIndex, il), ns * sizeof(float));
    }
    return slice;
}

Volume::SequentialPass::SequentialPass(const Volume& volume) : mapping_(volume.mapping_) {
    if (mapping_ != nullptr) {
        const auto* m = static_cast<const Mapping*>(mapping_.get());
        ::madvise(m->address(), m->file.size(), MADV_SEQUENTIAL);
    }
}

Volume::SequentialPass::~SequentialPass() {
    if (mapping_ != nullptr) {
        const auto* m = static_cast<const Mapping*>(mapping_.get());
        ::madvise(m->address(), m->file.size(), MADV_RANDOM);
    }
}

std::vector<float> Volume::timeSlice(std::int64_t sampleIndex) const {
    if (sampleIndex < 0 || sampleIndex >= dims_.samples) {
        throw VolumeError("sample index " + std::to_string(sampleIndex) + " outside 0.." +
                          std::to_string(dims_.samples - 1));
    }
    const auto traces = static_cast<std::size_t>(dims_.inlines * dims_.crosslines);
    std::vector<float> slice(traces);
    if (hasSliceCopy() && sliceCopy_->timeSlice(sampleIndex, slice.data())) {
        return slice;  // else damaged: from the samples
    }
    // One value per trace touches every page when a trace is shorter than a page.
    const SequentialPass sweep(*this);
    const auto ns = static_cast<std::size_t>(dims_.samples);
    const float* first = data_ + sampleIndex;
    for (std::size_t t = 0; t < traces; ++t) {
        slice[t] = first[t * ns];
    }
    return slice;
}

}  // namespace seisview::volume
