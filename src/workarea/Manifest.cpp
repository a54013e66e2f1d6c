#include "seisview/workarea/Manifest.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

using nlohmann::ordered_json;

ordered_json axisJson(const LineAxis& a) {
    return {{"first", a.first},
            {"last", a.last},
            {"step", a.step},
            {"count", a.count},
            {"unit", "line"}};
}

LineAxis axisFrom(const ordered_json& j) {
    return {j.at("first").get<std::int64_t>(), j.at("last").get<std::int64_t>(),
            j.at("step").get<std::int64_t>(), j.at("count").get<std::int64_t>()};
}

std::string percentileKey(double p) {
    std::ostringstream s;
    s << p;
    return s.str();
}

}  // namespace

std::string toJson(const Manifest& m) {
    ordered_json j;
    j["format_version"] = m.formatVersion;
    j["created"] = m.created;
    j["volume"] = {{"path", m.volume.path},
                   {"array", m.volume.array},
                   {"offset", m.volume.offset},
                   {"dtype", m.volume.dtype},
                   {"byte_order", m.volume.byteOrder},
                   {"axes", m.volume.axes},
                   {"shape", {m.samples.count, m.crosslines.count, m.inlines.count}}};
    j["inline"] = axisJson(m.inlines);
    j["crossline"] = axisJson(m.crosslines);
    j["samples"] = {{"count", m.samples.count},
                    {"interval_us", m.samples.intervalUs},
                    {"first_ms", m.samples.firstMs},
                    {"unit", m.samples.unit}};
    if (m.coordinates) {
        const Coordinates& c = *m.coordinates;
        ordered_json corners = ordered_json::array();
        for (const Corner& corner : c.corners) {
            corners.push_back({{"inline", corner.inlineNumber},
                               {"crossline", corner.crosslineNumber},
                               {"x", corner.x},
                               {"y", corner.y}});
        }
        j["coordinates"] = {{"corners", corners},
                            {"rotation_deg", c.rotationDeg},
                            {"inline_spacing", c.inlineSpacing},
                            {"crossline_spacing", c.crosslineSpacing},
                            {"fit_residual", c.fitResidual}};
    } else {
        j["coordinates"] = nullptr;
    }
    j["missing_traces"] = m.missingTraces;
    j["duplicate_traces"] = m.duplicateTraces;
    j["trace_mask"] = {{"path", m.traceMaskPath},
                       {"dtype", "uint8"},
                       {"axes", {"crossline", "inline"}},
                       {"present", 1}};
    ordered_json percentiles;
    for (const auto& [p, v] : m.statistics.percentiles) {
        percentiles[percentileKey(p)] = v;
    }
    j["statistics"] = {{"min", m.statistics.min},
                       {"max", m.statistics.max},
                       {"mean", m.statistics.mean},
                       {"rms", m.statistics.rms},
                       {"percentiles", percentiles},
                       {"samples", m.statistics.samples},
                       {"non_finite", m.statistics.nonFinite},
                       {"overflowed", m.statistics.overflowed}};
    j["source"] = {{"path", m.source.path},
                   {"size", m.source.size},
                   {"mtime_ns", m.source.modificationTimeNs},
                   {"endian", m.source.endian},
                   {"format", m.source.format},
                   {"scan_options",
                    {{"iline_byte", m.source.inlineByte},
                     {"xline_byte", m.source.crosslineByte},
                     {"offset_byte", m.source.offsetByte},
                     {"endian", m.source.endianOption},
                     {"format", m.source.formatOption}}}};
    return j.dump(2) + "\n";
}

Manifest manifestFromJson(const std::string& text, const std::string& origin) {
    try {
        const ordered_json j = ordered_json::parse(text);
        Manifest m;
        m.formatVersion = j.at("format_version").get<int>();
        if (m.formatVersion != kManifestFormatVersion) {
            throw WorkAreaError(origin, "work area format version " +
                                            std::to_string(m.formatVersion) +
                                            " is not the one this seisview reads (" +
                                            std::to_string(kManifestFormatVersion) + ")");
        }
        m.created = j.value("created", "");
        const auto& v = j.at("volume");
        m.volume.path = v.at("path").get<std::string>();
        m.volume.array = v.at("array").get<std::string>();
        m.volume.offset = v.at("offset").get<std::uint64_t>();
        m.volume.dtype = v.at("dtype").get<std::string>();
        m.volume.byteOrder = v.value("byte_order", "little");
        m.volume.axes = v.at("axes").get<std::array<std::string, 3>>();
        m.inlines = axisFrom(j.at("inline"));
        m.crosslines = axisFrom(j.at("crossline"));
        const auto& s = j.at("samples");
        m.samples.count = s.at("count").get<std::int64_t>();
        m.samples.intervalUs = s.at("interval_us").get<double>();
        m.samples.firstMs = s.at("first_ms").get<double>();
        m.samples.unit = s.value("unit", "ms");
        if (!j.at("coordinates").is_null()) {
            const auto& c = j.at("coordinates");
            Coordinates coordinates;
            const auto& corners = c.at("corners");
            for (std::size_t i = 0; i < 4; ++i) {
                coordinates.corners[i] = {corners.at(i).at("inline").get<std::int64_t>(),
                                          corners.at(i).at("crossline").get<std::int64_t>(),
                                          corners.at(i).at("x").get<double>(),
                                          corners.at(i).at("y").get<double>()};
            }
            coordinates.rotationDeg = c.at("rotation_deg").get<double>();
            coordinates.inlineSpacing = c.at("inline_spacing").get<double>();
            coordinates.crosslineSpacing = c.at("crossline_spacing").get<double>();
            coordinates.fitResidual = c.value("fit_residual", 0.0);
            m.coordinates = coordinates;
        }
        m.missingTraces = j.at("missing_traces").get<std::uint64_t>();
        m.duplicateTraces = j.value("duplicate_traces", std::uint64_t{0});
        m.traceMaskPath = j.at("trace_mask").at("path").get<std::string>();
        const auto& st = j.at("statistics");
        m.statistics.min = st.at("min").get<double>();
        m.statistics.max = st.at("max").get<double>();
        m.statistics.mean = st.at("mean").get<double>();
        m.statistics.rms = st.at("rms").get<double>();
        for (const auto& [key, value] : st.at("percentiles").items()) {
            m.statistics.percentiles.emplace_back(std::stod(key), value.get<double>());
        }
        m.statistics.samples = st.value("samples", std::uint64_t{0});
        m.statistics.nonFinite = st.value("non_finite", std::uint64_t{0});
        m.statistics.overflowed = st.value("overflowed", std::uint64_t{0});
        const auto& src = j.at("source");
        m.source.path = src.at("path").get<std::string>();
        m.source.size = src.at("size").get<std::uint64_t>();
        m.source.modificationTimeNs = src.at("mtime_ns").get<std::int64_t>();
        m.source.endian = src.value("endian", "big");
        m.source.format = src.value("format", 1);
        if (src.contains("scan_options")) {
            const auto& o = src.at("scan_options");
            m.source.inlineByte = o.value("iline_byte", 189);
            m.source.crosslineByte = o.value("xline_byte", 193);
            m.source.offsetByte = o.value("offset_byte", 37);
            m.source.endianOption = o.value("endian", "auto");
            m.source.formatOption = o.value("format", "auto");
        }
        std::uint64_t traces = 0;
        std::uint64_t samples = 0;
        if (m.samples.count <= 0 || m.crosslines.count <= 0 || m.inlines.count <= 0 ||
            __builtin_mul_overflow(static_cast<std::uint64_t>(m.crosslines.count),
                                   static_cast<std::uint64_t>(m.inlines.count), &traces) ||
            __builtin_mul_overflow(traces, static_cast<std::uint64_t>(m.samples.count), &samples) ||
            samples > (std::uint64_t{1} << 60)) {
            throw WorkAreaError(origin, "the manifest's axes (" + std::to_string(m.samples.count) +
                                            " x " + std::to_string(m.crosslines.count) + " x " +
                                            std::to_string(m.inlines.count) +
                                            ") do not describe a volume");
        }
        return m;
    } catch (const WorkAreaError&) {
        throw;
    } catch (const std::exception& e) {  // json errors, and numbers that do not parse
        throw WorkAreaError(origin, std::string("malformed manifest: ") + e.what());
    }
}

Manifest readManifest(const std::string& folder) {
    const std::filesystem::path path = std::filesystem::path(folder) / kManifestName;
    std::ifstream in(path);
    if (!in) {
        throw WorkAreaError(folder, std::filesystem::is_directory(folder)
                                        ? "is not a work area (no workarea.json)"
                                        : "no such work area");
    }
    std::stringstream text;
    text << in.rdbuf();
    return manifestFromJson(text.str(), path.string());
}

}  // namespace seisview::workarea
