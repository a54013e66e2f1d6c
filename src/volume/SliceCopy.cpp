#include "seisview/volume/SliceCopy.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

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
// The output held in memory per pass over the volume.
constexpr std::uint64_t kPassBytes = std::uint64_t{256} << 20;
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
                      const SliceCopyProgress& progress) {
    const Dims dims = volume.dims();
    if (volume.empty() || !dims.valid()) {
        throw VolumeError(file + ": no samples to make a slice copy of");
    }
    const std::int64_t ns = dims.samples;
    const std::int64_t nx = dims.crosslines;
    const std::int64_t ni = dims.inlines;
    const std::uint64_t runBytes = 4 * static_cast<std::uint64_t>(ni) + 8;
    const std::uint64_t planeBytes = static_cast<std::uint64_t>(nx) * runBytes;
    const std::int64_t perPass = static_cast<std::int64_t>(
        std::clamp<std::uint64_t>(kPassBytes / planeBytes, 1, static_cast<std::uint64_t>(ns)));
    const std::int64_t passes = (ns + perPass - 1) / perPass;
    const std::int64_t blocks = (ni + kInlineBlock - 1) / kInlineBlock;
    const std::string header = headerOf(dims, key);
    const float* data = volume.data();
    workarea::writeFileAtomically(
        file, "the slice copy",
        [&](std::ostream& out) {
            out.write(header.data(), static_cast<std::streamsize>(header.size()));
            std::vector<unsigned char> slab(static_cast<std::size_t>(perPass) * planeBytes);
            const Volume::SequentialPass pass(volume);
            for (std::int64_t p = 0; p < passes && out; ++p) {
                const std::int64_t t0 = p * perPass;
                const std::int64_t count = std::min(perPass, ns - t0);
                for (std::int64_t b = 0; b < blocks; ++b) {
                    const std::int64_t i0 = b * kInlineBlock;
                    const std::int64_t in = std::min(kInlineBlock, ni - i0);
                    for (std::int64_t xl = 0; xl < nx; ++xl) {
                        const float* trace[kInlineBlock];
                        for (std::int64_t k = 0; k < in; ++k) {
                            trace[k] = data + volume.index(t0, xl, i0 + k);
                        }
                        for (std::int64_t s = 0; s < count; ++s) {
                            unsigned char* to = slab.data() +
                                                static_cast<std::uint64_t>(s * nx + xl) * runBytes +
                                                static_cast<std::uint64_t>(i0) * 4;
                            for (std::int64_t k = 0; k < in; ++k) {
                                std::memcpy(to + 4 * k, trace[k] + s, 4);  // bits as they are
                            }
                        }
                    }
                    if (progress && !progress(static_cast<double>(p * blocks + b + 1) /
                                              static_cast<double>(passes * blocks))) {
                        throw SliceCopyCancelled();
                    }
                }
                const std::uint64_t firstRun = static_cast<std::uint64_t>(t0 * nx);
                for (std::uint64_t r = 0; r < static_cast<std::uint64_t>(count * nx); ++r) {
                    unsigned char* run = slab.data() + r * runBytes;
                    const std::uint64_t sum = runChecksum(firstRun + r, run, runBytes - 8);
                    std::memcpy(run + runBytes - 8, &sum, 8);
                }
                out.write(
                    reinterpret_cast<const char*>(slab.data()),
                    static_cast<std::streamsize>(static_cast<std::uint64_t>(count) * planeBytes));
            }
            // A copy of a volume cut short meanwhile holds its zeros: never put in place.
            volume.throwIfDamaged();
        },
        /*makeFolder=*/true);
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
    if (copy != nullptr && copy->verify(progress)) {
        return status;
    }
    status.built = true;
    status.reason = copy != nullptr ? "damaged" : exists ? "stale" : "missing";
    volume.throwIfDamaged();
    SliceCopy::build(volume, status.path, cache->key, progress);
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
