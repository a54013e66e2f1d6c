#include "seisview/scene/ColorMaps.h"

#include <vtkLookupTable.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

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
ColorStops evenlySpaced(const std::array<render::Rgb, N>& colors) {
    ColorStops stops;
    for (std::size_t i = 0; i < N; ++i) {
        stops.push_back({static_cast<double>(i) / static_cast<double>(N - 1), colors[i]});
    }
    return stops;
}

bool inUnitRange(double value) {
    return value >= 0.0 && value <= 1.0;  // false for NaN
}

}  // namespace

render::Rgb categoricalColor(std::size_t i) {
    // Matplotlib's tab20, dark shades first, so that neighbouring codes differ strongly.
    static constexpr std::array<render::Rgb, 20> kTab20 = {{
        {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
        {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
        {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}, {0.682, 0.780, 0.910}, {1.000, 0.733, 0.471},
        {0.596, 0.875, 0.541}, {1.000, 0.596, 0.588}, {0.773, 0.690, 0.835}, {0.769, 0.612, 0.580},
        {0.969, 0.714, 0.824}, {0.780, 0.780, 0.780}, {0.859, 0.859, 0.553}, {0.620, 0.855, 0.898},
    }};
    return kTab20[i % kTab20.size()];
}

std::optional<render::Rgb> colorFromHex(const std::string& text) {
    if (text.size() != 7 || text[0] != '#') {
        return std::nullopt;
    }
    double channel[3];
    for (int c = 0; c < 3; ++c) {
        int value = 0;
        for (int d = 0; d < 2; ++d) {
            const char ch = text[static_cast<std::size_t>(1 + 2 * c + d)];
            const int digit = ch >= '0' && ch <= '9'   ? ch - '0'
                              : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                              : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10
                                                       : -1;
            if (digit < 0) {
                return std::nullopt;
            }
            value = value * 16 + digit;
        }
        channel[c] = value / 255.0;
    }
    return render::Rgb{channel[0], channel[1], channel[2]};
}

std::vector<render::Rgb> formationColors(const std::vector<workarea::Formation>& formations) {
    std::vector<render::Rgb> colours;
    for (std::size_t i = 0; i < formations.size(); ++i) {
        colours.push_back(colorFromHex(formations[i].colour).value_or(categoricalColor(i)));
    }
    return colours;
}

ColorMap categoricalColorMap(const std::vector<int>& codes,
                             const std::vector<render::Rgb>& colours) {
    constexpr render::Rgb kGap{0.35, 0.35, 0.35};
    if (codes.empty()) {
        return {ColorStops{{0.0, kGap}, {1.0, kGap}}, {0.0, 1.0}};
    }
    const auto [lowest, highest] = std::minmax_element(codes.begin(), codes.end());
    const int first = *lowest;
    const int last = *highest;
    const double n = static_cast<double>(last - first + 1);
    const double edge = 0.01 / n;  // strictly increasing stops, each colour flat inside its code
    ColorStops stops;
    for (int code = first; code <= last; ++code) {
        const auto found = std::find(codes.begin(), codes.end(), code);
        const render::Rgb color =
            found == codes.end()
                ? kGap
                : (static_cast<std::size_t>(found - codes.begin()) < colours.size()
                       ? colours[static_cast<std::size_t>(found - codes.begin())]
                       : categoricalColor(static_cast<std::size_t>(found - codes.begin())));
        const double from = static_cast<double>(code - first) / n;
        const double to = static_cast<double>(code - first + 1) / n;
        stops.push_back({code == first ? 0.0 : from + edge, color});
        stops.push_back({code == last ? 1.0 : to - edge, color});
    }
    return {std::move(stops), {first - 0.5, last + 0.5}};
}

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

AmplitudeRange defaultAmplitudeRange(const workarea::AmplitudeHistogram& histogram,
                                     double percent) {
    double clip = histogram.absolutePercentile(percent);
    if (!(clip > 0.0)) {  // mostly zeros (dead traces): the few that are not still show
        clip = histogram.absolutePercentile(100.0);
    }
    if (!(clip > 0.0) || !std::isfinite(clip)) {
        clip = 1.0;
    }
    return {-clip, clip};
}

bool operator==(const ColorStop& a, const ColorStop& b) {
    return a.fraction == b.fraction && a.color.r == b.color.r && a.color.g == b.color.g &&
           a.color.b == b.color.b;
}

bool operator!=(const ColorStop& a, const ColorStop& b) {
    return !(a == b);
}

ColorStops colorStops(ColorMapName name) {
    switch (name) {
        case ColorMapName::Seismic:
            return evenlySpaced(kSeismic);
        case ColorMapName::Grey:
            return evenlySpaced(kGrey);
        case ColorMapName::Viridis:
            return evenlySpaced(kViridis);
    }
    return evenlySpaced(kSeismic);
}

std::optional<ColorMapName> namedColorMap(const ColorStops& stops) {
    for (const ColorMapName name : allColorMaps()) {
        if (colorStops(name) == stops) {
            return name;
        }
    }
    return std::nullopt;
}

std::string colorStopsProblem(const ColorStops& stops) {
    if (stops.size() < 2) {
        return "a colour map needs at least two stops";
    }
    for (std::size_t i = 0; i < stops.size(); ++i) {
        const ColorStop& stop = stops[i];
        const std::string where = "stop " + std::to_string(i) + ": ";
        if (!inUnitRange(stop.fraction)) {
            return where + "fraction outside [0, 1]";
        }
        if (!inUnitRange(stop.color.r) || !inUnitRange(stop.color.g) ||
            !inUnitRange(stop.color.b)) {
            return where + "colour components outside [0, 1]";
        }
        if (i > 0 && !(stop.fraction > stops[i - 1].fraction)) {
            return where + "fraction not above the previous stop's";
        }
    }
    if (stops.front().fraction != 0.0 || stops.back().fraction != 1.0) {
        return "the first stop must be at fraction 0 and the last at 1";
    }
    return {};
}

ColorMap::ColorMap(ColorMapName name, AmplitudeRange amplitudes)
    : stops(colorStops(name)), range(amplitudes) {}

ColorMap::ColorMap(ColorStops initialStops, AmplitudeRange amplitudes)
    : stops(std::move(initialStops)), range(amplitudes) {}

render::Rgb colorAt(const ColorStops& stops, double fraction) {
    if (stops.empty()) {
        return {};
    }
    const double f = std::clamp(fraction, stops.front().fraction, stops.back().fraction);
    // The first stop at or beyond f; interpolate from the one before it.
    const auto upper =
        std::lower_bound(stops.begin(), stops.end(), f,
                         [](const ColorStop& stop, double value) { return stop.fraction < value; });
    if (upper == stops.begin()) {
        return upper->color;
    }
    const ColorStop& a = *(upper - 1);
    const ColorStop& b = *upper;
    if (!(b.fraction > a.fraction)) {
        return b.color;  // not a valid map; no division by zero
    }
    const double w = (f - a.fraction) / (b.fraction - a.fraction);
    return {a.color.r + (b.color.r - a.color.r) * w, a.color.g + (b.color.g - a.color.g) * w,
            a.color.b + (b.color.b - a.color.b) * w};
}

render::Rgb colorAt(ColorMapName name, double fraction) {
    return colorAt(colorStops(name), fraction);
}

render::ColorFunction colorFunction(const ColorMap& map) {
    render::ColorFunction function;
    for (const ColorStop& stop : map.stops) {
        const double x = map.range.low + (map.range.high - map.range.low) * stop.fraction;
        function.addPoint(x, stop.color.r, stop.color.g, stop.color.b);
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
        const render::Rgb c = colorAt(map.stops, (i + 0.5) / kEntries);
        table->SetTableValue(i, c.r, c.g, c.b, 1.0);
    }
    table->UseBelowRangeColorOff();
    table->UseAboveRangeColorOff();  // clamp to the end colours outside the range
    table->Build();
    return table;
}

}  // namespace seisview::scene
