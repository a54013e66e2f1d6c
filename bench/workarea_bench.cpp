// What opening a work area and drawing its first slices read: the volume file is dropped from the
// page cache, then the program opens the work area and takes one inline, one crossline and one
// time slice (and a second time slice), and after each step prints the time it took, the
// process's resident memory (VmRSS) and how much of the volume file is in the page cache
// (mincore over the volume's map) and mapped into this process (Rss of the map in
// /proc/self/smaps).
//
//   workarea_bench WORKAREA [--inline I] [--crossline J] [--sample K] [--no-evict]
//                  [--advise-time-slice normal|sequential|willneed]
//
// The indices default to the middle of each axis. The library maps the volume with MADV_RANDOM
// (no readahead: a slice reads only its own pages); --advise-time-slice is a what-if that gives
// the whole map that advice just before the first time slice (inside its timing), as a time slice
// routine could do, since such a slice touches every page anyway. Every slice's values are summed,
// so that every value is read. A plain program, not Google Benchmark: each step is one cold,
// first-time event. Run by bench/run_workarea_bench.sh, never by ctest.

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/volume/Volume.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Manifest.h"

namespace {

using Clock = std::chrono::steady_clock;

const std::uint64_t kPage = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));

double mib(std::uint64_t bytes) {
    return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

// VmRSS of this process, in bytes.
std::uint64_t residentMemory() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmRSS:", 0) == 0) {
            return std::strtoull(line.c_str() + 6, nullptr, 10) * 1024;
        }
    }
    return 0;
}

// Pages of [address, address + size) that are in the page cache (file-backed map: resident
// whether or not this process touched them).
std::uint64_t residentPages(const void* address, std::uint64_t size) {
    const auto start = reinterpret_cast<std::uintptr_t>(address) & ~(kPage - 1);
    const std::uint64_t length = reinterpret_cast<std::uintptr_t>(address) + size - start;
    std::vector<unsigned char> vector((length + kPage - 1) / kPage);
    if (::mincore(reinterpret_cast<void*>(start), length, vector.data()) != 0) {
        throw std::runtime_error(std::string("mincore: ") + std::strerror(errno));
    }
    std::uint64_t resident = 0;
    for (const unsigned char v : vector) {
        resident += v & 1u;
    }
    return resident;
}

// Rss of the map that contains `address`, from /proc/self/smaps, in bytes: the pages of the
// volume that this process has mapped (touched, or mapped by fault-around).
std::uint64_t mappedRss(const void* address) {
    const auto target = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t from = 0;
        std::uintptr_t to = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> from >> dash >> to && dash == '-' &&
            line.find(':') > line.find(' ')) {
            inside = from <= target && target < to;
            continue;
        }
        if (inside && line.rfind("Rss:", 0) == 0) {
            return std::strtoull(line.c_str() + 4, nullptr, 10) * 1024;
        }
    }
    return 0;
}

// Drops the file's pages from the page cache (they are clean: the converter fsynced them).
void evict(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    }
    const int error = ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
    if (error != 0) {
        throw std::runtime_error(path + ": posix_fadvise: " + std::strerror(error));
    }
}

// Pages of the file in the page cache, through a map of it that this function never touches.
std::uint64_t residentPagesOfFile(const std::string& path, std::uint64_t size) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    }
    void* address = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    ::close(fd);
    if (address == MAP_FAILED) {
        throw std::runtime_error(path + ": cannot map: " + std::strerror(errno));
    }
    const std::uint64_t resident = residentPages(address, size);
    ::munmap(address, size);
    return resident;
}

struct Row {
    std::string step;
    double milliseconds = 0.0;
    std::uint64_t bytesNeeded = 0;  // the slice's own values, in the volume file
    std::uint64_t vmRss = 0;
    std::uint64_t cachedPages = 0;
    std::uint64_t mapRss = 0;
};

double sum(const float* values, std::size_t count) {
    double total = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
        total += values[i];
    }
    return total;
}

std::int64_t parseIndex(const char* text, const char* what) {
    char* end = nullptr;
    const long long value = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0' || value < 0) {
        throw std::runtime_error(std::string(what) + " must be an index >= 0, not '" + text + "'");
    }
    return value;
}

std::string adviceName(const std::string& advice) {
    return advice == "normal"       ? "MADV_NORMAL"
           : advice == "sequential" ? "MADV_SEQUENTIAL"
                                    : "MADV_WILLNEED";
}

constexpr const char* kUsage =
    "usage: workarea_bench WORKAREA [--inline I] [--crossline J] [--sample K] [--no-evict]\n"
    "                      [--advise-time-slice normal|sequential|willneed]\n";

int run(int argc, char** argv) {
    std::string folder;
    std::int64_t inlineIndex = -1;
    std::int64_t crosslineIndex = -1;
    std::int64_t sampleIndex = -1;
    bool drop = true;
    std::string advice;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--inline" && a + 1 < argc) {
            inlineIndex = parseIndex(argv[++a], "--inline");
        } else if (arg == "--crossline" && a + 1 < argc) {
            crosslineIndex = parseIndex(argv[++a], "--crossline");
        } else if (arg == "--sample" && a + 1 < argc) {
            sampleIndex = parseIndex(argv[++a], "--sample");
        } else if (arg == "--advise-time-slice" && a + 1 < argc) {
            advice = argv[++a];
            if (advice != "normal" && advice != "sequential" && advice != "willneed") {
                throw std::runtime_error(
                    "--advise-time-slice takes normal, sequential or willneed");
            }
        } else if (arg == "--no-evict") {
            drop = false;
        } else if (folder.empty() && arg.rfind("--", 0) != 0) {
            folder = arg;
        } else {
            std::fputs(kUsage, stderr);
            return 2;
        }
    }
    if (folder.empty()) {
        std::fputs(kUsage, stderr);
        return 2;
    }

    const seisview::workarea::Manifest manifest = seisview::workarea::readManifest(folder);
    const std::string volumePath = (std::filesystem::path(folder) / manifest.volume.path).string();
    const std::uint64_t fileBytes = std::filesystem::file_size(volumePath);
    const std::uint64_t filePages = (fileBytes + kPage - 1) / kPage;
    const std::int64_t ns = manifest.samples.count;
    const std::int64_t nxl = manifest.crosslines.count;
    const std::int64_t nil = manifest.inlines.count;
    inlineIndex = inlineIndex < 0 ? nil / 2 : inlineIndex;
    crosslineIndex = crosslineIndex < 0 ? nxl / 2 : crosslineIndex;
    sampleIndex = sampleIndex < 0 ? ns / 2 : sampleIndex;

    std::printf("work area: %s\n", folder.c_str());
    std::printf("volume:    %s, %" PRIu64 " bytes (%.1f MiB, %" PRIu64 " pages of %" PRIu64
                " bytes)\n",
                volumePath.c_str(), fileBytes, mib(fileBytes), filePages, kPage);
    std::printf("shape:     %" PRId64 " inlines x %" PRId64 " crosslines x %" PRId64
                " samples (a trace is %" PRId64 " bytes)\n",
                nil, nxl, ns, ns * 4);
    std::printf("advice:    %s\n", advice.empty()
                                       ? "none (the library's MADV_RANDOM)"
                                       : (adviceName(advice) + " before the time slice").c_str());
    std::printf("slices:    inline index %" PRId64 ", crossline index %" PRId64
                ", sample index %" PRId64 "\n",
                inlineIndex, crosslineIndex, sampleIndex);

    const std::uint64_t before = residentPagesOfFile(volumePath, fileBytes);
    if (drop) {
        evict(volumePath);
    }
    const std::uint64_t after = residentPagesOfFile(volumePath, fileBytes);
    std::printf("page cache: %" PRIu64 " of %" PRIu64
                " pages of the volume resident before, %" PRIu64 " after %s\n",
                before, filePages, after,
                drop ? "posix_fadvise(POSIX_FADV_DONTNEED)" : "(--no-evict)");
    if (drop && after * 100 > filePages) {
        std::fprintf(stderr,
                     "workarea_bench: %" PRIu64
                     " pages (more than 1%%) are still resident after "
                     "the eviction (dirty, or mapped by another process?)\n",
                     after);
    }

    std::vector<Row> rows;
    const std::uint64_t startRss = residentMemory();
    rows.push_back({"start (manifest read, volume evicted)", 0.0, 0, startRss, after, 0});

    auto t0 = Clock::now();
    const seisview::volume::OpenWorkArea area = seisview::volume::openWorkArea(folder);
    auto t1 = Clock::now();
    const seisview::volume::Volume& v = area.volume;
    const char* mapStart = reinterpret_cast<const char*>(v.data()) - manifest.volume.offset;
    const std::uint64_t mapBytes = manifest.volume.offset + v.dims().count() * sizeof(float);
    const auto record = [&](const std::string& step, Clock::time_point from, Clock::time_point to,
                            std::uint64_t needed) {
        rows.push_back({step, std::chrono::duration<double, std::milli>(to - from).count(), needed,
                        residentMemory(), residentPages(mapStart, mapBytes), mappedRss(mapStart)});
    };
    record("openWorkArea", t0, t1, 0);

    double check = 0.0;
    t0 = Clock::now();
    const float* inlineValues = v.inlineSlice(inlineIndex);
    check += sum(inlineValues, static_cast<std::size_t>(nxl * ns));
    t1 = Clock::now();
    record("first inline slice (zero-copy, all values summed)", t0, t1,
           static_cast<std::uint64_t>(nxl * ns) * 4);

    t0 = Clock::now();
    const std::vector<float> crossline = v.crosslineSlice(crosslineIndex);
    check += sum(crossline.data(), crossline.size());
    t1 = Clock::now();
    record("first crossline slice (copied)", t0, t1, static_cast<std::uint64_t>(nil * ns) * 4);

    t0 = Clock::now();
    if (!advice.empty()) {
        const int flag = advice == "normal"       ? MADV_NORMAL
                         : advice == "sequential" ? MADV_SEQUENTIAL
                                                  : MADV_WILLNEED;
        // The map is the library's; advice changes no data. mapStart is page aligned (offset 0).
        if (::madvise(const_cast<char*>(mapStart), mapBytes, flag) != 0) {
            throw std::runtime_error(std::string("madvise: ") + std::strerror(errno));
        }
    }
    const std::vector<float> time = v.timeSlice(sampleIndex);
    check += sum(time.data(), time.size());
    t1 = Clock::now();
    record(advice.empty() ? std::string("first time slice (copied)")
                          : "first time slice (copied), after " + adviceName(advice) + " (what-if)",
           t0, t1, static_cast<std::uint64_t>(nil * nxl) * 4);

    const std::int64_t otherSample = (sampleIndex + ns / 4) % ns;
    t0 = Clock::now();
    const std::vector<float> time2 = v.timeSlice(otherSample);
    check += sum(time2.data(), time2.size());
    t1 = Clock::now();
    record("second time slice (sample " + std::to_string(otherSample) + ", pages now cached)", t0,
           t1, static_cast<std::uint64_t>(nil * nxl) * 4);

    std::printf(
        "\n| Step | ms | slice bytes (MiB) | VmRSS (MiB) | volume in page cache (MiB, %%) | "
        "volume mapped, smaps Rss (MiB) |\n|---|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
        const std::uint64_t cached = r.cachedPages * kPage;
        std::printf("| %s | %.1f | %.2f | %.1f | %.1f (%.1f %%) | %.1f |\n", r.step.c_str(),
                    r.milliseconds, mib(r.bytesNeeded), mib(r.vmRss), mib(cached),
                    100.0 * static_cast<double>(r.cachedPages) / static_cast<double>(filePages),
                    mib(r.mapRss));
    }
    std::printf("\n(sum of all values read: %.6g)\n", check);
    // One line for scripts.
    std::printf("json: {\"volume_bytes\": %" PRIu64 ", \"page_bytes\": %" PRIu64 ", \"steps\": [",
                fileBytes, kPage);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        std::printf("%s{\"step\": \"%s\", \"ms\": %.3f, \"slice_bytes\": %" PRIu64
                    ", \"vm_rss\": %" PRIu64 ", \"cached_bytes\": %" PRIu64
                    ", \"map_rss\": %" PRIu64 "}",
                    i == 0 ? "" : ", ", r.step.c_str(), r.milliseconds, r.bytesNeeded, r.vmRss,
                    r.cachedPages * kPage, r.mapRss);
    }
    std::printf("]}\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "workarea_bench: %s\n", e.what());
        return 1;
    }
}
