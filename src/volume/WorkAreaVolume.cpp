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
    area.volume = Volume::mapFile((base / m.volume.path).string(), m.volume.offset,
                                  {m.samples.count, m.crosslines.count, m.inlines.count});
    const auto maskPath = base / m.traceMaskPath;
    std::ifstream mask(maskPath, std::ios::binary);
    area.traceMask.assign(std::istreambuf_iterator<char>(mask), std::istreambuf_iterator<char>());
    if (area.traceMask.size() != static_cast<std::size_t>(m.crosslines.count * m.inlines.count)) {
        throw workarea::WorkAreaError(maskPath.string(),
                                      "the trace mask does not match the survey's " +
                                          std::to_string(m.inlines.count) + " x " +
                                          std::to_string(m.crosslines.count) + " traces");
    }
    return area;
}

}  // namespace seisview::volume
