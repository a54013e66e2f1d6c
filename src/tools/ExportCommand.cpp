// seis export: part of a work area out as data: a sub-volume as SEG-Y, VTK image data or a new
// work area, a random line as a 2-D SEG-Y line.

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "Commands.h"
#include "Interrupt.h"
#include "seisview/tools/Seis.h"
#include "seisview/volume/Extract.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::tools {
namespace {

// A wrong command line found after parsing (a range that does not parse, options that do not go
// together, the other kind of work area's options): exit status 2.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

struct ExportCommand {
    std::string source;
    std::string target;
    std::optional<std::string> inlines;
    std::optional<std::string> crosslines;
    std::optional<std::string> times;
    std::optional<std::string> x;
    std::optional<std::string> y;
    std::optional<std::string> z;
    std::optional<std::string> randomLine;
    bool force = false;
    bool json = false;
};

std::optional<volume::Range> rangeOf(const char* option, const std::optional<std::string>& text) {
    if (!text) {
        return std::nullopt;
    }
    return volume::parseRange(option, *text);
}

const char* kindName(volume::ExportKind kind, bool randomLine) {
    if (randomLine) {
        return "random line";
    }
    switch (kind) {
        case volume::ExportKind::Segy:
            return "segy";
        case volume::ExportKind::Vti:
            return "vti";
        case volume::ExportKind::WorkArea:
            break;
    }
    return "work area";
}

// "11 inlines x 21 crosslines x 50 samples", or a kriged grid's "10 x 12 x 5 nodes".
std::string shapeText(const workarea::Manifest& m, const volume::ExtractBox& box) {
    const volume::Dims d = box.dims();
    if (m.kind == workarea::WorkAreaKind::Kriged) {
        return std::to_string(d.samples) + " x " + std::to_string(d.crosslines) + " x " +
               std::to_string(d.inlines) + " nodes";
    }
    return std::to_string(d.inlines) + " inlines x " + std::to_string(d.crosslines) +
           " crosslines x " + std::to_string(d.samples) + " samples";
}

namespace fs = std::filesystem;

bool processGone(const std::string& digits) {
    const long pid = std::strtol(digits.c_str(), nullptr, 10);
    return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// What exports of one file by processes killed meanwhile left beside it: the writers' temporary
// files ("NAME.partial-PID...") and this command's hard link to the file it replaces
// (".NAME.seisview-old-PID"). A live process's are left alone: it may still be at work.
void removeDeadExportsLeftovers(const fs::path& target) {
    const std::string name = target.filename().string();
    const std::string partial = name + ".partial-";
    const std::string old = "." + name + ".seisview-old-";
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code error;
    fs::directory_iterator it(folder, error);
    std::vector<fs::path> stale;
    for (; !error && it != fs::directory_iterator(); it.increment(error)) {
        const std::string file = it->path().filename().string();
        if ((file.rfind(partial, 0) == 0 && processGone(file.substr(partial.size()))) ||
            (file.rfind(old, 0) == 0 && processGone(file.substr(old.size())))) {
            stale.push_back(it->path());
        }
    }
    for (const fs::path& path : stale) {
        fs::remove(path, error);
    }
}

// A SEG-Y output is put in place by its writer before this command can see whether the source
// volume was cut short under it. The file it replaces is therefore kept (a hard link) until the
// samples are known good, and comes back when they are not.
class ReplacedFile {
  public:
    explicit ReplacedFile(const fs::path& target) : target_(target) {
        const fs::path aside =
            target.parent_path() /
            ("." + target.filename().string() + ".seisview-old-" + std::to_string(::getpid()));
        if (::link(target.c_str(), aside.c_str()) == 0) {
            aside_ = aside;
        }
    }
    ~ReplacedFile() {
        if (!aside_.empty()) {
            ::unlink(aside_.c_str());
        }
    }
    ReplacedFile(const ReplacedFile&) = delete;
    ReplacedFile& operator=(const ReplacedFile&) = delete;
    /// The new output is bad: the old file back, or none.
    void restore() {
        if (aside_.empty() || ::rename(aside_.c_str(), target_.c_str()) != 0) {
            ::unlink(target_.c_str());
        }
        aside_.clear();
    }

  private:
    fs::path target_;
    fs::path aside_;
};

// The SEG-Y writer says "File too large" when the file size limit stops it: said so plainly.
[[noreturn]] void rethrowExplained() {
    try {
        throw;
    } catch (const std::runtime_error& e) {
        const std::string text = e.what();
        const std::string tooLarge = std::strerror(EFBIG);
        if (text.size() >= tooLarge.size() &&
            text.compare(text.size() - tooLarge.size(), tooLarge.size(), tooLarge) == 0) {
            throw std::runtime_error(text + " (the file size limit was reached)");
        }
        throw;
    }
}

int runExport(const ExportCommand& c, std::ostream& out, std::ostream& err,
              const Console& console) {
    volume::ExportKind kind{};
    volume::ExtractRanges ranges;
    std::vector<volume::LineNode> nodes;
    const bool seismicRanges = c.inlines || c.crosslines || c.times;
    const bool krigedRanges = c.x || c.y || c.z;
    try {
        try {
            kind = volume::exportKindOf(c.target);
        } catch (const volume::ExtractError& e) {
            throw UsageError(std::string("-o ") + e.what());
        }
        if (c.randomLine && (c.inlines || c.crosslines || krigedRanges)) {
            throw UsageError(
                "--random-line takes --times only: --inlines and --crosslines choose a "
                "sub-volume, --x, --y and --z a part of a kriged grid");
        }
        if (c.randomLine && kind != volume::ExportKind::Segy) {
            throw UsageError("--random-line writes a 2-D SEG-Y line: give -o LINE.sgy");
        }
        ranges.inlines = rangeOf("--inlines", c.inlines);
        ranges.crosslines = rangeOf("--crosslines", c.crosslines);
        ranges.times = rangeOf("--times", c.times);
        ranges.x = rangeOf("--x", c.x);
        ranges.y = rangeOf("--y", c.y);
        ranges.z = rangeOf("--z", c.z);
        if (c.randomLine) {
            nodes = volume::parseRandomLine("--random-line", *c.randomLine);
        }
    } catch (const std::invalid_argument& e) {
        err << "seis export: " << e.what() << "\nusage: see seis export --help\n";
        return kUsage;
    }

    const volume::OpenWorkArea source = volume::openWorkArea(c.source);
    const bool kriged = source.manifest.kind == workarea::WorkAreaKind::Kriged;
    // A kriged grid has no lines or times, a survey no x, y, z: the other kind's options are
    // refused, as seis render does, rather than guessed at.
    if (kriged && (seismicRanges || c.randomLine)) {
        err << "seis export: --inlines, --crosslines, --times and --random-line are for seismic "
               "work areas; choose part of this kriged one with --x, --y and --z (grid "
               "coordinates)\n";
        return kUsage;
    }
    if (!kriged && krigedRanges) {
        err << "seis export: --x, --y and --z are for kriged work areas; choose part of this "
               "seismic one with --inlines, --crosslines and --times\n";
        return kUsage;
    }
    const volume::ExtractBox box = volume::extractBox(source.manifest, ranges);

    const InterruptGuard guard;  // Ctrl-C cancels: nothing half-written is left
    const auto start = std::chrono::steady_clock::now();
    bool drew = false;
    const auto progress = [&](double fraction) {
        if (console.errIsTerminal) {
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            err << progressLine("exporting", fraction, seconds, "") << std::flush;
            drew = true;
        }
        return !InterruptGuard::interrupted();
    };
    volume::ExtractOptions options;
    options.overwrite = c.force;
    volume::ExtractResult result;
    const fs::path target = fs::absolute(c.target).lexically_normal();
    const bool segyOutput = c.randomLine || kind == volume::ExportKind::Segy;
    if (kind != volume::ExportKind::WorkArea) {  // a work area's writer cleans up its own
        removeDeadExportsLeftovers(target);
    }
    std::optional<ReplacedFile> replaced;
    if (segyOutput && c.force) {
        replaced.emplace(target);
    }
    try {
        if (c.randomLine) {
            result =
                volume::extractRandomLine(source, nodes, box.axes[0], c.target, options, progress);
        } else if (kind == volume::ExportKind::Segy) {
            result = volume::extractToSegy(source, box, c.target, options, progress);
        } else if (kind == volume::ExportKind::Vti) {
            result = volume::extractToVti(source, box, c.target, options, progress);
        } else {
            result = volume::extractToWorkArea(source, box, c.target, options, progress);
        }
        // Samples read from a volume file cut short meanwhile were zeros, not the survey's
        // (the .vti and work-area writers refuse to put such an output in place themselves).
        if (segyOutput && source.volume.damaged()) {
            if (replaced) {
                replaced->restore();
            } else {
                ::unlink(target.c_str());
            }
        }
        source.volume.throwIfDamaged();
    } catch (...) {
        if (drew) {
            err << "\n";
        }
        source.volume.throwIfDamaged();  // zeros read from a cut file may be what failed
        rethrowExplained();
    }
    if (drew) {
        err << "\n";
    }

    if (c.json) {
        nlohmann::ordered_json report;
        report["path"] = result.path;
        report["format"] = kindName(kind, c.randomLine.has_value());
        report["traces"] = result.traces;
        report["dead_traces"] = result.deadTraces;
        report["samples"] = result.samples;
        report["warnings"] = result.warnings;
        out << report.dump() << "\n";
        return kSuccess;
    }
    out << result.path << ": ";
    if (c.randomLine) {
        out << "random line of " << result.traces << " traces x " << result.samples
            << " samples through " << nodes.size() << (nodes.size() == 1 ? " node" : " nodes");
    } else {
        out << (kind == volume::ExportKind::Segy  ? "SEG-Y"
                : kind == volume::ExportKind::Vti ? "VTK image data"
                                                  : "work area")
            << " of " << shapeText(source.manifest, box);
        if (!kriged) {
            out << " (" << result.traces << " traces)";
        }
    }
    if (result.deadTraces > 0) {
        out << ", " << result.deadTraces << " dead where the survey had no trace";
    }
    out << "\n";
    for (const std::string& warning : result.warnings) {
        out << "  warning: " << warning << "\n";
    }
    return kSuccess;
}

}  // namespace

void addExportCommand(CLI::App& app, Action& action, const Console& console) {
    auto c = std::make_shared<ExportCommand>();
    CLI::App* command = app.add_subcommand(
        "export",
        "part of a work area out as data: a sub-volume as SEG-Y (.sgy, .segy), VTK image data "
        "(.vti) or a new work area (a folder), or a random line as a 2-D SEG-Y line. Ranges are "
        "inclusive, their ends in either order");
    command->add_option("workarea", c->source, "the work area to export from")->required();
    command->add_option("-o,--output", c->target, "what to write: FILE.sgy, FILE.vti or a folder")
        ->required();
    command->add_option("--inlines", c->inlines, "inline numbers A:B (default: all)");
    command->add_option("--crosslines", c->crosslines, "crossline numbers C:D (default: all)");
    command->add_option("--times", c->times,
                        "times T0:T1 in the survey's unit, ms (default: all); with --random-line "
                        "too");
    command->add_option("--x", c->x, "kriged work areas: grid x A:B (default: all)");
    command->add_option("--y", c->y, "kriged work areas: grid y A:B (default: all)");
    command->add_option("--z", c->z, "kriged work areas: grid z A:B (default: all)");
    command->add_option("--random-line", c->randomLine,
                        "a random line through the nodes IL,XL:IL,XL[:IL,XL...] (line numbers), "
                        "written as a 2-D SEG-Y line");
    command->add_flag("--force", c->force, "replace an existing output");
    command->add_flag("--json", c->json, "print one JSON object");
    command->callback([c, &action, console] {
        action = [c, console](std::ostream& out, std::ostream& err) {
            return runExport(*c, out, err, console);
        };
    });
}

}  // namespace seisview::tools
