#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "Commands.h"
#include "Interrupt.h"
#include "Prepare.h"
#include "ScanReport.h"
#include "seisview/segy/MappedFile.h"
#include "seisview/tools/Seis.h"
#include "seisview/workarea/Converter.h"

namespace seisview::tools {
namespace {

struct ConvertCommand {
    std::string source;
    std::string target;
    ScanArguments scan;
    bool force = false;
    unsigned threads = 0;
    std::string verticalUnit = "ms";
    bool json = false;
    bool prepare = false;
};

std::string convertProgressLine(const workarea::ConvertProgress& p) {
    const double megabytes = static_cast<double>(p.bytesRead) / 1e6;
    std::ostringstream rate;
    rate << std::fixed << std::setprecision(0) << std::setw(5)
         << (p.seconds > 0.0 ? megabytes / p.seconds : 0.0) << " MB/s";
    return progressLine("converting", p.fraction, p.seconds, rate.str());
}

}  // namespace

void addConvertCommand(CLI::App& app, Action& action, const Console& console) {
    auto options = std::make_shared<ConvertCommand>();
    CLI::App* command = app.add_subcommand(
        "convert", "create a work area from a SEG-Y file (scan, decode, write, in one pass)");
    command->add_option("file", options->source, "the SEG-Y file")->required();
    command->add_option("workarea", options->target, "the work area folder to create")->required();
    options->scan.addTo(*command);
    command->add_flag("--force", options->force, "replace an existing work area");
    command->add_option("--threads", options->threads, "decoding threads (0: one per core)")
        ->capture_default_str()
        ->check(CLI::Range(0u, 256u));
    command
        ->add_option("--vertical-unit", options->verticalUnit,
                     "ms for time; m or ft for a depth survey (its sample interval read in "
                     "thousandths of the unit)")
        ->capture_default_str()
        ->check(CLI::IsMember({"ms", "m", "ft"}));
    command->add_flag("--prepare", options->prepare,
                      "then build the work area's derived cache, as seis prepare does");
    command->add_flag("--json", options->json, "print one JSON object");
    command->callback([options, &action, console] {
        action = [options, console](std::ostream& out, std::ostream& err) {
            workarea::ConvertOptions convert;
            convert.open = options->scan.openOptions();
            convert.keys = options->scan.keyBytes();
            convert.endianOption = options->scan.endian;
            convert.formatOption = options->scan.format;
            convert.overwrite = options->force;
            convert.threads = options->threads;
            convert.verticalUnit = options->verticalUnit;
            const InterruptGuard guard;
            bool drew = false;
            const auto progress = [&](const workarea::ConvertProgress& p) {
                if (console.errIsTerminal) {
                    err << convertProgressLine(p) << std::flush;
                    drew = true;
                }
                return !InterruptGuard::interrupted();
            };
            workarea::ConvertResult result;
            const std::uint64_t truncations = segy::truncationCount();
            try {
                result = workarea::convertToWorkArea(options->source, options->target, convert,
                                                     progress);
            } catch (...) {
                if (drew) {
                    err << "\n";
                }
                // A source cut short under the scan reads as zeros, whatever error they caused:
                // the truncation is the news.
                segy::throwIfTruncatedSince(truncations);
                throw;
            }
            if (drew) {
                err << "\n";
            }
            std::optional<Prepared> prepared;
            std::optional<std::string> prepareError;
            // The work area is whole and in place: its cache next. A failure there leaves the
            // conversion done, and says so (after the JSON report, which carries it too).
            const auto prepare = [&] {
                try {
                    prepared = prepareWorkArea(result.path, console, err);
                } catch (const std::exception& e) {
                    prepareError = e.what();
                }
            };
            const auto throwIfNotPrepared = [&] {
                if (prepareError) {
                    throw std::runtime_error(result.path +
                                             ": converted, but not prepared: " + *prepareError);
                }
            };
            const workarea::Manifest& m = result.manifest;
            const double megabytes = static_cast<double>(m.source.size) / 1e6;
            if (options->json) {
                if (options->prepare) {
                    prepare();
                }
                nlohmann::ordered_json report;
                report["path"] = result.path;
                report["seconds"] = result.seconds;
                report["megabytes_per_second"] = megabytes / std::max(result.seconds, 1e-9);
                report["inline"] = {{"first", m.inlines.first},
                                    {"last", m.inlines.last},
                                    {"step", m.inlines.step},
                                    {"count", m.inlines.count}};
                report["crossline"] = {{"first", m.crosslines.first},
                                       {"last", m.crosslines.last},
                                       {"step", m.crosslines.step},
                                       {"count", m.crosslines.count}};
                report["samples"] = {{"count", m.samples.count},
                                     {"interval_us", m.samples.intervalUs},
                                     {"first_ms", m.samples.firstMs}};
                report["missing_traces"] = m.missingTraces;
                report["warnings"] = result.warnings;
                if (prepared) {
                    report["prepared"] = preparedJson(*prepared);
                }
                if (prepareError) {
                    report["prepare_error"] = *prepareError;
                }
                out << report.dump() << "\n";
                throwIfNotPrepared();  // the exit status and message as without --json
            } else {
                out << result.path << ": " << m.inlines.count << " inlines x " << m.crosslines.count
                    << " crosslines x " << m.samples.count << " samples";
                if (m.missingTraces > 0) {
                    out << ", " << m.missingTraces << " missing traces filled with 0";
                }
                out << "; " << std::fixed << std::setprecision(2) << result.seconds << " s, "
                    << std::setprecision(0) << megabytes / std::max(result.seconds, 1e-9)
                    << " MB/s\n";
                for (const std::string& warning : result.warnings) {
                    out << "  warning: " << warning << "\n";
                }
                if (options->prepare) {  // the conversion reported first, whatever comes next
                    out << std::flush;
                    prepare();
                    throwIfNotPrepared();
                }
                if (prepared) {
                    out << "derived cache prepared, " << std::setprecision(2) << prepared->seconds
                        << " s\n";
                    writePrepared(*prepared, out);
                }
            }
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
