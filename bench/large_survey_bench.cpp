// A survey larger than memory, rendered: the samples are written on the fly as a raw float32
// file (a work area's volume.vti is the same samples behind a header) of at least --ram-factor
// times the machine's physical memory, dropped from the page cache, mapped, and given a derived
// cache beside it, as a work area's. The ray caster, under its default memory budget (a quarter
// of the memory), cannot hold the volume's quantised copy: its first preparation reads the
// samples once from disk to make level 1 (then the coarser levels from it) and keeps only the
// levels' copies, then makes the bricked copy (two more passes) that level 0's frames read. Then
// still and interactive frames at --size, their level and error against the still frame; a
// still frame zoomed in on a corner, at level 0 from the bricks (cold and again); the process's
// resident memory; and the same survey opened again, its levels and bricks read back from the
// cache. Everything it wrote is deleted at the end.
//
//   large_survey_bench [--ram-factor F] [--samples N] [--size WxH] [--frames N] [--threads N]
//                      [--budget-gib G] [--dir FOLDER]
//
// Defaults: 1.5 times the memory, 1500 samples a trace (square in inlines and crosslines),
// 800x600, 5 frames, one thread per core, the ray caster's budget, under /tmp. No peer: VTK's
// volume mappers take the whole vtkImageData in memory. A plain program: its steps are one-time
// events. Never run by ctest.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ColdFiles.h"
#include "seisview/render/Image.h"
#include "seisview/render/RayCaster.h"
#include "seisview/render/TransferFunction.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
namespace render = seisview::render;
namespace volume = seisview::volume;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

double gib(std::uint64_t bytes) {
    return static_cast<double>(bytes) / static_cast<double>(std::uint64_t{1} << 30);
}

// A field of the process's /proc/self/status in bytes (VmHWM, VmRSS, RssAnon, RssFile).
std::uint64_t statusBytes(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string prefix = std::string(field) + ":";
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) == 0) {
            return std::strtoull(line.c_str() + prefix.size(), nullptr, 10) * 1024;  // kB
        }
    }
    return 0;
}

void printMemory(const char* when, const render::RayCaster& caster) {
    std::printf(
        "  memory %s: RSS %.2f GiB (anonymous %.2f, file pages %.2f), peak %.2f GiB; "
        "quantised copies %.2f GiB of a %.2f GiB budget\n",
        when, gib(statusBytes("VmRSS")), gib(statusBytes("RssAnon")), gib(statusBytes("RssFile")),
        gib(statusBytes("VmHWM")), gib(caster.quantizedBytes()), gib(caster.memoryBudget()));
}

// Reflectors dipping across the survey, their amplitude varying laterally, plus noise: a
// seismic-looking field, cheap to make (the samples are written faster than the disk takes them).
void writeSurvey(const std::string& path, const volume::Dims& d) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
    }
    std::vector<float> plane(static_cast<std::size_t>(d.samples * d.crosslines));
    std::uint32_t noise = 12345;
    for (std::int64_t il = 0; il < d.inlines; ++il) {
        for (std::int64_t xl = 0; xl < d.crosslines; ++xl) {
            const float shift = 0.02f * static_cast<float>(il) + 0.013f * static_cast<float>(xl);
            const float strength = 0.6f + 0.4f * std::sin(0.004f * static_cast<float>(il + 2 * xl));
            float* trace = plane.data() + xl * d.samples;
            for (std::int64_t t = 0; t < d.samples; ++t) {
                noise = noise * 1664525u + 1013904223u;
                const float n = static_cast<float>(noise >> 8) * (1.0f / 16777216.0f) - 0.5f;
                trace[t] = strength * std::sin(0.09f * static_cast<float>(t) + shift) *
                               std::sin(0.011f * static_cast<float>(t)) +
                           0.1f * n;
            }
        }
        const auto bytes = static_cast<std::size_t>(plane.size() * sizeof(float));
        const auto offset = static_cast<off_t>(static_cast<std::uint64_t>(il) * bytes);
        for (std::size_t done = 0; done < bytes;) {
            const ssize_t n = ::pwrite(fd, reinterpret_cast<const char*>(plane.data()) + done,
                                       bytes - done, offset + static_cast<off_t>(done));
            if (n <= 0) {
                ::close(fd);
                throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
            }
            done += static_cast<std::size_t>(n);
        }
        if (il % 64 == 63) {  // keep the page cache from filling with dirty pages
            ::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
        }
    }
    ::fsync(fd);
    ::close(fd);
}

render::TransferFunction seismicStrong(double clip) {
    // The scene's `seismic-strong` preset over +-clip: transparent within 45 % of it.
    render::TransferFunction t;
    t.color.addPoint(-clip, 0.0, 0.0, 1.0);
    t.color.addPoint(0.0, 1.0, 1.0, 1.0);
    t.color.addPoint(clip, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-clip, 0.8);
    t.opacity.addPoint(-0.45 * clip, 0.0);
    t.opacity.addPoint(0.45 * clip, 0.0);
    t.opacity.addPoint(clip, 0.8);
    return t;
}

render::Camera threeQuarterView(const volume::Dims& d) {
    const render::Vec3 centre{0.5 * static_cast<double>(d.samples - 1),
                              0.5 * static_cast<double>(d.crosslines - 1),
                              0.5 * static_cast<double>(d.inlines - 1)};
    const double diagonal = std::sqrt(static_cast<double>(
        d.samples * d.samples + d.crosslines * d.crosslines + d.inlines * d.inlines));
    render::Camera c;
    c.focalPoint = centre;
    c.position = centre + render::normalized(render::Vec3{-0.5, -1.0, 0.8}) * (2.2 * diagonal);
    c.viewUp = {-1.0, 0.0, 0.0};  // time down the screen
    return c;
}

// Close to the corner of the survey nearest threeQuarterView's camera, looking the same way:
// the survey's own voxels span a pixel or more, so that a still frame takes level 0.
render::Camera zoomedView(const volume::Dims& d) {
    const render::Vec3 direction = render::normalized(render::Vec3{-0.5, -1.0, 0.8});
    const render::Vec3 corner{0.05 * static_cast<double>(d.samples - 1),
                              0.05 * static_cast<double>(d.crosslines - 1),
                              0.95 * static_cast<double>(d.inlines - 1)};
    render::Camera c;
    c.focalPoint = corner;
    c.position = corner + direction * (0.1 * static_cast<double>(d.crosslines));
    c.viewUp = {-1.0, 0.0, 0.0};
    return c;
}

void printBricks(const render::RayCaster& caster) {
    const render::RayCaster::BrickCounts b = caster.brickCounts();
    std::printf("  bricks: %" PRIu64 " of %" PRIu64 " read (%" PRIu64
                " from the bricked copy, %" PRIu64 " damaged), %" PRIu64
                " let go; %.2f GiB held of %.2f GiB\n",
                b.loads, b.bricks, b.fromFile, b.damaged, b.evictions, gib(b.heldBytes),
                gib(b.capacityBytes));
}

struct Frames {
    double ms = 0.0;
    int level = 0;
    render::Image first;
};

Frames timeFrames(render::RayCaster& caster, const render::Camera& camera,
                  const render::TransferFunction& transfer, int width, int height,
                  const render::RenderOptions& options, int frames) {
    Frames f;
    render::RenderReport report;
    f.first = caster.render(camera, transfer, width, height, options, nullptr, &report);
    f.level = report.level;
    const auto start = Clock::now();
    for (int i = 0; i < frames; ++i) {
        caster.render(camera, transfer, width, height, options);
    }
    f.ms = secondsSince(start) * 1e3 / frames;
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    double ramFactor = 1.5;
    std::int64_t samples = 1500;
    int width = 800;
    int height = 600;
    int frames = 5;
    unsigned threads = 0;
    double budgetGiB = 0.0;
    std::string base = fs::temp_directory_path().string();
    for (int a = 1; a + 1 < argc; a += 2) {
        const std::string option = argv[a];
        const char* value = argv[a + 1];
        if (option == "--ram-factor") {
            ramFactor = std::atof(value);
        } else if (option == "--samples") {
            samples = std::atoll(value);
        } else if (option == "--size") {
            if (std::sscanf(value, "%dx%d", &width, &height) != 2) {
                std::fprintf(stderr, "large_survey_bench: --size WxH\n");
                return 2;
            }
        } else if (option == "--frames") {
            frames = std::max(1, std::atoi(value));
        } else if (option == "--threads") {
            threads = static_cast<unsigned>(std::atoi(value));
        } else if (option == "--budget-gib") {
            budgetGiB = std::atof(value);
        } else if (option == "--dir") {
            base = value;
        } else {
            std::fprintf(stderr, "large_survey_bench: unknown option %s\n", option.c_str());
            return 2;
        }
    }
    const std::uint64_t ram = static_cast<std::uint64_t>(::sysconf(_SC_PHYS_PAGES)) *
                              static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
    const auto target = static_cast<double>(ram) * ramFactor;
    const auto lines = static_cast<std::int64_t>(
        std::ceil(std::sqrt(target / 4.0 / static_cast<double>(samples))));
    const volume::Dims dims{samples, lines, lines};
    const fs::path dir = fs::path(base) / ("large-survey-bench-" + std::to_string(::getpid()));
    int status = 0;
    try {
        fs::create_directories(dir);
        const std::string file = (dir / "samples-float32.raw").string();
        const std::uint64_t bytes = dims.count() * sizeof(float);
        std::printf("survey %" PRId64 " inlines x %" PRId64 " crosslines x %" PRId64
                    " samples: %.2f GiB of float32, %.2f times the %.2f GiB of memory\n",
                    dims.inlines, dims.crosslines, dims.samples, gib(bytes),
                    static_cast<double>(bytes) / static_cast<double>(ram), gib(ram));
        auto start = Clock::now();
        writeSurvey(file, dims);
        seisview::bench::dropFromPageCache(file);
        std::printf("  written in %.1f s (%.0f MB/s), dropped from the page cache\n",
                    secondsSince(start), static_cast<double>(bytes) / 1e6 / secondsSince(start));

        const volume::DerivedCache cache{(dir / "cache").string(), "large survey bench"};
        const render::RenderOptions stillOptions;  // the window's still settings: 16-bit codes
        const render::TransferFunction transfer = seismicStrong(0.8);
        const render::Camera camera = threeQuarterView(dims);
        for (const bool again : {false, true}) {
            std::printf(again ? "opened again (levels from the cache):\n"
                              : "opened (nothing cached):\n");
            const std::uint64_t inputBefore = seisview::bench::blockInput();
            render::RayCaster caster(volume::Volume::mapFile(file, 0, dims).withDerivedCache(cache),
                                     render::Placement{}, threads);
            if (budgetGiB > 0.0) {
                caster.setMemoryBudget(static_cast<std::uint64_t>(budgetGiB * (1 << 30)));
            }
            std::printf(
                "  levels %d; budget %.2f GiB: finest level that fits %d (the volume's "
                "own 16-bit copy would take %.2f GiB)\n",
                caster.levelCount(), gib(caster.memoryBudget()),
                caster.finestLevelInBudget(stillOptions.quantization), gib(dims.count() * 2));
            start = Clock::now();
            caster.prepareAll(stillOptions.quantization, stillOptions.blockSize);  // as the window
            caster.finishCacheWrites();
            std::printf(
                "  prepared in %.1f s, %.2f GiB read from disk%s%s\n", secondsSince(start),
                gib(seisview::bench::blockInput() - inputBefore),
                caster.cacheProblem().empty() ? "" : "; cache: ", caster.cacheProblem().c_str());
            printMemory("after preparing", caster);

            // The still frame's level as the window's takes it: the coarsest whose voxels span
            // at most half a pixel at the survey's nearest point.
            render::RenderOptions still = stillOptions;
            still.level = caster.levelForScreen(camera, width, height);
            const Frames stillFrames =
                timeFrames(caster, camera, transfer, width, height, still, frames);
            std::printf("  still frame %dx%d: %.1f ms (level %d)\n", width, height, stillFrames.ms,
                        stillFrames.level);
            // As the window's mapper: settings for 25 frames a second from the still frame's
            // time, that time corrected halfway (in ratio) towards what each frame took
            // against its plan.
            const double budget = 1.0 / 25.0;
            double correction = 1.0;
            render::RenderOptions fast;
            for (int settle = 0; settle < 4; ++settle) {
                double planned = 0.0;
                fast = caster.interactiveOptions(still, stillFrames.ms * 1e-3 * correction, budget,
                                                 &planned);
                const auto at = Clock::now();
                caster.render(camera, transfer, width, height, fast);
                if (planned > 0.0) {
                    correction *= std::sqrt(secondsSince(at) / planned);
                }
            }
            const Frames moving = timeFrames(caster, camera, transfer, width, height, fast, frames);
            const render::ImageError error = render::compareImages(moving.first, stillFrames.first);
            std::printf(
                "  interactive frame: %.1f ms (%.1f a second; level %d, image sample "
                "distance %.0f), %.1f dB PSNR against the still frame\n",
                moving.ms, 1e3 / moving.ms, moving.level, fast.imageSampleDistance, error.psnr);
            printMemory("after the frames", caster);

            // Zoomed in on a corner: level 0, read brick by brick from the bricked copy (its
            // pages dropped first, so that the first frame reads what it needs from disk).
            const render::Camera close = zoomedView(dims);
            seisview::bench::dropFromPageCache(caster.brickCacheFile());
            render::RenderOptions zoomed = stillOptions;
            zoomed.level = caster.levelForScreen(close, width, height);
            const std::uint64_t zoomInput = seisview::bench::blockInput();
            render::RenderReport first;
            const auto zoomStart = Clock::now();
            (void)caster.render(close, transfer, width, height, zoomed, nullptr, &first);
            std::printf(
                "  zoomed still frame, first: %.1f ms (level %d, the screen's level %d), %.2f GiB "
                "read from disk\n",
                secondsSince(zoomStart) * 1e3, first.level, zoomed.level,
                gib(seisview::bench::blockInput() - zoomInput));
            const Frames zoomFrames =
                timeFrames(caster, close, transfer, width, height, zoomed, frames);
            std::printf("  zoomed still frame, again: %.1f ms (level %d)\n", zoomFrames.ms,
                        zoomFrames.level);
            printBricks(caster);
            printMemory("after the zoomed frames", caster);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "large_survey_bench: %s\n", e.what());
        status = 1;
    }
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    return status;
}
