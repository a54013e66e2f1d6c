// seis prepare: a work area's whole derived cache built now (the quantised copy, the min-max
// grid, the levels of detail, the slice copy) instead of on first use in the window.

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <stdexcept>

#include "Interrupt.h"
#include "Prepare.h"
#include "seisview/render/RayCaster.h"
#include "seisview/tools/Seis.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::tools {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// What identifies one version of a file: a cache file written again is a new inode.
struct FileStamp {
    bool exists = false;
    ino_t inode = 0;
    std::int64_t modified = 0;
    std::int64_t size = 0;
    bool operator==(const FileStamp& o) const {
        return exists == o.exists && inode == o.inode && modified == o.modified && size == o.size;
    }
};

FileStamp stampOf(const std::string& file) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0) {
        return {};
    }
    return {true, st.st_ino, st.st_mtim.tv_sec * 1'000'000'000 + st.st_mtim.tv_nsec, st.st_size};
}

// The stamps of a folder's files: a level's samples, quantised copy and grid.
std::map<std::string, FileStamp> stampsIn(const std::string& folder) {
    std::map<std::string, FileStamp> stamps;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
        stamps[entry.path().string()] = stampOf(entry.path().string());
    }
    return stamps;
}

std::string reasonBuilt(bool built, bool existed) {
    return !built ? "" : existed ? "stale or damaged" : "missing";
}

}  // namespace

Prepared prepareWorkArea(const std::string& folder, const Console& console, std::ostream& err,
                         std::uint64_t memoryBudget) {
    const auto start = Clock::now();
    // Refuses a damaged work area, naming what is wrong, before anything is written.
    const volume::OpenWorkArea area = volume::openWorkArea(folder);
    const auto& cache = area.volume.derivedCache();
    if (!cache) {
        throw std::runtime_error(folder + ": the volume file's size and time cannot be read");
    }
    const InterruptGuard guard;
    bool drew = false;
    double done = 0.0;   // of the steps before the current one
    double share = 0.0;  // the current step's part of the whole
    const auto progress = [&](double fraction) {
        if (console.errIsTerminal) {
            err << progressLine("preparing", done + share * fraction, secondsSince(start), "")
                << std::flush;
            drew = true;
        }
        return !InterruptGuard::interrupted();
    };
    Prepared prepared;
    prepared.path = std::filesystem::absolute(folder).lexically_normal().string();
    try {
        // The window's defaults (RenderOptions): 16-bit codes, the grid of its fine blocks.
        const render::RenderOptions frame;
        render::RayCaster caster(area.volume, render::Placement{});
        if (memoryBudget > 0) {
            caster.setMemoryBudget(memoryBudget);
        }
        const bool fits = caster.finestLevelInBudget(frame.quantization) == 0;
        const auto absolute = [](const std::string& file) {
            return std::filesystem::absolute(file).lexically_normal().string();
        };
        const std::string codesFile = absolute(caster.quantizedCacheFile(16));
        const std::string gridFile =
            absolute(caster.gridCacheFile(frame.quantization, frame.blockSize));
        const FileStamp codesBefore = stampOf(codesFile);
        const FileStamp gridBefore = stampOf(gridFile);
        const auto finished = [&] {
            caster.finishCacheWrites();
            if (InterruptGuard::interrupted()) {
                throw render::QuantizationCancelled();
            }
            if (!caster.cacheProblem().empty()) {
                throw std::runtime_error(caster.cacheProblem());
            }
            area.volume.throwIfDamaged();
        };
        auto step = Clock::now();
        share = 0.5;
        if (fits) {
            const bool codesBuilt = !caster.quantized(16, progress).fromCache();
            const double codesSeconds = secondsSince(step);
            step = Clock::now();
            caster.prepare(frame.quantization, frame.blockSize, progress);  // the grid now
            finished();
            const double gridSeconds = secondsSince(step);
            const bool gridBuilt = !(stampOf(gridFile) == gridBefore);
            prepared.caches.push_back({"quantized_copy", "quantised copy (16-bit)", codesFile,
                                       codesBuilt, reasonBuilt(codesBuilt, codesBefore.exists),
                                       codesSeconds});
            prepared.caches.push_back({"min_max_grid", "min-max grid (8^3 blocks)", gridFile,
                                       gridBuilt, reasonBuilt(gridBuilt, gridBefore.exists),
                                       gridSeconds});
        } else {
            // Level 0 reads the bricked copy instead (below), whose making gives the grid.
            const std::string over = "larger than the memory budget (" +
                                     std::to_string(caster.memoryBudget() >> 20) + " MiB)";
            prepared.caches.push_back(
                {"quantized_copy", "quantised copy (16-bit)", codesFile, false, over, 0.0, true});
        }
        // The levels of detail, one at a time (each from the one before), with their copies.
        const int levels = caster.levelCount();
        done = fits ? share : 0.0;
        share = (fits ? 0.2 : 0.3) / std::max(levels, 1);
        for (int level = 1; level <= levels; ++level) {
            step = Clock::now();
            const std::string levelFolder = absolute(
                std::filesystem::path(caster.levelCacheFile(level)).parent_path().string());
            const auto before = stampsIn(levelFolder);
            caster.prepareLevels(level, frame.quantization, frame.blockSize, progress);
            finished();
            const bool built = stampsIn(levelFolder) != before;
            // A level finer than the budget takes has its samples made (the coarser ones come
            // from them) but no quantised copy or grid: frames never render it.
            const bool copied = level >= caster.finestLevelInBudget(frame.quantization);
            prepared.caches.push_back(
                {"level_" + std::to_string(level),
                 "level of detail " + std::to_string(level) + (copied ? "" : ", samples only"),
                 levelFolder, built, reasonBuilt(built, !before.empty()), secondsSince(step)});
            done += share;
        }
        const std::string bricksFile = absolute(caster.brickCacheFile());
        // Only where level 0 reads it: the window makes none for a copy that fits.
        if (!fits) {
            const std::string why = caster.whyNoBricks();
            if (why.empty()) {
                done = 0.3;
                share = 0.4;
                step = Clock::now();
                const FileStamp bricksBefore = stampOf(bricksFile);
                caster.prepareBricks(progress);
                finished();
                const bool bricksBuilt = !(stampOf(bricksFile) == bricksBefore);
                const bool gridBuilt = !(stampOf(gridFile) == gridBefore);
                prepared.caches.push_back(
                    {"bricked_copy", "bricked copy (16-bit, 64^3 bricks)", bricksFile, bricksBuilt,
                     reasonBuilt(bricksBuilt, bricksBefore.exists), secondsSince(step)});
                prepared.caches.push_back({"min_max_grid", "min-max grid (8^3 blocks)", gridFile,
                                           gridBuilt, reasonBuilt(gridBuilt, gridBefore.exists),
                                           0.0});
            } else {
                prepared.caches.push_back({"bricked_copy", "bricked copy (16-bit, 64^3 bricks)",
                                           bricksFile, false, why, 0.0, true});
                prepared.caches.push_back(
                    {"min_max_grid", "min-max grid (8^3 blocks)", gridFile, false, why, 0.0, true});
            }
        }
        done = 0.7;
        share = 1.0 - done;
        step = Clock::now();
        const volume::SliceCopyStatus slices = volume::prepareSliceCopy(area.volume, progress);
        prepared.caches.push_back({"slice_copy", "slice copy (float32, time-major)", slices.path,
                                   slices.built, slices.reason, secondsSince(step)});
    } catch (...) {
        if (drew) {
            err << "\n";
        }
        throw;
    }
    if (drew) {
        err << "\n";
    }
    prepared.seconds = secondsSince(start);
    return prepared;
}

void writePrepared(const Prepared& prepared, std::ostream& out) {
    for (const PreparedCache& c : prepared.caches) {
        out << "  " << std::left << std::setw(36) << c.what << std::setw(26)
            << (c.built     ? "built (" + c.reason + ")"
                : c.skipped ? std::string("skipped")
                            : std::string("current"))
            << std::right << std::fixed << std::setprecision(2) << std::setw(7) << c.seconds
            << " s  " << c.file << "\n";
    }
}

nlohmann::ordered_json preparedJson(const Prepared& prepared) {
    nlohmann::ordered_json report;
    report["path"] = prepared.path;
    report["seconds"] = prepared.seconds;
    nlohmann::ordered_json caches = nlohmann::ordered_json::array();
    for (const PreparedCache& c : prepared.caches) {
        caches.push_back({{"name", c.name},
                          {"file", c.file},
                          {"built", c.built},
                          {"reason", c.reason},
                          {"skipped", c.skipped},
                          {"seconds", c.seconds}});
    }
    report["caches"] = caches;
    return report;
}

void addPrepareCommand(CLI::App& app, Action& action, const Console& console) {
    struct Options {
        std::string workArea;
        bool json = false;
        std::uint64_t memoryMiB = 0;
    };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand(
        "prepare",
        "build a work area's derived cache now (the ray caster's quantised copy and min-max grid, "
        "the levels of detail, the slice copy), or check that it is current and whole");
    command->add_option("workarea", options->workArea, "the work area")->required();
    command->add_flag("--json", options->json, "print one JSON object");
    command
        ->add_option("--memory", options->memoryMiB,
                     "MiB the quantised copies may take, as the window's (default: a quarter of "
                     "the machine's memory); the volume's own is skipped where it does not fit")
        ->check(CLI::PositiveNumber);
    command->callback([options, &action, console] {
        action = [options, console](std::ostream& out, std::ostream& err) {
            const Prepared prepared =
                prepareWorkArea(options->workArea, console, err, options->memoryMiB << 20);
            if (options->json) {
                out << preparedJson(prepared).dump() << "\n";
                return kSuccess;
            }
            out << prepared.path << ": derived cache prepared, " << std::fixed
                << std::setprecision(2) << prepared.seconds << " s\n";
            writePrepared(prepared, out);
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
