#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "Commands.h"
#include "ScanReport.h"
#include "seisview/segy/Error.h"
#include "seisview/tools/Seis.h"

namespace seisview::tools {
namespace {

struct ScanCommand {
    std::string path;
    ScanArguments scan;
    bool json = false;
    bool checkSamples = false;
};

// Decodes every sample: the overflow counts and range a user wants before converting.
nlohmann::ordered_json checkSamples(const segy::SegyFile& file) {
    std::vector<float> trace(static_cast<std::size_t>(file.samplesPerTrace()));
    segy::DecodeStats stats;
    std::uint64_t nan = 0;
    std::uint64_t infinite = 0;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    file.map().adviseSequential();
    for (std::int64_t t = 0; t < file.traceCount(); ++t) {
        stats += file.readTrace(t, trace.data());
        for (float v : trace) {
            if (std::isnan(v)) {
                ++nan;
            } else if (std::isinf(v)) {
                ++infinite;
            } else {
                lo = std::min(lo, static_cast<double>(v));
                hi = std::max(hi, static_cast<double>(v));
            }
        }
    }
    const bool any = std::isfinite(lo);
    return {{"overflowed", stats.overflowed},
            {"underflowed", stats.underflowed},
            {"nan", nan},
            {"infinite", infinite},
            {"min", any ? nlohmann::ordered_json(lo) : nlohmann::ordered_json(nullptr)},
            {"max", any ? nlohmann::ordered_json(hi) : nlohmann::ordered_json(nullptr)}};
}

std::string axisText(const std::optional<segy::LineAxis>& axis) {
    if (!axis) {
        return "-";
    }
    return std::to_string(axis->first) + " to " + std::to_string(axis->last) + " step " +
           std::to_string(axis->step) + " (" + std::to_string(axis->count) + ")";
}

void printText(const nlohmann::ordered_json& r, const segy::Geometry& g, std::ostream& out) {
    out << r["path"].get<std::string>() << "\n"
        << "  traces        " << r["traces"] << " of " << r["trace_bytes"] << " bytes, from byte "
        << r["first_trace_offset"] << "\n"
        << "  format        " << r["format"] << " (" << r["format_name"].get<std::string>() << "), "
        << r["endian"].get<std::string>() << "-endian (" << r["endian_source"].get<std::string>()
        << "), revision " << r["revision"].get<std::string>() << ", "
        << r["text_encoding"].get<std::string>() << " text\n"
        << "  samples       " << r["samples"]["count"] << " at " << r["samples"]["interval_us"]
        << " us from " << r["samples"]["first_ms"] << " ms\n"
        << "  sorting       " << r["sorting"].get<std::string>() << "\n"
        << "  inlines       " << axisText(g.inlines) << "\n"
        << "  crosslines    " << axisText(g.crosslines) << "\n"
        << "  offsets       " << g.offsets << (g.prestack() ? " (pre-stack)" : "") << "\n"
        << "  missing       " << g.missing.size() << " traces\n"
        << "  duplicates    " << g.duplicates.size() << " traces\n";
    if (!g.structured()) {
        out << "  unstructured: " << g.unstructuredReason << "\n";
    }
    if (r.contains("decoded")) {
        const auto& d = r["decoded"];
        out << "  decoded       range " << d["min"] << " to " << d["max"] << ", " << d["overflowed"]
            << " overflowed, " << d["nan"] << " NaN, " << d["infinite"] << " infinite\n";
    }
    for (const auto& warning : r["warnings"]) {
        out << "  warning: " << warning.get<std::string>() << "\n";
    }
}

}  // namespace

void addScanCommand(CLI::App& app, Action& action) {
    auto options = std::make_shared<ScanCommand>();
    CLI::App* command = app.add_subcommand("scan", "geometry and header summary of a SEG-Y file");
    command->add_option("file", options->path, "the SEG-Y file")->required();
    options->scan.addTo(*command);
    command->add_flag("--json", options->json, "print one JSON object");
    command->add_flag("--check-samples", options->checkSamples,
                      "also decode every sample and report its range, overflows, NaN and "
                      "infinities");
    command->callback([options, &action] {
        action = [options](std::ostream& out, std::ostream&) {
            const segy::SegyFile file(options->path, options->scan.openOptions());
            if (file.traceCount() == 0) {
                throw segy::SegyError(file.path(), "holds no traces after its headers",
                                      file.firstTraceOffset());
            }
            const segy::KeyBytes keys = options->scan.keyBytes();
            const segy::Geometry geometry = segy::inferGeometry(file, keys);
            nlohmann::ordered_json report = scanReport(file, geometry, keys);
            if (options->checkSamples) {
                report["decoded"] = checkSamples(file);
            }
            if (options->json) {
                out << report.dump() << "\n";
            } else {
                printText(report, geometry, out);
            }
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
