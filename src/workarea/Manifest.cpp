#include "seisview/workarea/Manifest.h"

#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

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

// An integer field, checked: nlohmann's get<integer>() casts a floating-point number unchecked
// (undefined behaviour beyond the type's range) and wraps integers that do not fit.
template <typename T>
T integerValue(const ordered_json& v, const std::string& key) {
    bool fits = false;
    if (v.is_number_unsigned()) {
        fits = v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    } else if (v.is_number_integer()) {
        const std::int64_t i = v.get<std::int64_t>();
        fits = i >= 0 ? static_cast<std::uint64_t>(i) <=
                            static_cast<std::uint64_t>(std::numeric_limits<T>::max())
                      : std::numeric_limits<T>::is_signed &&
                            i >= static_cast<std::int64_t>(std::numeric_limits<T>::min());
    }
    if (!fits) {
        throw std::out_of_range("\"" + key + "\" is " + v.dump() +
                                ", not an integer in the range it takes");
    }
    return v.get<T>();
}
template <typename T>
T integer(const ordered_json& j, const char* key) {
    return integerValue<T>(j.at(key), key);
}
template <typename T>
T integerOr(const ordered_json& j, const char* key, T fallback) {
    return j.contains(key) ? integer<T>(j, key) : fallback;
}

LineAxis axisFrom(const ordered_json& j) {
    return {integer<std::int64_t>(j, "first"), integer<std::int64_t>(j, "last"),
            integer<std::int64_t>(j, "step"), integer<std::int64_t>(j, "count")};
}

std::string percentileKey(double p) {
    std::ostringstream s;
    s << p;
    return s.str();
}

constexpr std::array<const char*, 3> kGridAxes = {"x", "y", "z"};

const char* kindName(WorkAreaKind kind) {
    return kind == WorkAreaKind::Kriged ? "kriged" : "seismic";
}

ordered_json volumeJson(const Manifest& m) {
    const auto dims = m.dims();
    const std::array<std::string, 3> axes =
        m.kind == WorkAreaKind::Kriged ? std::array<std::string, 3>{"x", "y", "z"} : m.volume.axes;
    return {{"path", m.volume.path},
            {"array", m.volume.array},
            {"offset", m.volume.offset},
            {"dtype", m.volume.dtype},
            {"byte_order", m.volume.byteOrder},
            {"axes", axes},
            {"shape", {dims[0], dims[1], dims[2]}}};
}

ordered_json statisticsJson(const Statistics& s) {
    ordered_json percentiles = ordered_json::object();
    for (const auto& [p, v] : s.percentiles) {
        percentiles[percentileKey(p)] = v;
    }
    ordered_json j = {{"min", s.min},
                      {"max", s.max},
                      {"mean", s.mean},
                      {"rms", s.rms},
                      {"percentiles", percentiles},
                      {"samples", s.samples},
                      {"non_finite", s.nonFinite},
                      {"overflowed", s.overflowed}};
    if (!s.histogramPath.empty()) {  // work areas made before histograms were kept have none
        j["histogram"] = {{"path", s.histogramPath}};
    }
    return j;
}

// An extracted work area's "extracted_from": what it was taken from, kept as written.
void writeExtractionJson(const Manifest& m, ordered_json& j) {
    if (m.extractionJson.empty()) {
        return;
    }
    const auto extraction = ordered_json::parse(m.extractionJson, nullptr, false);
    if (!extraction.is_object()) {
        throw WorkAreaError(kManifestName, "the extraction description is not a JSON object");
    }
    j["extracted_from"] = extraction;
}

// The kriged work area's own keys: the grid, the arrays beside the estimate, the formations
// and what the kriging did.
void writeKrigedJson(const Manifest& m, ordered_json& j) {
    ordered_json grid;
    for (std::size_t i = 0; i < 3; ++i) {
        const GridAxis& a = m.grid[i];
        grid[kGridAxes[i]] = {{"first", a.first},
                              {"step", a.step},
                              {"count", a.count},
                              {"last", a.first + static_cast<double>(a.count - 1) * a.step},
                              {"unit", a.unit}};
    }
    j["grid"] = grid;
    ordered_json arrays = ordered_json::array();
    for (const ExtraArray& a : m.arrays) {
        arrays.push_back({{"name", a.name},
                          {"path", a.path},
                          {"offset", a.offset},
                          {"description", a.description}});
    }
    j["arrays"] = arrays;
    ordered_json formations = ordered_json::array();
    for (const Formation& f : m.formations) {
        ordered_json formation = {{"code", f.code}, {"name", f.name}};
        if (!f.colour.empty()) {
            formation["colour"] = f.colour;
        }
        formations.push_back(formation);
    }
    j["formations"] = formations;
    ordered_json kriging = ordered_json::object();
    if (!m.krigingJson.empty()) {
        try {
            kriging = ordered_json::parse(m.krigingJson);
        } catch (const std::exception& e) {
            throw WorkAreaError(kManifestName,
                                std::string("the kriging description is not JSON: ") + e.what());
        }
        if (!kriging.is_object()) {
            throw WorkAreaError(kManifestName, "the kriging description is not a JSON object");
        }
    }
    j["kriging"] = kriging;
}

void readKrigedJson(const ordered_json& j, Manifest& m, const std::string& origin) {
    const auto& grid = j.at("grid");
    for (std::size_t i = 0; i < 3; ++i) {
        const auto& a = grid.at(kGridAxes[i]);
        GridAxis& axis = m.grid[i];
        axis.name = kGridAxes[i];
        axis.first = a.at("first").get<double>();
        axis.step = a.at("step").get<double>();
        axis.count = integer<std::int64_t>(a, "count");
        axis.unit = a.value("unit", "");
        if (axis.count <= 0) {  // before count - 1 below, which would overflow at the lowest
            throw WorkAreaError(origin, std::string("the manifest's grid axis ") + kGridAxes[i] +
                                            " has " + std::to_string(axis.count) + " nodes");
        }
        if (!std::isfinite(axis.first) || !std::isfinite(axis.step) || axis.step == 0.0 ||
            !std::isfinite(axis.first + static_cast<double>(axis.count - 1) * axis.step)) {
            throw WorkAreaError(origin, std::string("the manifest's grid axis ") + kGridAxes[i] +
                                            " (first " + std::to_string(axis.first) + ", step " +
                                            std::to_string(axis.step) +
                                            ") does not place its nodes");
        }
    }
    for (const auto& a : j.at("arrays")) {
        ExtraArray array;
        array.name = a.at("name").get<std::string>();
        array.path = a.at("path").get<std::string>();
        array.offset = integer<std::uint64_t>(a, "offset");
        array.description = a.value("description", "");
        if (array.name.empty() || array.path.empty()) {
            throw WorkAreaError(origin, "an array of the manifest has no name or no path");
        }
        m.arrays.push_back(array);
    }
    for (const auto& f : j.value("formations", ordered_json::array())) {
        m.formations.push_back({integer<int>(f, "code"), f.at("name").get<std::string>(),
                                f.value("colour", std::string())});
    }
    const auto& kriging = j.at("kriging");
    if (!kriging.is_object()) {
        throw WorkAreaError(origin, "the manifest's kriging description is not a JSON object");
    }
    m.krigingJson = kriging.dump();
}

void readSeismicJson(const ordered_json& j, Manifest& m) {
    m.inlines = axisFrom(j.at("inline"));
    m.crosslines = axisFrom(j.at("crossline"));
    const auto& s = j.at("samples");
    m.samples.count = integer<std::int64_t>(s, "count");
    m.samples.intervalUs = s.at("interval_us").get<double>();
    m.samples.firstMs = s.at("first_ms").get<double>();
    m.samples.unit = s.value("unit", "ms");
    if (!j.at("coordinates").is_null()) {
        const auto& c = j.at("coordinates");
        Coordinates coordinates;
        const auto& corners = c.at("corners");
        for (std::size_t i = 0; i < 4; ++i) {
            coordinates.corners[i] = {integer<std::int64_t>(corners.at(i), "inline"),
                                      integer<std::int64_t>(corners.at(i), "crossline"),
                                      corners.at(i).at("x").get<double>(),
                                      corners.at(i).at("y").get<double>()};
        }
        coordinates.rotationDeg = c.at("rotation_deg").get<double>();
        coordinates.inlineSpacing = c.at("inline_spacing").get<double>();
        coordinates.crosslineSpacing = c.at("crossline_spacing").get<double>();
        coordinates.fitResidual = c.value("fit_residual", 0.0);
        coordinates.unit = c.value("unit", "");
        m.coordinates = coordinates;
    }
    m.missingTraces = integer<std::uint64_t>(j, "missing_traces");
    m.duplicateTraces = integerOr<std::uint64_t>(j, "duplicate_traces", 0);
    m.traceMaskPath = j.at("trace_mask").at("path").get<std::string>();
}

// Three (or nine) finite numbers.
template <std::size_t N>
std::array<double, N> numbersFrom(const ordered_json& j, const char* key,
                                  const std::string& origin) {
    const auto values = j.at(key).get<std::vector<double>>();
    std::array<double, N> out{};
    if (values.size() != N) {
        throw WorkAreaError(origin, std::string("the manifest's placement ") + key + " has " +
                                        std::to_string(values.size()) + " numbers, not " +
                                        std::to_string(N));
    }
    for (std::size_t i = 0; i < N; ++i) {
        if (!std::isfinite(values[i])) {
            throw WorkAreaError(origin,
                                std::string("the manifest's placement ") + key + " is not finite");
        }
        out[i] = values[i];
    }
    return out;
}

VolumePlacement placementFrom(const ordered_json& j, const std::string& origin) {
    VolumePlacement p;
    const std::string frame = j.at("frame").get<std::string>();
    const auto named = placementFrameNamed(frame);
    if (!named) {
        throw WorkAreaError(origin, "the manifest's placement frame \"" + frame +
                                        "\" is not one this seisview reads");
    }
    p.frame = *named;
    p.origin = numbersFrom<3>(j, "origin", origin);
    p.spacing = numbersFrom<3>(j, "spacing", origin);
    p.direction = numbersFrom<9>(j, "direction", origin);
    p.units = j.at("units").get<std::array<std::string, 3>>();
    const auto& d = p.direction;
    const double determinant = d[0] * (d[4] * d[8] - d[5] * d[7]) -
                               d[1] * (d[3] * d[8] - d[5] * d[6]) +
                               d[2] * (d[3] * d[7] - d[4] * d[6]);
    if (!(p.spacing[0] > 0.0 && p.spacing[1] > 0.0 && p.spacing[2] > 0.0) ||
        !(std::abs(determinant) > 1e-6)) {
        throw WorkAreaError(origin,
                            "the manifest's placement (spacing or direction) does not place the "
                            "volume's samples");
    }
    return p;
}

ordered_json placementObject(const VolumePlacement& p) {
    return {{"frame", placementFrameName(p.frame)},
            {"origin", p.origin},
            {"spacing", p.spacing},
            {"direction", p.direction},
            {"units", p.units}};
}

}  // namespace

std::string placementJson(const VolumePlacement& placement) {
    return placementObject(placement).dump();
}

std::string toJson(const Manifest& m) {
    ordered_json j;
    j["format_version"] = m.formatVersion;
    j["kind"] = kindName(m.kind);
    j["created"] = m.created;
    j["volume"] = volumeJson(m);
    if (m.formatVersion >= 2) {
        j["placement"] = placementObject(m.placement ? *m.placement : volumePlacement(m));
    }
    if (m.kind == WorkAreaKind::Kriged) {
        writeKrigedJson(m, j);
        j["statistics"] = statisticsJson(m.statistics);
        j["source"] = {{"path", m.source.path},
                       {"size", m.source.size},
                       {"mtime_ns", m.source.modificationTimeNs}};
        writeExtractionJson(m, j);
        return j.dump(2) + "\n";
    }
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
                            {"fit_residual", c.fitResidual},
                            {"unit", c.unit}};
    } else {
        j["coordinates"] = nullptr;
    }
    j["missing_traces"] = m.missingTraces;
    j["duplicate_traces"] = m.duplicateTraces;
    j["trace_mask"] = {{"path", m.traceMaskPath},
                       {"dtype", "uint8"},
                       {"axes", {"crossline", "inline"}},
                       {"present", 1}};
    j["statistics"] = statisticsJson(m.statistics);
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
    writeExtractionJson(m, j);
    return j.dump(2) + "\n";
}

Manifest manifestFromJson(const std::string& text, const std::string& origin) {
    try {
        const ordered_json j = ordered_json::parse(text);
        Manifest m;
        m.formatVersion = integer<int>(j, "format_version");
        if (m.formatVersion > kManifestFormatVersion) {
            throw WorkAreaError(origin, "work area format version " +
                                            std::to_string(m.formatVersion) +
                                            " was made by a newer seisview; this one reads "
                                            "versions up to " +
                                            std::to_string(kManifestFormatVersion));
        }
        if (m.formatVersion < kOldestManifestFormatVersion) {
            throw WorkAreaError(origin, "work area format version " +
                                            std::to_string(m.formatVersion) +
                                            " is not one seisview has written");
        }
        // Work areas written before kriging have no kind: they are seismic.
        const std::string kind = j.value("kind", "seismic");
        if (kind == "kriged") {
            m.kind = WorkAreaKind::Kriged;
        } else if (kind != "seismic") {
            throw WorkAreaError(origin,
                                "work area kind \"" + kind + "\" is not one this seisview reads");
        }
        m.created = j.value("created", "");
        const auto& v = j.at("volume");
        m.volume.path = v.at("path").get<std::string>();
        m.volume.array = v.at("array").get<std::string>();
        m.volume.offset = integer<std::uint64_t>(v, "offset");
        m.volume.dtype = v.at("dtype").get<std::string>();
        m.volume.byteOrder = v.value("byte_order", "little");
        m.volume.axes = v.at("axes").get<std::array<std::string, 3>>();
        if (m.kind == WorkAreaKind::Kriged) {
            readKrigedJson(j, m, origin);
        } else {
            readSeismicJson(j, m);
        }
        const auto& st = j.at("statistics");
        m.statistics.min = st.at("min").get<double>();
        m.statistics.max = st.at("max").get<double>();
        m.statistics.mean = st.at("mean").get<double>();
        m.statistics.rms = st.at("rms").get<double>();
        for (const auto& [key, value] : st.at("percentiles").items()) {
            m.statistics.percentiles.emplace_back(std::stod(key), value.get<double>());
        }
        m.statistics.samples = integerOr<std::uint64_t>(st, "samples", 0);
        m.statistics.nonFinite = integerOr<std::uint64_t>(st, "non_finite", 0);
        m.statistics.overflowed = integerOr<std::uint64_t>(st, "overflowed", 0);
        if (st.contains("histogram")) {
            m.statistics.histogramPath = st.at("histogram").at("path").get<std::string>();
        }
        const auto& src = j.at("source");
        m.source.path = src.at("path").get<std::string>();
        m.source.size = integer<std::uint64_t>(src, "size");
        m.source.modificationTimeNs = integer<std::int64_t>(src, "mtime_ns");
        if (m.kind == WorkAreaKind::Seismic) {  // a kriged work area's samples are not SEG-Y
            m.source.endian = src.value("endian", "big");
        }
        m.source.format = integerOr<int>(src, "format", 1);
        if (src.contains("scan_options")) {
            const auto& o = src.at("scan_options");
            m.source.inlineByte = integerOr<int>(o, "iline_byte", 189);
            m.source.crosslineByte = integerOr<int>(o, "xline_byte", 193);
            m.source.offsetByte = integerOr<int>(o, "offset_byte", 37);
            m.source.endianOption = o.value("endian", "auto");
            m.source.formatOption = o.value("format", "auto");
        }
        if (j.contains("extracted_from")) {
            if (!j["extracted_from"].is_object()) {
                throw WorkAreaError(origin, "the manifest's extracted_from is not a JSON object");
            }
            m.extractionJson = j["extracted_from"].dump();
        }
        if (m.formatVersion >= 2) {  // version 1's header placement follows from its axes
            m.placement = placementFrom(j.at("placement"), origin);
        }
        const auto dims = m.dims();
        std::uint64_t plane = 0;
        std::uint64_t samples = 0;
        if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 ||
            __builtin_mul_overflow(static_cast<std::uint64_t>(dims[1]),
                                   static_cast<std::uint64_t>(dims[2]), &plane) ||
            __builtin_mul_overflow(plane, static_cast<std::uint64_t>(dims[0]), &samples) ||
            samples > (std::uint64_t{1} << 60)) {
            throw WorkAreaError(origin, std::string("the manifest's ") +
                                            (m.kind == WorkAreaKind::Kriged ? "grid" : "axes") +
                                            " (" + std::to_string(dims[0]) + " x " +
                                            std::to_string(dims[1]) + " x " +
                                            std::to_string(dims[2]) + ") do not describe a volume");
        }
        std::array<std::int64_t, 3> shape = dims;
        if (v.contains("shape")) {
            const ordered_json& given = v.at("shape");
            if (!given.is_array() || given.size() != 3) {
                throw WorkAreaError(origin, "the manifest's volume shape is not three counts");
            }
            for (std::size_t i = 0; i < 3; ++i) {
                shape[i] = integerValue<std::int64_t>(given[i], "shape");
            }
        }
        if (shape != dims) {
            throw WorkAreaError(
                origin, "the manifest's volume shape (" + std::to_string(shape[0]) + " x " +
                            std::to_string(shape[1]) + " x " + std::to_string(shape[2]) +
                            ") is not its " + (m.kind == WorkAreaKind::Kriged ? "grid" : "axes") +
                            "' " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                            " x " + std::to_string(dims[2]));
        }
        return m;
    } catch (const WorkAreaError&) {
        throw;
    } catch (const std::exception& e) {  // json errors, and numbers that do not parse
        throw WorkAreaError(origin, std::string("malformed manifest: ") + e.what());
    }
}

std::string utcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    ::gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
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
