#include "seisview/scene/ColorMaps.h"

#include <vtkLookupTable.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace seisview::scene {

namespace {

// Matplotlib's viridis (CC0) at fractions 0, 0.1, ..., 1 of its 256 entries; linear in between
// stays within 1/255 of the full table over most of the range.
constexpr std::array<render::Rgb, 11> kViridis = {{{0.267004, 0.004874, 0.329415},
                                                   {0.282623, 0.140926, 0.457517},
                                                   {0.253935, 0.265254, 0.529983},
                                                   {0.206756, 0.371758, 0.553117},
                                                   {0.163625, 0.471133, 0.558148},
                                                   {0.127568, 0.566949, 0.550556},
                                                   {0.134692, 0.658636, 0.517649},
                                                   {0.266941, 0.748751, 0.440573},
                                                   {0.477504, 0.821444, 0.318195},
                                                   {0.741388, 0.873449, 0.149561},
                                                   {0.993248, 0.906157, 0.143936}}};

// Seismic: red at the negative clip, white at zero, blue at the positive clip.
constexpr std::array<render::Rgb, 3> kSeismic = {
    {{1.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, {0.0, 0.0, 1.0}}};
constexpr std::array<render::Rgb, 2> kGrey = {{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}}};

template <std::size_t N>
render::Rgb interpolate(const std::array<render::Rgb, N>& points, double fraction) {
    const double f = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(N - 1);
    const auto i = std::min(static_cast<std::size_t>(f), N - 2);
    const double w = f - static_cast<double>(i);
    const render::Rgb& a = points[i];
    const render::Rgb& b = points[i + 1];
    return {a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
}

template <std::size_t N>
void addPoints(render::ColorFunction& function, const std::array<render::Rgb, N>& points,
               const AmplitudeRange& range) {
    for (std::size_t i = 0; i < N; ++i) {
        const double x = range.low + (range.high - range.low) * static_cast<double>(i) /
                                         static_cast<double>(N - 1);
        function.addPoint(x, points[i].r, points[i].g, points[i].b);
    }
}

}  // namespace

const char* colorMapName(ColorMapName name) {
    switch (name) {
        case ColorMapName::Seismic:
            return "seismic";
        case ColorMapName::Grey:
            return "grey";
        case ColorMapName::Viridis:
            return "viridis";
    }
    return "?";
}

std::optional<ColorMapName> colorMapFromName(const std::string& name) {
    if (name == "seismic") {
        return ColorMapName::Seismic;
    }
    if (name == "grey" || name == "gray") {
        return ColorMapName::Grey;
    }
    if (name == "viridis") {
        return ColorMapName::Viridis;
    }
    return std::nullopt;
}

std::vector<ColorMapName> allColorMaps() {
    return {ColorMapName::Seismic, ColorMapName::Grey, ColorMapName::Viridis};
}

AmplitudeRange defaultAmplitudeRange(const workarea::Statistics& statistics, double percent) {
    double clip = -1.0;
    const double upper = std::max(percent, 100.0 - percent);
    for (const auto& [p, value] : statistics.percentiles) {
        if (std::fabs(p - upper) < 1e-9) {
            clip = std::max(clip, std::fabs(value));
        }
        if (std::fabs(p - (100.0 - upper)) < 1e-9) {
            clip = std::max(clip, std::fabs(value));
        }
    }
    if (clip < 0.0) {  // not recorded: the largest magnitude
        clip = std::max(std::fabs(statistics.min), std::fabs(statistics.max));
    }
    if (!(clip > 0.0) || !std::isfinite(clip)) {
        clip = 1.0;
    }
    return {-clip, clip};
}

render::Rgb colorAt(ColorMapName name, double fraction) {
    switch (name) {
        case ColorMapName::Seismic:
            return interpolate(kSeismic, fraction);
        case ColorMapName::Grey:
            return interpolate(kGrey, fraction);
        case ColorMapName::Viridis:
            return interpolate(kViridis, fraction);
    }
    return {};
}

render::ColorFunction colorFunction(const ColorMap& map) {
    render::ColorFunction function;
    switch (map.name) {
        case ColorMapName::Seismic:
            addPoints(function, kSeismic, map.range);
            break;
        case ColorMapName::Grey:
            addPoints(function, kGrey, map.range);
            break;
        case ColorMapName::Viridis:
            addPoints(function, kViridis, map.range);
            break;
    }
    return function;
}

vtkLookupTable* newLookupTable(const ColorMap& map) {
    vtkLookupTable* table = vtkLookupTable::New();
    constexpr int kEntries = 256;
    table->SetNumberOfTableValues(kEntries);
    table->SetRange(map.range.low, map.range.high);
    table->SetScaleToLinear();
    for (int i = 0; i < kEntries; ++i) {
        // Entry i covers [low + i w, low + (i + 1) w): its colour is that of the bin's centre.
        const render::Rgb c = colorAt(map.name, (i + 0.5) / kEntries);
        table->SetTableValue(i, c.r, c.g, c.b, 1.0);
    }
    table->UseBelowRangeColorOff();
    table->UseAboveRangeColorOff();  // clamp to the end colours outside the range
    table->Build();
    return table;
}

}  // namespace seisview::scene
