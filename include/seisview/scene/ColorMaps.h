#pragma once
// Colour maps geoscientists know, and the amplitude range they span by default.

#include <optional>
#include <string>
#include <vector>

#include "seisview/render/TransferFunction.h"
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

struct AmplitudeRange {
    double low = -1.0;
    double high = 1.0;
};

/// Symmetric about zero, clipped at the `percent` percentile of |amplitude| the manifest
/// records (the larger of |p| and |100 - p|); the min/max when the percentile is not recorded;
/// [-1, 1] for a volume of zeros.
AmplitudeRange defaultAmplitudeRange(const workarea::Statistics& statistics, double percent = 99.0);

struct ColorMap {
    ColorMapName name = ColorMapName::Seismic;
    AmplitudeRange range;
};

/// The map's colour at a fraction 0..1 of its range.
render::Rgb colorAt(ColorMapName name, double fraction);
/// The colour map as a piecewise-linear function over the amplitude range (clamped outside).
render::ColorFunction colorFunction(const ColorMap& map);
/// A 256-entry lookup table over the range, opaque, clamping outside it (VTK's behaviour).
/// The caller owns the returned reference (Delete, or hand it to a vtkSmartPointer with Take).
vtkLookupTable* newLookupTable(const ColorMap& map);

}  // namespace seisview::scene
