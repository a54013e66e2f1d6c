// What a slice reads from disk and how long it takes, from the mapped volume and from the slice
// copy, cold (the work area's files dropped from the page cache) and warm (the same slice again).
// The work area is made on the fly (a SEG-Y file of IEEE floats converted, then deleted) in a
// temporary folder under --dir, and removed at the end. Then its derived cache is built as `seis
// prepare` builds it (the quantised copy and min-max grid, the slice copy), each step timed.
//
//   slice_bench [--inlines N] [--crosslines N] [--samples N] [--dir FOLDER]
//
// Defaults: 1024 x 1024 x 512 (2 GiB of samples) under /tmp. Bytes are the process's block input
// (getrusage ru_inblock, 512-byte units); the files are dropped with fsync and
// posix_fadvise(POSIX_FADV_DONTNEED) on them alone. A plain program: each cold read is a one-time
// event. Never run by ctest.

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ColdFiles.h"
#include "seisview/render/RayCaster.h"
#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/Writer.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Converter.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using seisview::volume::Volume;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

using seisview::bench::blockInput;
using seisview::bench::dropFromPageCache;

// A survey of IEEE floats, a smooth field plus noise, inline-sorted.
void writeSurvey(const std::string& path, std::int64_t ni, std::int64_t nx, std::int64_t ns) {
    namespace segy = seisview::segy;
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;
    options.endian = segy::Endian::Little;
    options.samples = ns;
    segy::SegyWriter writer(path, options);
    std::vector<float> trace(static_cast<std::size_t>(ns));
    std::minstd_rand random(1);  // cheap: 2^29 samples
    for (std::int64_t i = 0; i < ni; ++i) {
        for (std::int64_t j = 0; j < nx; ++j) {
            for (std::int64_t t = 0; t < ns; ++t) {
                trace[static_cast<std::size_t>(t)] =
                    std::sin(0.05f * static_cast<float>(t) + 0.01f * static_cast<float>(i + j)) +
                    static_cast<float>(random()) * 1e-10f;
            }
            segy::TraceHeaderBytes header = writer.makeTraceHeader();
            header.set(segy::tracebyte::kInline, 4, 1000 + i);
            header.set(segy::tracebyte::kCrossline, 4, 2000 + j);
            writer.writeTrace(header, trace.data());
        }
    }
    writer.finish();
}

struct Read {
    std::uint64_t sliceBytes = 0;
    std::uint64_t bytes = 0;
    double ms = 0.0;
};

Read readSlice(const Volume& volume, char axis) {
    const seisview::volume::Dims& d = volume.dims();
    const std::uint64_t before = blockInput();
    const auto start = Clock::now();
    double sum = 0.0;
    Read r;
    if (axis == 'i') {
        const float* slice = volume.inlineSlice(d.inlines / 2);
        const std::int64_t n = d.crosslines * d.samples;
        for (std::int64_t k = 0; k < n; ++k) {
            sum += slice[k];
        }
        r.sliceBytes = static_cast<std::uint64_t>(n) * 4;
    } else {
        const std::vector<float> slice =
            axis == 'x' ? volume.crosslineSlice(d.crosslines / 2) : volume.timeSlice(d.samples / 2);
        for (const float v : slice) {
            sum += v;
        }
        r.sliceBytes = slice.size() * 4;
    }
    r.ms = secondsSince(start) * 1e3;
    r.bytes = blockInput() - before;
    if (std::isnan(sum)) {
        std::printf("(NaN)\n");
    }
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    std::int64_t ni = 1024;
    std::int64_t nx = 1024;
    std::int64_t ns = 512;
    std::string base = fs::temp_directory_path().string();
    for (int a = 1; a + 1 < argc; a += 2) {
        const std::string option = argv[a];
        const char* value = argv[a + 1];
        if (option == "--inlines") {
            ni = std::atoll(value);
        } else if (option == "--crosslines") {
            nx = std::atoll(value);
        } else if (option == "--samples") {
            ns = std::atoll(value);
        } else if (option == "--dir") {
            base = value;
        } else {
            std::fprintf(stderr, "slice_bench: unknown option %s\n", option.c_str());
            return 2;
        }
    }
    const fs::path dir = fs::path(base) / ("slice-bench-" + std::to_string(::getpid()));
    int status = 0;
    try {
        fs::create_directories(dir);
        const std::string sgy = (dir / "survey.sgy").string();
        const std::string wa = (dir / "wa").string();
        auto start = Clock::now();
        writeSurvey(sgy, ni, nx, ns);
        std::printf("survey %" PRId64 " inlines x %" PRId64 " crosslines x %" PRId64
                    " samples (%.2f GiB of float32) written in %.1f s\n",
                    ni, nx, ns, static_cast<double>(ni * nx * ns * 4) / (1 << 30),
                    secondsSince(start));
        start = Clock::now();
        seisview::workarea::convertToWorkArea(sgy, wa);
        std::printf("converted in %.1f s\n", secondsSince(start));
        fs::remove(sgy);

        // Each step opens the work area afresh and closes it after: pages mapped by a live map
        // cannot be dropped from the page cache.
        std::string volumeFile;
        std::string copyFile;
        std::uint64_t offset = 0;
        seisview::volume::Dims dims;
        seisview::volume::DerivedCache cache;
        {
            const auto area = seisview::volume::openWorkArea(wa);
            volumeFile = area.volume.mappedPath();
            offset = area.manifest.volume.offset;
            dims = area.volume.dims();
            cache = *area.volume.derivedCache();
            copyFile = (fs::path(cache.folder) / seisview::volume::kSliceCopyName).string();
        }
        const auto mapped = [&] { return Volume::mapFile(volumeFile, offset, dims); };

        // seis prepare's steps, the volume cold.
        dropFromPageCache(volumeFile);
        start = Clock::now();
        {
            seisview::render::RayCaster caster(mapped().withDerivedCache(cache),
                                               seisview::render::Placement{});
            const seisview::render::RenderOptions frame;
            caster.prepare(frame.quantization, frame.blockSize);
            caster.finishCacheWrites();
        }
        std::printf("quantised copy and min-max grid (cold volume): %.1f s\n", secondsSince(start));
        dropFromPageCache(volumeFile);
        start = Clock::now();
        seisview::volume::prepareSliceCopy(mapped().withDerivedCache(cache));
        std::printf("slice copy built (cold volume): %.1f s, %.2f GiB\n", secondsSince(start),
                    static_cast<double>(fs::file_size(copyFile)) / (1 << 30));
        start = Clock::now();
        const auto verified = seisview::volume::prepareSliceCopy(mapped().withDerivedCache(cache));
        std::printf("slice copy checked whole (seis prepare again, warm): %.1f s%s\n",
                    secondsSince(start), verified.built ? " (rebuilt!)" : "");
        dropFromPageCache(copyFile);
        start = Clock::now();
        seisview::volume::prepareSliceCopy(mapped().withDerivedCache(cache));
        std::printf("slice copy checked whole (cold): %.1f s\n", secondsSince(start));

        std::printf("\n%-10s %-7s %-5s %12s %14s %8s %10s\n", "slice", "from", "state",
                    "slice bytes", "bytes read", "ratio", "ms");
        for (const bool fromCopy : {false, true}) {
            for (const char axis : {'i', 'x', 't'}) {
                dropFromPageCache(volumeFile);
                dropFromPageCache(copyFile);
                Volume volume = mapped();
                if (fromCopy) {
                    volume = seisview::volume::withCurrentSliceCopy(volume.withDerivedCache(cache));
                    if (!volume.hasSliceCopy()) {
                        throw std::runtime_error("the slice copy is not current");
                    }
                }
                for (const char* state : {"cold", "warm"}) {
                    const Read r = readSlice(volume, axis);
                    std::printf("%-10s %-7s %-5s %12" PRIu64 " %14" PRIu64 " %8.2f %10.2f\n",
                                axis == 'i'   ? "inline"
                                : axis == 'x' ? "crossline"
                                              : "time",
                                fromCopy ? "copy" : "volume", state, r.sliceBytes, r.bytes,
                                static_cast<double>(r.bytes) / static_cast<double>(r.sliceBytes),
                                r.ms);
                }
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slice_bench: %s\n", e.what());
        status = 1;
    }
    std::error_code error;
    fs::remove_all(dir, error);
    return status;
}
