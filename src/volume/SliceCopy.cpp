#include "seisview/volume/SliceCopy.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "seisview/segy/MappedFile.h"
#include "seisview/workarea/AtomicFile.h"
#include "seisview/workarea/CacheChecksum.h"

// The file (docs/formats.md, "The slice copy"), little-endian: a header of headerBytes (a
// multiple of 4096, so that the runs start on a page) holding the magic, the dims, headerBytes,
// runBytes, the key, zeros, and the checksum of all of the header before it; then the runs,
// sample after sample (time-major), crossline after crossline within a sample: run r = sample *
// crosslines + crossline holds that crossline's float32 samples at that time, inline after
// inline, then the checksum of r (uint64) followed by those floats.
namespace seisview::volume {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the cache format is little-endian");
constexpr char kMagic[8] = {'S', 'V', 'S', 'L', 'I', 'C', 'E', '1'};
constexpr std::uint64_t kFixedHeader = 8 + 3 * 8 + 3 * 8;  // magic, dims, three sizes
constexpr std::uint64_t kAlign = 4096;
// Inlines gathered at once: each run gets 64 contiguous bytes per trace block.
constexpr std::int64_t kInlineBlock = 16;

std::uint64_t headerBytesFor(const std::string& key) {
    return (kFixedHeader + key.size() + 8 + kAlign - 1) / kAlign * kAlign;
}

template <typename T>
void put(std::string& bytes, std::size_t at, const T& value) {
    std::memcpy(bytes.data() + at, &value, sizeof(T));
}
template <typename T>
T get(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

std::string headerOf(const Dims& dims, const std::string& key) {
    const std::uint64_t size = headerBytesFor(key);
    std::string bytes(size, '\0');
    std::memcpy(bytes.data(), kMagic, sizeof(kMagic));
    put(bytes, 8, dims.samples);
    put(bytes, 16, dims.crosslines);
    put(bytes, 24, dims.inlines);
    put(bytes, 32, size);
    put(bytes, 40, static_cast<std::uint64_t>(4 * dims.inlines + 8));
    put(bytes, 48, static_cast<std::uint64_t>(key.size()));
    std::memcpy(bytes.data() + kFixedHeader, key.data(), key.size());
    workarea::CacheChecksum sum;
    sum.add(bytes.data(), size - 8);
    put(bytes, size - 8, sum.value());
    return bytes;
}

std::uint64_t runChecksum(std::uint64_t run, const unsigned char* floats, std::size_t bytes) {
    workarea::CacheChecksum sum;
    sum.add(&run, sizeof(run));  // a run read from the wrong place is damage too
    sum.add(floats, bytes);
    return sum.value();
}

bool readFully(int fd, std::uint64_t offset, unsigned char* out, std::uint64_t bytes) {
    while (bytes > 0) {
        const ssize_t got =
            ::pread(fd, out, std::min<std::uint64_t>(bytes, 1u << 30), static_cast<off_t>(offset));
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got <= 0) {
            return false;
        }
        out += got;
        offset += static_cast<std::uint64_t>(got);
        bytes -= static_cast<std::uint64_t>(got);
    }
    return true;
}

}  // namespace

SliceCopy::~SliceCopy() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

std::shared_ptr<const SliceCopy> SliceCopy::open(const std::string& file, const std::string& key,
                                                 const Dims& dims) {
    if (!dims.valid()) {
        return nullptr;
    }
    std::shared_ptr<SliceCopy> copy(new SliceCopy());
    copy->path_ = file;
    copy->dims_ = dims;
    copy->fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (copy->fd_ < 0) {
        return nullptr;
    }
    const std::string expected = headerOf(dims, key);
    std::vector<unsigned char> header(expected.size());
    struct stat st {};
    // The header this volume's copy has is known: the stored one must be it, byte for byte
    // (magic, dims, sizes, key and the checksum over them).
    if (!readFully(copy->fd_, 0, header.data(), header.size()) ||
        std::memcmp(header.data(), expected.data(), expected.size()) != 0 ||
        ::fstat(copy->fd_, &st) != 0) {
        return nullptr;
    }
    copy->headerBytes_ = expected.size();
    copy->runBytes_ = 4 * static_cast<std::uint64_t>(dims.inlines) + 8;
    const std::uint64_t runs =
        static_cast<std::uint64_t>(dims.samples) * static_cast<std::uint64_t>(dims.crosslines);
    if (static_cast<std::uint64_t>(st.st_size) != copy->headerBytes_ + runs * copy->runBytes_) {
        return nullptr;  // truncated or extended
    }
    // Slices jump through the file: read only the runs asked for, nothing around them.
    ::posix_fadvise(copy->fd_, 0, 0, POSIX_FADV_RANDOM);
    return copy;
}

void SliceCopy::build(const Volume& volume, const std::string& file, const std::string& key,
                      const SliceCopyProgress& progress, std::uint64_t blockBytes) {
    const Dims dims = volume.dims();
    if (volume.empty() || !dims.valid()) {
        throw VolumeError(file + ": no samples to make a slice copy of");
    }
    const std::int64_t ns = dims.samples;
    const std::int64_t nx = dims.crosslines;
    const std::int64_t ni = dims.inlines;
    const std::uint64_t runBytes = 4 * static_cast<std::uint64_t>(ni) + 8;
    // A block: crosslines [x0, x0 + perBlock) of samples [t0, t0 + samplesPerBlock), every inline.
    // Its runs are whole (all the inlines), so each is checksummed in memory; it reads a
    // contiguous range of each inline, and writes a contiguous range of runs per sample. Only a
    // crossline larger than blockBytes is cut along the samples too.
    const std::uint64_t crosslineBytes = static_cast<std::uint64_t>(ns) * runBytes;
    const std::int64_t perBlock = static_cast<std::int64_t>(
        std::clamp<std::uint64_t>(blockBytes / crosslineBytes, 1, static_cast<std::uint64_t>(nx)));
    const std::int64_t samplesPerBlock =
        perBlock > 1 ? ns
                     : static_cast<std::int64_t>(std::clamp<std::uint64_t>(
                           blockBytes / runBytes, 1, static_cast<std::uint64_t>(ns)));
    const std::int64_t crosslineBlocks = (nx + perBlock - 1) / perBlock;
    const std::int64_t sampleBlocks = (ns + samplesPerBlock - 1) / samplesPerBlock;
    const double blocks = static_cast<double>(crosslineBlocks * sampleBlocks);
    const std::string header = headerOf(dims, key);
    const std::uint64_t size =
        header.size() + static_cast<std::uint64_t>(ns) * static_cast<std::uint64_t>(nx) * runBytes;
    const float* data = volume.data();
    const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
    // The map reads only the pages touched (MADV_RANDOM): each inline's part of a block is read
    // ahead as it comes, exactly its pages, none beyond (a pass reading ahead would read the next
    // block's crosslines too, to be dropped before their turn); once copied its pages are let go
    // of (unmapped here: the page cache may drop them first), as a pass drops them behind it.
    const auto advise = [&](std::int64_t t0, std::int64_t x0, std::int64_t il, std::uint64_t floats,
                            int advice) {
        if (!volume.isMapped()) {
            return;
        }
        const float* first = data + volume.index(t0, x0, il);
        const auto start = reinterpret_cast<std::uintptr_t>(first) & ~(page - 1);
        const auto end = reinterpret_cast<std::uintptr_t>(first + floats);
        ::madvise(reinterpret_cast<void*>(start), end - start, advice);
    };
    volume.throwIfDamaged();
    workarea::SizedAtomicFile out(file, "the slice copy", size, /*makeFolder=*/true);
    out.write(header.data(), header.size(), 0);
    std::vector<unsigned char> block(static_cast<std::size_t>(perBlock * samplesPerBlock) *
                                     runBytes);
    std::int64_t done = 0;
    for (std::int64_t x0 = 0; x0 < nx; x0 += perBlock) {
        const std::int64_t xn = std::min(perBlock, nx - x0);
        for (std::int64_t t0 = 0; t0 < ns; t0 += samplesPerBlock) {
            const std::int64_t tn = std::min(samplesPerBlock, ns - t0);
            // Contiguous in the volume: whole traces, or one trace's samples.
            const auto span = static_cast<std::uint64_t>((xn - 1) * ns + tn);
            // Run (t, x) of the block at (t - t0) * xn + (x - x0): as they lie in the file.
            for (std::int64_t i0 = 0; i0 < ni; i0 += kInlineBlock) {
                const std::int64_t in = std::min(kInlineBlock, ni - i0);
                if (i0 == 0) {
                    for (std::int64_t k = 0; k < in; ++k) {
                        advise(t0, x0, k, span, MADV_WILLNEED);
                    }
                }
                for (std::int64_t k = i0 + in; k < std::min(ni, i0 + in + kInlineBlock); ++k) {
                    advise(t0, x0, k, span,
                           MADV_WILLNEED);  // the next inlines' while these are copied
                }
                for (std::int64_t x = 0; x < xn; ++x) {
                    const float* trace[kInlineBlock];
                    for (std::int64_t k = 0; k < in; ++k) {
                        trace[k] = data + volume.index(t0, x0 + x, i0 + k);
                    }
                    for (std::int64_t s = 0; s < tn; ++s) {
                        unsigned char* to = block.data() +
                                            static_cast<std::uint64_t>(s * xn + x) * runBytes +
                                            static_cast<std::uint64_t>(i0) * 4;
                        for (std::int64_t k = 0; k < in; ++k) {
                            std::memcpy(to + 4 * k, trace[k] + s, 4);  // bits as they are
                        }
                    }
                }
                if (i0 + in < ni && progress &&
                    !progress((static_cast<double>(done) +
                               static_cast<double>(i0 + in) / static_cast<double>(ni)) /
                              blocks)) {
                    throw SliceCopyCancelled();
                }
            }
            for (std::int64_t il = 0; il < ni; ++il) {
                advise(t0, x0, il, span, MADV_DONTNEED);
            }
            for (std::int64_t s = 0; s < tn; ++s) {
                const std::uint64_t firstRun = static_cast<std::uint64_t>((t0 + s) * nx + x0);
                unsigned char* runs = block.data() + static_cast<std::uint64_t>(s * xn) * runBytes;
                for (std::int64_t x = 0; x < xn; ++x) {
                    unsigned char* run = runs + static_cast<std::uint64_t>(x) * runBytes;
                    const std::uint64_t sum =
                        runChecksum(firstRun + static_cast<std::uint64_t>(x), run, runBytes - 8);
                    std::memcpy(run + runBytes - 8, &sum, 8);
                }
                out.write(runs, static_cast<std::uint64_t>(xn) * runBytes,
                          header.size() + firstRun * runBytes);
            }
            ++done;
            if (progress && !progress(static_cast<double>(done) / blocks)) {
                throw SliceCopyCancelled();
            }
        }
    }
    // A copy of a volume cut short meanwhile holds its zeros: never put in place.
    volume.throwIfDamaged();
    out.commit();
}

bool SliceCopy::readRuns(std::uint64_t firstRun, std::uint64_t runs, unsigned char* buffer) const {
    return readFully(fd_, headerBytes_ + firstRun * runBytes_, buffer, runs * runBytes_);
}

bool SliceCopy::runIntact(std::uint64_t run, const unsigned char* bytes) const {
    return runChecksum(run, bytes, runBytes_ - 8) == get<std::uint64_t>(bytes + runBytes_ - 8);
}

bool SliceCopy::verify(const SliceCopyProgress& progress) const {
    const auto nx = static_cast<std::uint64_t>(dims_.crosslines);
    const auto ns = static_cast<std::uint64_t>(dims_.samples);
    // Whole planes, some 16 MiB at a time.
    const std::uint64_t perRead =
        std::clamp<std::uint64_t>((std::uint64_t{16} << 20) / (nx * runBytes_), 1, ns);
    std::vector<unsigned char> buffer(perRead * nx * runBytes_);
    for (std::uint64_t t0 = 0; t0 < ns; t0 += perRead) {
        const std::uint64_t count = std::min(perRead, ns - t0);
        if (!readRuns(t0 * nx, count * nx, buffer.data())) {
            damaged_ = true;
            return false;
        }
        for (std::uint64_t r = 0; r < count * nx; ++r) {
            if (!runIntact(t0 * nx + r, buffer.data() + r * runBytes_)) {
                damaged_ = true;
                return false;
            }
        }
        if (progress && !progress(static_cast<double>(t0 + count) / static_cast<double>(ns))) {
            throw SliceCopyCancelled();
        }
    }
    return true;
}

bool SliceCopy::timeSlice(std::int64_t sample, float* out) const {
    if (damaged() || sample < 0 || sample >= dims_.samples) {
        return false;
    }
    const auto nx = static_cast<std::uint64_t>(dims_.crosslines);
    const auto ni = static_cast<std::uint64_t>(dims_.inlines);
    const std::uint64_t first = static_cast<std::uint64_t>(sample) * nx;
    std::vector<unsigned char> plane(nx * runBytes_);
    if (!readRuns(first, nx, plane.data())) {
        damaged_ = true;
        return false;
    }
    for (std::uint64_t xl = 0; xl < nx; ++xl) {
        const unsigned char* run = plane.data() + xl * runBytes_;
        if (!runIntact(first + xl, run)) {
            damaged_ = true;
            return false;
        }
        for (std::uint64_t il = 0; il < ni; ++il) {
            std::memcpy(out + il * nx + xl, run + 4 * il, 4);
        }
    }
    return true;
}

bool SliceCopy::crosslineSlice(std::int64_t crossline, float* out) const {
    if (damaged() || crossline < 0 || crossline >= dims_.crosslines) {
        return false;
    }
    const auto nx = static_cast<std::uint64_t>(dims_.crosslines);
    const auto ns = static_cast<std::uint64_t>(dims_.samples);
    const auto ni = static_cast<std::uint64_t>(dims_.inlines);
    std::vector<unsigned char> run(runBytes_);
    for (std::uint64_t t = 0; t < ns; ++t) {
        const std::uint64_t r = t * nx + static_cast<std::uint64_t>(crossline);
        if (!readRuns(r, 1, run.data()) || !runIntact(r, run.data())) {
            damaged_ = true;
            return false;
        }
        for (std::uint64_t il = 0; il < ni; ++il) {
            std::memcpy(out + il * ns + t, run.data() + 4 * il, 4);
        }
    }
    return true;
}

SliceCopyStatus prepareSliceCopy(const Volume& volume, const SliceCopyProgress& progress) {
    const auto& cache = volume.derivedCache();
    if (!cache) {
        throw VolumeError("the volume has no derived cache to keep a slice copy in");
    }
    SliceCopyStatus status;
    status.path = (std::filesystem::path(cache->folder) / kSliceCopyName).string();
    std::error_code error;
    const bool exists = std::filesystem::exists(status.path, error);
    const auto copy = exists ? SliceCopy::open(status.path, cache->key, volume.dims()) : nullptr;
    // One progress from 0 to 1: the check's, then the build's over what the check left.
    double checked = 0.0;
    const SliceCopyProgress checking = [&](double f) {
        checked = f;
        return !progress || progress(f);
    };
    if (copy != nullptr && copy->verify(checking)) {
        return status;
    }
    status.built = true;
    status.reason = copy != nullptr ? "damaged" : exists ? "stale" : "missing";
    volume.throwIfDamaged();
    const SliceCopyProgress building = [&](double f) {
        return !progress || progress(checked + (1.0 - checked) * f);
    };
    SliceCopy::build(volume, status.path, cache->key, building);
    return status;
}

Volume withCurrentSliceCopy(const Volume& volume) {
    const auto& cache = volume.derivedCache();
    if (!cache || volume.empty()) {
        return volume;
    }
    auto copy = SliceCopy::open((std::filesystem::path(cache->folder) / kSliceCopyName).string(),
                                cache->key, volume.dims());
    return copy != nullptr ? volume.withSliceCopy(std::move(copy)) : volume;
}

}  // namespace seisview::volume
