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
