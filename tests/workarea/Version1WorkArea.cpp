#include "Version1WorkArea.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"

namespace seisview::test {

namespace fs = std::filesystem;

namespace {

// The file's samples moved behind version 1's header; returns their new offset.
std::uint64_t rewriteVolume(const fs::path& file, std::uint64_t offset, const workarea::Manifest& m,
                            const std::string& array) {
    const workarea::VolumePlacement header = workarea::headerPlacement(m);
    const workarea::VtiLayout layout =
        workarea::vtiLayout(m.dims(), header.origin, header.spacing, array);
    const std::vector<std::uint8_t> bytes = readFile(file);
    if (bytes.size() < offset + layout.dataBytes) {
        throw std::runtime_error(file.string() + " is shorter than its samples");
    }
    std::vector<std::uint8_t> out(layout.header.begin(), layout.header.end());
    const auto first = bytes.begin() + static_cast<std::ptrdiff_t>(offset);
    out.insert(out.end(), first, first + static_cast<std::ptrdiff_t>(layout.dataBytes));
    out.insert(out.end(), layout.trailer.begin(), layout.trailer.end());
    writeFile(file, out);
    return layout.dataOffset;
}

}  // namespace

void downgradeToVersion1(const fs::path& folder) {
    workarea::Manifest m = workarea::readManifest(folder.string());
    m.formatVersion = 1;  // headerPlacement now gives version 1's header
    m.placement.reset();
    m.volume.offset = rewriteVolume(folder / m.volume.path, m.volume.offset, m, m.volume.array);
    for (workarea::ExtraArray& a : m.arrays) {
        a.offset = rewriteVolume(folder / a.path, a.offset, m, a.name);
    }
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(workarea::toJson(m));
    if (j.contains("coordinates") && j["coordinates"].is_object()) {
        j["coordinates"].erase("unit");
    }
    const std::string text = j.dump(2) + "\n";
    writeFile(folder / workarea::kManifestName,
              std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace seisview::test
