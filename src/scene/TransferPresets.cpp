#include "seisview/scene/TransferPresets.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace seisview::scene {

namespace {

TransferPreset preset(std::string name, ColorMapName map,
                      std::vector<std::pair<double, double>> opacity) {
    TransferPreset p;
    p.name = std::move(name);
    p.colorMap = colorStops(map);
    p.opacity = std::move(opacity);
    return p;
}

template <typename Fail>
ColorStops colorStopsFromJson(const nlohmann::json& array, const Fail& fail) {
    if (!array.is_array()) {
        throw fail("color_stops", "must be an array of [fraction, r, g, b]");
    }
    ColorStops stops;
    for (std::size_t i = 0; i < array.size(); ++i) {
        const nlohmann::json& stop = array[i];
        if (!stop.is_array() || stop.size() != 4 ||
            !std::all_of(stop.begin(), stop.end(), [](const auto& v) { return v.is_number(); })) {
            throw fail("color_stops[" + std::to_string(i) + "]",
                       "must be four numbers [fraction, r, g, b]");
        }
        stops.push_back({stop[0].get<double>(),
                         {stop[1].get<double>(), stop[2].get<double>(), stop[3].get<double>()}});
    }
    if (const std::string problem = colorStopsProblem(stops); !problem.empty()) {
        throw fail("color_stops", "is not a colour map: " + problem);
    }
    return stops;
}

}  // namespace

const std::vector<TransferPreset>& builtInPresets() {
    static const std::vector<TransferPreset> presets = {
        preset("seismic-strong", ColorMapName::Seismic,
               {{-1.0, 0.8}, {-0.45, 0.0}, {0.45, 0.0}, {1.0, 0.8}}),
        preset("seismic-soft", ColorMapName::Seismic,
               {{-1.0, 0.15}, {-0.1, 0.02}, {0.0, 0.0}, {0.1, 0.02}, {1.0, 0.15}}),
        preset("grey-strong", ColorMapName::Grey,
               {{-1.0, 0.8}, {-0.45, 0.0}, {0.45, 0.0}, {1.0, 0.8}}),
        preset("opaque", ColorMapName::Seismic, {{-1.0, 1.0}, {1.0, 1.0}}),
        preset("transparent", ColorMapName::Seismic, {{-1.0, 0.0}, {1.0, 0.0}}),
    };
    return presets;
}

std::optional<TransferPreset> builtInPreset(const std::string& name) {
    for (const TransferPreset& p : builtInPresets()) {
        if (p.name == name) {
            return p;
        }
    }
    return std::nullopt;
}

std::string toJson(const TransferPreset& preset) {
    nlohmann::ordered_json j;
    j["name"] = preset.name;
    const auto named = namedColorMap(preset.colorMap);
    j["color_map"] = named ? colorMapName(*named) : "custom";
    nlohmann::ordered_json stops = nlohmann::ordered_json::array();
    for (const ColorStop& stop : preset.colorMap) {
        stops.push_back({stop.fraction, stop.color.r, stop.color.g, stop.color.b});
    }
    j["color_stops"] = stops;
    j["clip_percentile"] = preset.clipPercentile;
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (const auto& [x, a] : preset.opacity) {
        points.push_back({x, a});
    }
    j["opacity"] = points;
    j["unit_distance_voxels"] = preset.unitDistanceVoxels;
    return j.dump(2) + "\n";
}

TransferPreset transferPresetFromJson(const std::string& text, const std::string& origin) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // out_of_range too: a number like 1e400
        throw std::runtime_error(origin + ": not JSON: " + e.what());
    }
    if (!j.is_object()) {
        throw std::runtime_error(origin + ": a transfer preset is a JSON object");
    }
    const auto fail = [&](const std::string& key, const std::string& why) {
        return std::runtime_error(origin + ": \"" + key + "\" " + why);
    };
    TransferPreset p;
    if (j.contains("name")) {
        if (!j["name"].is_string()) {
            throw fail("name", "must be a string");
        }
        p.name = j["name"].get<std::string>();
    }
    if (j.contains("color_stops")) {
        p.colorMap = colorStopsFromJson(j["color_stops"], fail);
    } else if (j.contains("color_map")) {
        const auto map = j["color_map"].is_string()
                             ? colorMapFromName(j["color_map"].get<std::string>())
                             : std::nullopt;
        if (!map) {
            throw fail("color_map", "must be \"seismic\", \"grey\" or \"viridis\"");
        }
        p.colorMap = colorStops(*map);
    }
    if (j.contains("clip_percentile")) {
        // The editor's range: a percentile of |amplitude| from the median up.
        if (!j["clip_percentile"].is_number() || !(j["clip_percentile"].get<double>() >= 50.0) ||
            !(j["clip_percentile"].get<double>() <= 100.0)) {
            throw fail("clip_percentile", "must be a number in [50, 100]");
        }
        p.clipPercentile = j["clip_percentile"].get<double>();
    }
    if (!j.contains("opacity") || !j["opacity"].is_array() || j["opacity"].empty()) {
        throw fail("opacity", "must be a non-empty array of [fraction, opacity] pairs");
    }
    for (std::size_t i = 0; i < j["opacity"].size(); ++i) {
        const nlohmann::json& point = j["opacity"][i];
        const std::string where = "opacity[" + std::to_string(i) + "]";
        if (!point.is_array() || point.size() != 2 || !point[0].is_number() ||
            !point[1].is_number()) {
            throw fail(where, "must be a pair of numbers [fraction, opacity]");
        }
        const double x = point[0].get<double>();
        const double a = point[1].get<double>();
        if (!std::isfinite(x) || !(a >= 0.0 && a <= 1.0)) {
            throw fail(where, "needs a finite fraction and an opacity in [0, 1]");
        }
        p.opacity.emplace_back(x, a);
    }
    if (j.contains("unit_distance_voxels")) {
        if (!j["unit_distance_voxels"].is_number() ||
            !(j["unit_distance_voxels"].get<double>() > 0.0)) {
            throw fail("unit_distance_voxels", "must be a positive number");
        }
        p.unitDistanceVoxels = j["unit_distance_voxels"].get<double>();
    }
    return p;
}

TransferPreset loadTransferPreset(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw std::runtime_error(path + ": cannot open the transfer preset");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        throw std::runtime_error(path + ": cannot read the transfer preset");
    }
    return transferPresetFromJson(text.str(), path);
}

void saveTransferPreset(const TransferPreset& preset, const std::string& path) {
    const std::string temporary = path + ".partial-" + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << toJson(preset);
        out.flush();
        if (!out) {
            out.close();
            std::remove(temporary.c_str());
            throw std::runtime_error(path + ": cannot write the transfer preset");
        }
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        std::remove(temporary.c_str());
        throw std::runtime_error(path + ": cannot rename the transfer preset into place");
    }
}

render::TransferFunction makeTransferFunction(const TransferPreset& preset,
                                              const AmplitudeRange& range, double smallestSpacing) {
    render::TransferFunction t;
    t.color = colorFunction({preset.colorMap, range});
    const double middle = 0.5 * (range.low + range.high);
    const double half = 0.5 * (range.high - range.low);
    for (const auto& [x, a] : preset.opacity) {
        t.opacity.addPoint(middle + x * half, a);
    }
    t.unitDistance = preset.unitDistanceVoxels * smallestSpacing;
    return t;
}

}  // namespace seisview::scene
