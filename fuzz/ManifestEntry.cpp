#include <stdexcept>
#include <string>

#include "FuzzEntries.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/VolumePlacement.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::fuzz {

std::string manifestEntry(const std::uint8_t* data, std::size_t size) {
    std::string errors;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const workarea::Manifest manifest = workarea::manifestFromJson(text, "workarea.json");
        // What a reader does next: the header's placement, and the manifest written again.
        volatile double sink = workarea::headerPlacement(manifest).origin[0];
        sink = sink + static_cast<double>(manifest.sampleCount());
        sink = sink + static_cast<double>(workarea::toJson(manifest).size());
    } catch (const std::runtime_error& e) {  // WorkAreaError: by design
        errors += std::string(e.what()) + "\n";
    }
    return errors;
}

}  // namespace seisview::fuzz
