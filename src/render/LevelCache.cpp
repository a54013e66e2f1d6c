#include "LevelCache.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "CacheFile.h"

// The file: a header of fixed fields in this machine's (little-endian) byte order, the key, zeros
// up to a multiple of 64 bytes (the samples aligned as a mapped work area's are), the float32
// samples in the volume's order, then the checksum of all of that (detail::Checksum).
namespace seisview::render::detail {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the cache format is little-endian");
constexpr char kLevelMagic[8] = {'S', 'V', 'L', 'E', 'V', 'E', 'L', '1'};
constexpr std::size_t kHeaderAlignment = 64;
// Checked and written in chunks, with progress and cancel between them.
constexpr std::uint64_t kChunkBytes = std::uint64_t{1} << 24;

std::string levelHeader(const volume::Dims& dims, const std::string& key) {
    std::ostringstream bytes;
    bytes.write(kLevelMagic, sizeof(kLevelMagic));
    writeValue(bytes, dims.samples);
    writeValue(bytes, dims.crosslines);
    writeValue(bytes, dims.inlines);
    writeValue(bytes, static_cast<std::uint64_t>(key.size()));
    bytes << key;
    std::string header = bytes.str();
    header.resize((header.size() + kHeaderAlignment - 1) / kHeaderAlignment * kHeaderAlignment,
                  '\0');
    return header;
}

}  // namespace

volume::DerivedCache levelCache(const volume::DerivedCache& fine, int level) {
    const std::string name = "level-" + std::to_string(level);
    // The format in the key too: a level made another way is stale, and so are the copies and
    // grids made from it.
    return {(std::filesystem::path(fine.folder) / name).string(),
            fine.key + " " + name + " " + std::string(kLevelMagic, sizeof(kLevelMagic))};
}

std::string levelSamplesFile(const volume::DerivedCache& fine, int level) {
    return (std::filesystem::path(levelCache(fine, level).folder) / "samples-float32.bin").string();
}

std::optional<volume::Volume> readLevelSamples(const std::string& file, const std::string& key,
                                               const volume::Dims& dims,
                                               const QuantizeProgress& progress) {
    const std::string header = levelHeader(dims, key);
    std::ifstream in(file, std::ios::binary);
    std::string stored(header.size(), '\0');
    if (!in.read(stored.data(), static_cast<std::streamsize>(stored.size())) || stored != header) {
        return std::nullopt;  // missing, stale (another key or shape) or not ours
    }
    const std::uint64_t sampleBytes = dims.count() * sizeof(float);
    std::error_code error;
    if (std::filesystem::file_size(file, error) != header.size() + sampleBytes + 8 || error) {
        return std::nullopt;  // truncated or extended
    }
    std::uint64_t storedSum = 0;
    if (!in.seekg(static_cast<std::streamoff>(header.size() + sampleBytes)) ||
        !readValue(in, storedSum)) {
        return std::nullopt;
    }
    volume::Volume samples;
    try {
        samples = volume::Volume::mapFile(file, header.size(), dims);
    } catch (const volume::VolumeError&) {
        return std::nullopt;  // replaced or cut short since
    }
    Checksum sum;
    sum.add(header);
    {
        const volume::Volume::SequentialPass pass(samples);
        const char* bytes = reinterpret_cast<const char*>(samples.data());
        for (std::uint64_t done = 0; done < sampleBytes;) {
            const std::uint64_t chunk = std::min(kChunkBytes, sampleBytes - done);
            sum.add(bytes + done, chunk);
            done += chunk;
            if (progress &&
                !progress(static_cast<double>(done) / static_cast<double>(sampleBytes))) {
                throw QuantizationCancelled();
            }
        }
    }
    if (samples.damaged() || sum.value() != storedSum) {
        return std::nullopt;  // damaged on disk after it was written whole
    }
    return samples;
}

volume::Volume writeLevelSamples(const std::string& file, const std::string& key,
                                 const volume::Volume& level, const QuantizeProgress& progress) {
    const std::string header = levelHeader(level.dims(), key);
    // The cache folder (the level folder's parent) only where the work area is still there;
    // writeFileAtomically makes the level's folder.
    std::error_code error;
    std::filesystem::create_directory(std::filesystem::path(file).parent_path().parent_path(),
                                      error);  // a failure shows in the write below
    const char* bytes = reinterpret_cast<const char*>(level.data());
    const std::uint64_t sampleBytes = level.dims().count() * sizeof(float);
    writeFileAtomically(file, "a level of detail's samples", [&](std::ostream& out) {
        writeSummed(out, header, bytes, sampleBytes, [&](std::uint64_t done) {
            if (progress &&
                !progress(static_cast<double>(done) / static_cast<double>(sampleBytes))) {
                throw QuantizationCancelled();  // the temporary file is removed
            }
        });
    });
    return volume::Volume::mapFile(file, header.size(), level.dims());
}

}  // namespace seisview::render::detail
