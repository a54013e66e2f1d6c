#pragma once
// Colour maps: lists of colour stops (fraction of the amplitude range -> RGB, linear in
// between), editable; the maps geoscientists know are named presets that give the first stops.
// And the amplitude range a map spans by default.

#include <optional>
#include <string>
#include <vector>

#include "seisview/render/TransferFunction.h"
#include "seisview/workarea/AmplitudeHistogram.h"
#include "seisview/workarea/Manifest.h"

class vtkLookupTable;

namespace seisview::scene {

enum class ColorMapName {
    Seismic,  // red (negative) - white (zero) - blue (positive)
    Grey,     // black (negative) - white (positive)
    Viridis,  // perceptually uniform, dark blue - green - yellow
};

const char* colorMapName(ColorMapName name);
/// "seismic", "grey" (or "gray"), "viridis"; nullopt for anything else.
std::optional<ColorMapName> colorMapFromName(const std::string& name);
std::vector<ColorMapName> allColorMaps();

struct ColorStop {
    double fraction = 0.0;  // of the amplitude range, 0..1
    render::Rgb color;
};
bool operator==(const ColorStop& a, const ColorStop& b);
bool operator!=(const ColorStop& a, const ColorStop& b);

/// Sorted by strictly increasing fraction, the first at 0 and the last at 1, colours in [0, 1]
/// (what isValidColorStops checks).
using ColorStops = std::vector<ColorStop>;

/// The named map's stops.
ColorStops colorStops(ColorMapName name);
/// The named map whose stops these are, if any (an edited map is none).
std::optional<ColorMapName> namedColorMap(const ColorStops& stops);
/// Empty when the stops are a colour map; else why not (e.g. "stop 2: fraction not above stop
/// 1's").
std::string colorStopsProblem(const ColorStops& stops);
/// The smallest gap between two stops' fractions (kept when dragging, so that no two coincide).
inline constexpr double kMinimumStopGap = 1e-3;

struct AmplitudeRange {
    double low = -1.0;
    double high = 1.0;
};

/// The clip of a seismic section by default: the 2% of samples farthest from zero saturate.
/// On real data (F3, Volve) that is 2.5 to 3.2 times the RMS amplitude (docs/architecture.md).
inline constexpr double kDefaultClipPercentile = 98.0;

/// Symmetric about zero at the `percent` percentile of |amplitude| (any percent in 0..100), as
/// OpendTect's clip rate of 100 - percent: (100 - percent)% of the samples lie beyond it. Where
/// that is 0 (mostly zeros), the largest magnitude; [-1, 1] for zeros alone or no samples.
AmplitudeRange defaultAmplitudeRange(const workarea::AmplitudeHistogram& histogram,
                                     double percent = kDefaultClipPercentile);

struct ColorMap {
    ColorMap() = default;
    ColorMap(ColorMapName name, AmplitudeRange amplitudes);
    ColorMap(ColorStops initialStops, AmplitudeRange amplitudes);

    ColorStops stops = colorStops(ColorMapName::Seismic);
    AmplitudeRange range;
};

/// A qualitative colour for category `i` (the first 20 distinct, then repeating).
render::Rgb categoricalColor(std::size_t i);
/// Formation codes as categories: over [lowest - 0.5, highest + 0.5], each integer code's unit
/// interval in one colour (categoricalColor of its place in `codes`; grey for an integer between
/// them that is not a code), changing within 1% of an interval at its edges. Empty codes: grey
/// over [0, 1]. With `colours` (one per code), code i takes colours[i] instead.
ColorMap categoricalColorMap(const std::vector<int>& codes,
                             const std::vector<render::Rgb>& colours = {});
/// "#rrggbb" as a colour; nullopt when it is not one.
std::optional<render::Rgb> colorFromHex(const std::string& text);
/// A kriged work area's formations in their colours: each its own (the well store's, kept in the
/// manifest) where it has one, else categoricalColor of its place. The slices, the volume, the
/// legend and the boreholes all use these.
std::vector<render::Rgb> formationColors(const std::vector<workarea::Formation>& formations);

/// The stops' colour at a fraction 0..1 of the range (clamped), linear between stops.
render::Rgb colorAt(const ColorStops& stops, double fraction);
render::Rgb colorAt(ColorMapName name, double fraction);
/// The colour map as a piecewise-linear function (a point per stop) over the amplitude range
/// (clamped outside).
render::ColorFunction colorFunction(const ColorMap& map);
/// A 256-entry lookup table over the range, opaque, clamping outside it (VTK's behaviour).
/// The caller owns the returned reference (Delete, or hand it to a vtkSmartPointer with Take).
vtkLookupTable* newLookupTable(const ColorMap& map);

}  // namespace seisview::scene
