#include "seisview/volume/WorkAreaVolume.h"

#include <filesystem>
#include <fstream>

#include "seisview/workarea/WorkAreaError.h"

namespace seisview::volume {

OpenWorkArea openWorkArea(const std::string& folder) {
    OpenWorkArea area;
    area.path = folder;
    area.manifest = workarea::readManifest(folder);
    const workarea::Manifest& m = area.manifest;
    if (m.volume.dtype != "float32" || m.volume.byteOrder != "little" ||
        m.volume.axes != std::array<std::string, 3>{"sample", "crossline", "inline"}) {
        throw workarea::WorkAreaError(folder, "the volume's layout (" + m.volume.dtype + ", " +
                                                  m.volume.byteOrder +
                                                  ") is not one this seisview reads");
    }
    const std::filesystem::path base(folder);
    const std::string volumePath = (base / m.volume.path).string();
    const Dims dims{m.samples.count, m.crosslines.count, m.inlines.count};
    area.volume = Volume::mapFile(volumePath, m.volume.offset, dims);
    // The VTK file's own byte count, just before the samples, must say the same.
    std::ifstream vti(volumePath, std::ios::binary);
    unsigned char count[8] = {};
    if (m.volume.offset >= 8) {
        vti.seekg(static_cast<std::streamoff>(m.volume.offset - 8));
        vti.read(reinterpret_cast<char*>(count), 8);
    }
    std::uint64_t bytes = 0;
    for (int i = 7; i >= 0; --i) {
        bytes = bytes << 8 | count[i];
    }
    if (!vti || bytes != dims.count() * sizeof(float)) {
        throw workarea::WorkAreaError(volumePath, "its appended data does not hold the " +
                                                      std::to_string(dims.count()) +
                                                      " samples the manifest describes");
    }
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
    }
    const auto maskPath = base / m.traceMaskPath;
    std::ifstream mask(maskPath, std::ios::binary);
    area.traceMask.assign(std::istreambuf_iterator<char>(mask), std::istreambuf_iterator<char>());
    if (area.traceMask.size() != static_cast<std::uint64_t>(m.crosslines.count) *
                                     static_cast<std::uint64_t>(m.inlines.count)) {
        throw workarea::WorkAreaError(maskPath.string(),
                                      "the trace mask does not match the survey's " +
                                          std::to_string(m.inlines.count) + " x " +
                                          std::to_string(m.crosslines.count) + " traces");
    }
    return area;
}

}  // namespace seisview::volume
