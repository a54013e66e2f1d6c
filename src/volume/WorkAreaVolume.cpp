#include "seisview/volume/WorkAreaVolume.h"

#include <filesystem>
#include <fstream>

#include "seisview/volume/SliceCopy.h"
#include "seisview/workarea/WorkAreaCheck.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::volume {
namespace {

// Maps the samples of a work area's .vti file, after checking that the VTK file's own byte
// count, just before the samples, says what the manifest says.
Volume mapVti(const std::string& path, std::uint64_t offset, const Dims& dims) {
    Volume volume = Volume::mapFile(path, offset, dims);
    std::ifstream vti(path, std::ios::binary);
    unsigned char count[8] = {};
    if (offset >= 8) {
        vti.seekg(static_cast<std::streamoff>(offset - 8));
        vti.read(reinterpret_cast<char*>(count), 8);
    }
    std::uint64_t bytes = 0;
    for (int i = 7; i >= 0; --i) {
        bytes = bytes << 8 | count[i];
    }
    if (offset < 8 || !vti || bytes != dims.count() * sizeof(float)) {
        throw workarea::WorkAreaError(path, "its appended data does not hold the " +
                                                std::to_string(dims.count()) +
                                                " samples the manifest describes");
    }
    return volume;
}

}  // namespace

OpenWorkArea openWorkArea(const std::string& folder) {
    // A damaged work area is refused with every problem named, before anything is mapped.
    workarea::WorkAreaHealth health = workarea::checkWorkArea(folder);
    workarea::requireHealthy(folder, health);
    OpenWorkArea area;
    area.path = folder;
    area.manifest = std::move(*health.manifest);
    const workarea::Manifest& m = area.manifest;
    const bool kriged = m.kind == workarea::WorkAreaKind::Kriged;
    const std::filesystem::path base(folder);
    const std::string volumePath = (base / m.volume.path).string();
    const auto d = m.dims();
    const Dims dims{d[0], d[1], d[2]};  // fastest first, whatever the fields' names
    area.volume = mapVti(volumePath, m.volume.offset, dims);
    // Derived copies live in the work area's cache folder, keyed by the volume file as it is
    // now: a file converted again (or touched) has another size or time, and the caches
    // built from the old one are not used.
    std::error_code error;
    const auto modified = std::filesystem::last_write_time(volumePath, error);
    const auto size = std::filesystem::file_size(volumePath, error);
    if (!error) {
        area.volume = area.volume.withDerivedCache(
            {(base / kDerivedCacheFolder).string(),
             m.volume.path + " " + std::to_string(size) + " bytes, modified " +
                 std::to_string(modified.time_since_epoch().count()) + ", samples at " +
                 std::to_string(m.volume.offset) + ", " + std::to_string(dims.samples) + " x " +
                 std::to_string(dims.crosslines) + " x " + std::to_string(dims.inlines)});
        // A current slice copy serves crossline and time slices (its header is all it reads).
        area.volume = withCurrentSliceCopy(area.volume);
    }
    for (const workarea::ExtraArray& array : m.arrays) {
        area.arrays.emplace_back(array.name,
                                 mapVti((base / array.path).string(), array.offset, dims));
    }
    const std::uint64_t traces =
        static_cast<std::uint64_t>(dims.crosslines) * static_cast<std::uint64_t>(dims.inlines);
    if (kriged) {  // a grid has no missing traces, hence no mask file
        area.traceMask.assign(traces, 1);
        return area;
    }
    const auto maskPath = base / m.traceMaskPath;
    std::ifstream mask(maskPath, std::ios::binary);
    area.traceMask.assign(std::istreambuf_iterator<char>(mask), std::istreambuf_iterator<char>());
    if (area.traceMask.size() != traces) {
        throw workarea::WorkAreaError(maskPath.string(),
                                      "the trace mask does not match the survey's " +
                                          std::to_string(m.inlines.count) + " x " +
                                          std::to_string(m.crosslines.count) + " traces");
    }
    return area;
}

void throwIfDamaged(const OpenWorkArea& area) {
    area.volume.throwIfDamaged();
    for (const auto& [name, array] : area.arrays) {
        array.throwIfDamaged();
    }
}

}  // namespace seisview::volume
