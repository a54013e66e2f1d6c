// A well store's wells as the scene draws them (Wells.h).
#include <algorithm>
#include <cmath>

#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/Wells.h"

namespace seisview::scene {
namespace {

Rgb8 bytes(const render::Rgb& c) {
    auto byte = [](double v) {
        return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    };
    return {byte(c.r), byte(c.g), byte(c.b)};
}

}  // namespace

std::map<std::string, Rgb8> wellColours(const workarea::Manifest& workArea,
                                        const std::vector<wells::FormationRecord>& formations) {
    std::map<std::string, Rgb8> colours;
    for (const auto& f : formations) {
        if (const auto c = colorFromHex(f.colour)) {
            colours[f.name] = bytes(*c);
        }
    }
    const auto shown = formationColors(workArea.formations);
    for (std::size_t i = 0; i < workArea.formations.size(); ++i) {
        colours[workArea.formations[i].name] = bytes(shown[i]);
    }
    return colours;
}

std::optional<WellDisplay> wellDisplayOf(const wells::WellRecord& well,
                                         const std::map<std::string, Rgb8>& colours) {
    const wells::WellHeader& header = well.header;
    if (!header.elevation) {
        return std::nullopt;
    }
    const double collar = *header.elevation;
    WellDisplay display;
    display.name = header.name;
    display.x = header.x;
    display.y = header.y;
    display.collarZ = collar;
    for (std::size_t i = 0; i < well.tops.size(); ++i) {
        const wells::TopRecord& top = well.tops[i];
        std::optional<double> base = top.base;
        // The deepest top without a base reaches down to the bottom of the hole, when known.
        if (!base && i + 1 == well.tops.size() && header.totalDepth) {
            base = header.totalDepth;
        }
        if (!base || !(*base > top.top)) {
            continue;
        }
        WellDisplay::Interval interval;
        interval.topZ = collar - top.top;
        interval.baseZ = collar - *base;
        const auto found = colours.find(top.formation);
        if (found != colours.end()) {
            interval.colour = found->second;
        }
        interval.formation = top.formation;
        display.intervals.push_back(std::move(interval));
    }
    return display;
}

}  // namespace seisview::scene
