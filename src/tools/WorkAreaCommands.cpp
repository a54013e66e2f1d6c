#include <algorithm>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "seisview/segy/EscapedText.h"
#include "seisview/tools/Seis.h"
#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaCheck.h"

namespace seisview::tools {
namespace {

struct InfoCommand {
    std::string path;
    bool json = false;
};

struct ListCommand {
    std::string folder;
    bool json = false;
};

std::string axisText(const workarea::LineAxis& a) {
    return std::to_string(a.first) + " to " + std::to_string(a.last) + " step " +
           std::to_string(a.step) + " (" + std::to_string(a.count) + ")";
}

std::string absolutePath(const std::string& path) {
    std::error_code ignored;
    return std::filesystem::absolute(path, ignored).lexically_normal().string();
}

bool isKriged(const workarea::Manifest& m) {
    return m.kind == workarea::WorkAreaKind::Kriged;
}

// "x 0..950 m": where a grid axis's nodes lie.
std::string gridAxisText(const workarea::GridAxis& a) {
    std::ostringstream text;
    text << a.name << " " << a.first << ".." << a.first + static_cast<double>(a.count - 1) * a.step;
    if (!a.unit.empty()) {
        text << " " << a.unit;
    }
    return text.str();
}

// The kriging description's "method", or "" when it names none.
std::string krigingMethod(const workarea::Manifest& m) {
    const auto kriging = nlohmann::json::parse(m.krigingJson, nullptr, false);
    if (!kriging.is_object() || !kriging.contains("method") || !kriging["method"].is_string()) {
        return "";
    }
    return kriging["method"].get<std::string>();
}

// "from /abs/wa: inlines 1003 to 1008, ...": what an extracted work area was taken from, or ""
// for one made from its source.
std::string extractionText(const workarea::Manifest& m) {
    const auto e = nlohmann::json::parse(m.extractionJson, nullptr, false);
    if (!e.is_object() || !e.contains("work_area") || !e["work_area"].is_string()) {
        return "";
    }
    std::ostringstream text;
    text << "from " << e["work_area"].get<std::string>();
    const char* separator = ": ";
    for (const char* key : {"inlines", "crosslines", "times", "x", "y", "z"}) {
        const auto range = e.find(key);
        if (range != e.end() && range->is_array() && range->size() == 2 &&
            (*range)[0].is_number() && (*range)[1].is_number()) {
            text << separator << key << " " << (*range)[0].get<double>() << " to "
                 << (*range)[1].get<double>();
            separator = ", ";
        }
    }
    return text.str();
}

// The work area's format and where its .vti header places the volume, which ParaView shows.
std::string formatText(const workarea::Manifest& m) {
    using workarea::PlacementFrame;
    const workarea::VolumePlacement p = workarea::headerPlacement(m);
    const std::string version = std::to_string(m.formatVersion) + ", ";
    const std::string mapUnit = p.units[0].empty() ? "" : " in " + p.units[0];
    const std::string down = (p.units[2] == "ms" ? "time" : "depth") + std::string(" down");
    switch (p.frame) {
        case PlacementFrame::Map:
            return version + "its .vti header on the map (CDP X/Y" + mapUnit + ", " + down + ")";
        case PlacementFrame::LineNumbers:
            return version + "its .vti header in line numbers (the traces carry no coordinates: " +
                   "x the inline, y the crossline, " + down + ")";
        case PlacementFrame::Grid:
            return version + "its .vti header in grid coordinates";
        case PlacementFrame::Survey:
            break;
    }
    return version + "its .vti header in ms and line numbers (x the time, y the crossline, z the " +
           "inline), not on the map: convert it again to place it there";
}

void printKrigedInfo(std::ostream& out, const std::string& path, const workarea::Manifest& m,
                     const workarea::SourceStatus& source) {
    const auto dims = m.dims();
    const std::string method = krigingMethod(m);
    const workarea::Statistics& s = m.statistics;
    out << path << "\n"
        << "  kind          kriged\n"
        << "  grid          " << dims[0] << " x " << dims[1] << " x " << dims[2] << " over "
        << gridAxisText(m.grid[0]) << ", " << gridAxisText(m.grid[1]) << ", "
        << gridAxisText(m.grid[2]) << "\n"
        << "  method        " << (method.empty() ? "not recorded" : method) << "\n"
        << "  samples from  " << m.source.path << " (" << m.source.size << " bytes)\n";
    if (const std::string extracted = extractionText(m); !extracted.empty()) {
        out << "  extracted     " << extracted << "\n";
    }
    out << "  estimate      " << m.volume.array << ": min " << s.min << ", max " << s.max
        << ", mean " << s.mean << ", rms " << s.rms << "\n";
    for (const workarea::ExtraArray& a : m.arrays) {
        out << "  array         " << a.name << " in " << a.path
            << (a.description.empty() ? "" : ": " + a.description) << "\n";
    }
    for (const workarea::Formation& f : m.formations) {
        out << "  formation     " << f.code << " " << f.name << "\n";
    }
    out << "  volume        " << m.volume.path << " at byte " << m.volume.offset << ", "
        << m.volume.dtype << ", axes " << m.volume.axes[0] << ", " << m.volume.axes[1] << ", "
        << m.volume.axes[2] << " (fastest first)\n"
        << "  format        " << formatText(m) << "\n";
    if (source.changed) {
        out << "  warning: " << source.description << "\n";
    }
}

nlohmann::ordered_json problemsJson(const workarea::WorkAreaHealth& health,
                                    const std::vector<workarea::WorkAreaProblem>& problems) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workarea::WorkAreaProblem& p : problems) {
        list.push_back({{"file", health.shownName(p)}, {"problem", p.what}});
    }
    return list;
}

// Runs `print` and passes what it wrote to `terminal` with each line escaped: the manifest's
// strings (paths, types, names) are quoted as they are, and a hand-edited one can hold control
// bytes.
int writeEscaped(std::ostream& terminal, const std::function<int(std::ostream&)>& print) {
    std::ostringstream text;
    const int status = print(text);
    const std::string written = text.str();
    for (std::size_t at = 0; at < written.size();) {
        const std::size_t end = std::min(written.find('\n', at), written.size());
        terminal << segy::escapedText(std::string_view(written).substr(at, end - at));
        if (end < written.size()) {
            terminal << '\n';
        }
        at = end + 1;
    }
    return status;
}

// What `seis info` adds under what the manifest says: each problem and note, one a line.
void printHealth(std::ostream& out, const workarea::WorkAreaHealth& health) {
    for (const workarea::WorkAreaProblem& p : health.problems) {
        out << "  damaged       " << health.shownName(p) << ": " << p.what << "\n";
    }
    for (const workarea::WorkAreaProblem& p : health.notes) {
        out << "  note          " << health.shownName(p) << ": " << p.what << "\n";
    }
}

}  // namespace

void addWorkAreaCommands(CLI::App& app, Action& action) {
    auto info = std::make_shared<InfoCommand>();
    CLI::App* infoCommand =
        app.add_subcommand("info", "what a work area holds and where it came from");
    infoCommand->add_option("workarea", info->path, "the work area folder")->required();
    infoCommand->add_flag("--json", info->json, "print one JSON object");
    infoCommand->callback([info, &action] {
        action = [info](std::ostream& terminal, std::ostream&) {
            return writeEscaped(terminal, [&](std::ostream& out) {
                const workarea::WorkAreaHealth health = workarea::checkWorkArea(info->path);
                if (!health.manifest) {
                    workarea::requireHealthy(info->path, health);  // the manifest's own error
                }
                const workarea::Manifest& m = *health.manifest;
                const workarea::SourceStatus source = workarea::checkSource(m);
                const int status = health.healthy() ? kSuccess : kDamaged;
                if (info->json) {
                    auto report = nlohmann::ordered_json::parse(workarea::toJson(m));
                    report["path"] = absolutePath(info->path);
                    report["source"]["changed"] = source.changed;
                    report["source"]["change"] = source.description;
                    report["bytes"] = workarea::workAreaBytes(info->path);
                    if (m.formatVersion < 2) {  // its header's placement, which it does not record
                        report["header_placement"] = nlohmann::ordered_json::parse(
                            workarea::placementJson(workarea::headerPlacement(m)));
                    }
                    report["healthy"] = health.healthy();
                    report["problems"] = problemsJson(health, health.problems);
                    report["notes"] = problemsJson(health, health.notes);
                    out << report.dump() << "\n";
                    return status;
                }
                if (isKriged(m)) {
                    printKrigedInfo(out, absolutePath(info->path), m, source);
                    printHealth(out, health);
                    return status;
                }
                const workarea::Statistics& s = m.statistics;
                out << absolutePath(info->path) << "\n"
                    << "  source        " << m.source.path << " (" << m.source.size
                    << " bytes, format " << m.source.format << ", " << m.source.endian
                    << "-endian)\n";
                if (const std::string extracted = extractionText(m); !extracted.empty()) {
                    out << "  extracted     " << extracted << "\n";
                }
                out << "  inlines       " << axisText(m.inlines) << "\n"
                    << "  crosslines    " << axisText(m.crosslines) << "\n"
                    << "  samples       " << m.samples.count << " at "
                    << m.samples.intervalUs / 1000.0 << " " << m.samples.unit << " from "
                    << m.samples.firstMs << " " << m.samples.unit << "\n"
                    << "  missing       " << m.missingTraces << " traces\n"
                    << "  amplitudes    min " << s.min << ", max " << s.max << ", mean " << s.mean
                    << ", rms " << s.rms << "\n";
                for (const auto& [p, v] : s.percentiles) {
                    out << "                p" << p << " " << v << "\n";
                }
                if (m.coordinates) {
                    out << "  rotation      " << m.coordinates->rotationDeg << " deg, bins "
                        << m.coordinates->inlineSpacing << " x " << m.coordinates->crosslineSpacing
                        << "\n";
                }
                out << "  volume        " << m.volume.path << " at byte " << m.volume.offset << ", "
                    << m.volume.dtype << ", axes " << m.volume.axes[0] << ", " << m.volume.axes[1]
                    << ", " << m.volume.axes[2] << " (fastest first)\n"
                    << "  format        " << formatText(m) << "\n";
                if (source.changed) {
                    out << "  warning: " << source.description << "\n";
                }
                printHealth(out, health);
                return status;
            });
        };
    });

    auto list = std::make_shared<ListCommand>();
    CLI::App* listCommand = app.add_subcommand("list", "the work areas in a folder");
    listCommand->add_option("folder", list->folder, "the folder")->required();
    listCommand->add_flag("--json", list->json, "print one JSON object");
    listCommand->callback([list, &action] {
        action = [list](std::ostream& terminal, std::ostream&) {
            return writeEscaped(terminal, [&](std::ostream& out) {
                nlohmann::ordered_json areas = nlohmann::ordered_json::array();
                for (const std::string& path : workarea::workAreaFolders(list->folder)) {
                    const workarea::WorkAreaHealth health = workarea::checkWorkArea(path);
                    const std::string damage =
                        health.healthy() ? "" : "  (" + health.summary() + ")";
                    if (!health.manifest) {  // removed meanwhile, or its manifest broken
                        if (!std::filesystem::exists(path)) {
                            continue;
                        }
                        if (list->json) {
                            areas.push_back({{"path", absolutePath(path)},
                                             {"damaged", true},
                                             {"problems", problemsJson(health, health.problems)}});
                        } else {
                            out << std::left << std::setw(40) << path << "  " << health.summary()
                                << "\n";
                        }
                        continue;
                    }
                    const workarea::WorkAreaEntry entry{path, *health.manifest};
                    const workarea::Manifest& m = entry.manifest;
                    const std::uint64_t bytes = workarea::workAreaBytes(entry.path);
                    const bool changed = workarea::checkSource(m).changed;
                    if (list->json && isKriged(m)) {
                        const auto dims = m.dims();
                        areas.push_back({{"path", absolutePath(entry.path)},
                                         {"kind", "kriged"},
                                         {"shape", {dims[0], dims[1], dims[2]}},
                                         {"bytes", bytes},
                                         {"source", m.source.path},
                                         {"source_changed", changed},
                                         {"damaged", !health.healthy()},
                                         {"problems", problemsJson(health, health.problems)}});
                    } else if (list->json) {
                        areas.push_back({{"path", absolutePath(entry.path)},
                                         {"kind", "seismic"},
                                         {"inlines", m.inlines.count},
                                         {"crosslines", m.crosslines.count},
                                         {"samples", m.samples.count},
                                         {"bytes", bytes},
                                         {"source", m.source.path},
                                         {"source_changed", changed},
                                         {"damaged", !health.healthy()},
                                         {"problems", problemsJson(health, health.problems)}});
                    } else if (isKriged(m)) {  // the grid as x x y x z, the estimate's method
                        const auto dims = m.dims();
                        const std::string method = krigingMethod(m);
                        out << std::left << std::setw(40) << entry.path << std::right
                            << std::setw(7) << dims[0] << " x " << std::setw(6) << dims[1] << " x "
                            << std::setw(6) << dims[2] << std::setw(10) << (bytes >> 20)
                            << " MiB  kriged" << (method.empty() ? "" : " (" + method + ")")
                            << " from " << m.source.path << (changed ? "  (source changed)" : "")
                            << damage << "\n";
                    } else {
                        out << std::left << std::setw(40) << entry.path << std::right
                            << std::setw(7) << m.inlines.count << " x " << std::setw(6)
                            << m.crosslines.count << " x " << std::setw(6) << m.samples.count
                            << std::setw(10) << (bytes >> 20) << " MiB  " << m.source.path
                            << (changed ? "  (source changed)" : "") << damage << "\n";
                    }
                }
                if (list->json) {
                    out << nlohmann::ordered_json{{"folder", absolutePath(list->folder)},
                                                  {"work_areas", areas}}
                               .dump()
                        << "\n";
                }
                return kSuccess;
            });
        };
    });

    auto target = std::make_shared<std::string>();
    CLI::App* deleteCommand = app.add_subcommand("delete", "remove a work area");
    deleteCommand->add_option("workarea", *target, "the work area folder")->required();
    deleteCommand->callback([target, &action] {
        action = [target](std::ostream& out, std::ostream&) {
            workarea::deleteWorkArea(*target);
            out << "deleted " << absolutePath(*target) << "\n";
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
