#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "FuzzEntries.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::fuzz {
namespace {

// A name the manifest gives that may be written inside the work area (no folders, no "..").
bool plainName(const std::string& name) {
    return !name.empty() && name.size() < 64 && name.find('/') == std::string::npos &&
           name != "." && name != ".." && name != workarea::kManifestName;
}

void write(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr || std::fwrite(data, 1, size, file) != size || std::fclose(file) != 0) {
        std::abort();  // the harness failed, not the input
    }
}

}  // namespace

std::string workAreaEntry(const std::uint8_t* data, std::size_t size) {
    std::string errors;
    const std::uint8_t* end = data + size;
    const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
    const std::uint8_t* vti = nul != nullptr ? nul + 1 : end;
    const std::size_t manifestBytes = static_cast<std::size_t>((nul != nullptr ? nul : end) - data);

    const std::filesystem::path folder = std::filesystem::path(scratchFolder()) / "workarea";
    std::error_code error;
    std::filesystem::remove_all(folder, error);
    std::filesystem::create_directories(folder);
    write(folder / workarea::kManifestName, data, manifestBytes);
    try {
        // The files the manifest names, so that the fuzzer reaches past "no such file".
        const workarea::Manifest m = workarea::manifestFromJson(
            std::string(reinterpret_cast<const char*>(data), manifestBytes), "workarea.json");
        if (plainName(m.volume.path)) {
            write(folder / m.volume.path, vti, static_cast<std::size_t>(end - vti));
        }
        // Each further array's file: the volume's with the array renamed in its header (the
        // quoted name, before the samples), as a writer makes them.
        const std::string volumeName = "\"" + m.volume.array + "\"";
        for (const workarea::ExtraArray& array : m.arrays) {
            if (plainName(array.path)) {
                std::string file(reinterpret_cast<const char*>(vti),
                                 static_cast<std::size_t>(end - vti));
                const std::size_t header = file.find("<AppendedData");
                for (std::size_t at = file.find(volumeName); at != std::string::npos && at < header;
                     at = file.find(volumeName, at + 1)) {
                    file.replace(at, volumeName.size(), "\"" + array.name + "\"");
                }
                write(folder / array.path, reinterpret_cast<const std::uint8_t*>(file.data()),
                      file.size());
            }
        }
        const auto dims = m.dims();
        const std::uint64_t traces =
            static_cast<std::uint64_t>(dims[1]) * static_cast<std::uint64_t>(dims[2]);
        if (plainName(m.traceMaskPath) && dims[1] > 0 && dims[2] > 0 && traces <= (1u << 20)) {
            const std::vector<std::uint8_t> mask(traces, 1);
            write(folder / m.traceMaskPath, mask.data(), mask.size());
        }
    } catch (const std::runtime_error&) {
        // openWorkArea says so too
    }
    try {
        const volume::OpenWorkArea area = volume::openWorkArea(folder.string());
        // The corners of the volume and of each array: the map must hold every sample.
        const volume::Dims& d = area.volume.dims();
        volatile float sink = 0.0f;
        if (d.samples > 0 && d.crosslines > 0 && d.inlines > 0) {
            sink = sink + area.volume.at(0, 0, 0) +
                   area.volume.at(d.samples - 1, d.crosslines - 1, d.inlines - 1);
            for (const auto& [name, array] : area.arrays) {
                sink = sink + array.at(d.samples - 1, d.crosslines - 1, d.inlines - 1);
            }
        }
        for (const std::uint8_t present : area.traceMask) {
            sink = sink + static_cast<float>(present);
        }
    } catch (const std::runtime_error& e) {  // WorkAreaError, VolumeError: by design
        errors += std::string(e.what()) + "\n";
    }
    return errors;
}

}  // namespace seisview::fuzz
