#include "ScanReport.h"

#include <filesystem>

namespace seisview::tools {

nlohmann::ordered_json lineAxisJson(const std::optional<segy::LineAxis>& axis) {
    if (!axis) {
        return nullptr;
    }
    return {
        {"first", axis->first}, {"last", axis->last}, {"step", axis->step}, {"count", axis->count}};
}

nlohmann::ordered_json scanReport(const segy::SegyFile& file, const segy::Geometry& geometry,
                                  const segy::KeyBytes& keys) {
    using nlohmann::ordered_json;
    ordered_json report;
    std::error_code ignored;
    const auto absolute = std::filesystem::absolute(file.path(), ignored).lexically_normal();
    report["path"] = absolute.empty() ? file.path() : absolute.string();
    report["size_bytes"] = file.fileSize();
    report["traces"] = file.traceCount();
    report["format"] = static_cast<int>(file.format());
    report["format_name"] = segy::sampleFormatName(file.format());
    report["endian"] = segy::endianName(file.endian());
    report["endian_source"] = segy::endianSourceName(file.endianSource());
    report["revision"] =
        std::to_string(file.revisionMajor()) + "." + std::to_string(file.revisionMinor());
    report["text_encoding"] = segy::textEncodingName(file.textEncoding());
    report["extended_text_headers"] = file.extendedTextHeaders().size();
    report["extra_trace_headers"] = file.extraTraceHeaders();
    report["first_trace_offset"] = file.firstTraceOffset();
    report["trace_bytes"] = file.traceStride();
    report["key_bytes"] = {{"inline", keys.inlineByte},
                           {"crossline", keys.crosslineByte},
                           {"offset", keys.offsetByte}};
    report["sorting"] = segy::sortingName(geometry.sorting);
    report["inline"] = lineAxisJson(geometry.inlines);
    report["crossline"] = lineAxisJson(geometry.crosslines);
    const segy::Sampling& sampling = file.sampling();
    report["samples"] = {{"count", sampling.count},
                         {"interval_us", sampling.intervalUs},
                         {"first_ms", sampling.firstMs},
                         {"interval_source", segy::intervalSourceName(sampling.intervalSource)}};
    report["missing_traces"] = geometry.missing.size();
    ordered_json missing = ordered_json::array();
    for (std::size_t i = 0; i < std::min(geometry.missing.size(), kReportListLimit); ++i) {
        missing.push_back({geometry.missing[i].inlineNumber, geometry.missing[i].crosslineNumber});
    }
    report["missing"] = missing;
    report["duplicate_traces"] = geometry.duplicates.size();
    ordered_json duplicates = ordered_json::array();
    for (std::size_t i = 0; i < std::min(geometry.duplicates.size(), kReportListLimit); ++i) {
        const segy::DuplicateTrace& d = geometry.duplicates[i];
        duplicates.push_back({{"trace", d.trace},
                              {"first_trace", d.firstTrace},
                              {"inline", d.inlineNumber},
                              {"crossline", d.crosslineNumber},
                              {"offset", d.offset}});
    }
    report["duplicates"] = duplicates;
    report["offsets"] = geometry.offsets;
    report["prestack"] = geometry.prestack();
    report["offset_values"] = geometry.offsetValues;
    report["unstructured_reason"] =
        geometry.structured() ? ordered_json(nullptr) : ordered_json(geometry.unstructuredReason);
    report["warnings"] = file.warnings();
    return report;
}

}  // namespace seisview::tools
