#pragma once
// Transfer-function presets for seismic volumes, independent of a survey's amplitudes: opacity
// points are given as fractions of the amplitude clip (x = -1 is the negative clip, +1 the
// positive), and the colour comes from a colour map (its stops) over the clip. Saved and loaded
// as JSON:
//   {"name": "...", "color_map": "seismic", "color_stops": [[0, 1, 0, 0], [0.5, 1, 1, 1], ...],
//    "clip_percentile": 98, "opacity": [[-1, 0.6], [-0.3, 0], [0.3, 0], [1, 0.6]],
//    "unit_distance_voxels": 1}
// "color_stops" ([fraction, r, g, b], all 0..1) win over "color_map", which names the preset the
// stops are ("custom" once edited); files without stops take the named map's.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seisview/render/TransferFunction.h"
#include "seisview/scene/ColorMaps.h"

namespace seisview::scene {

struct TransferPreset {
    std::string name;
    ColorStops colorMap = colorStops(ColorMapName::Seismic);
    /// The amplitude range: defaultAmplitudeRange(histogram, this), the slices' default too.
    double clipPercentile = kDefaultClipPercentile;
    std::vector<std::pair<double, double>> opacity;  // (fraction of the clip, opacity 0..1)
    double unitDistanceVoxels = 1.0;  // scalar opacity unit distance, in smallest voxel spacings
};

/// Built-in presets: "seismic-strong" (only the strongest amplitudes), "seismic-soft" (a light
/// haze of every amplitude), "opaque" (everything fully opaque: an extreme), "transparent"
/// (nothing visible: the other extreme), "grey-strong".
const std::vector<TransferPreset>& builtInPresets();
std::optional<TransferPreset> builtInPreset(const std::string& name);

std::string toJson(const TransferPreset& preset);
/// Throws std::runtime_error naming `origin` (and the key) on malformed content.
TransferPreset transferPresetFromJson(const std::string& text, const std::string& origin);
TransferPreset loadTransferPreset(const std::string& path);
/// Written under a temporary name and renamed into place. Throws std::runtime_error.
void saveTransferPreset(const TransferPreset& preset, const std::string& path);

/// The preset applied to an amplitude range: colour map and opacity over [low, high];
/// `smallestSpacing` (world units) converts the unit distance.
render::TransferFunction makeTransferFunction(const TransferPreset& preset,
                                              const AmplitudeRange& range, double smallestSpacing);

}  // namespace seisview::scene
