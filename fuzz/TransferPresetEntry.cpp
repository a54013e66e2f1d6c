#include <stdexcept>
#include <string>

#include "FuzzEntries.h"
#include "seisview/scene/TransferPresets.h"

namespace seisview::fuzz {

std::string transferPresetEntry(const std::uint8_t* data, std::size_t size) {
    std::string errors;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const scene::TransferPreset preset = scene::transferPresetFromJson(text, "preset.json");
        // Applied as the scene applies it, and saved again.
        const render::TransferFunction function =
            scene::makeTransferFunction(preset, scene::AmplitudeRange{-2.0, 3.0}, 0.5);
        volatile double sink = static_cast<double>(scene::toJson(preset).size());
        sink = sink + static_cast<double>(sizeof function);
    } catch (const std::runtime_error& e) {  // malformed content: by design
        errors += std::string(e.what()) + "\n";
    }
    return errors;
}

}  // namespace seisview::fuzz
