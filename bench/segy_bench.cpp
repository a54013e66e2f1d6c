// Throughput of the SEG-Y reader against its floors: scanning the trace headers, decoding every
// trace of a large IBM file, decoding an in-memory buffer, and memcpy of the same bytes.
//
// The file comes from SEISVIEW_BENCH_SEGY. Without it a synthetic IBM survey is written into
// SEISVIEW_BENCH_DIR (default: the temporary directory) and removed at exit; its shape is
// SEISVIEW_BENCH_SHAPE, "INLINESxCROSSLINESxSAMPLES" (default 400x400x1000, about 680 MB).
// Every benchmark reports bytes per second; the whole-file ones count the whole file's size.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "seisview/segy/Geometry.h"
#include "seisview/segy/SampleFormat.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/segy/Synthetic.h"

namespace {

using seisview::segy::SegyFile;

struct BenchFile {
    std::string path;
    bool generated = false;
    std::uint64_t bytes = 0;
    std::int64_t traces = 0;
    std::int64_t samples = 0;
    std::string format;
};

BenchFile gFile;

const char* envOr(const char* name, const char* fallback) {
    const char* value = std::getenv(name);
    return value != nullptr && *value != '\0' ? value : fallback;
}

seisview::segy::SyntheticSpec specFromShape(const std::string& shape) {
    seisview::segy::SyntheticSpec spec;
    char x1 = 0;
    char x2 = 0;
    std::istringstream in(shape);
    if (!(in >> spec.inlines >> x1 >> spec.crosslines >> x2 >> spec.samples) || x1 != 'x' ||
        x2 != 'x' || spec.inlines < 1 || spec.crosslines < 1 || spec.samples < 1) {
        throw std::runtime_error("SEISVIEW_BENCH_SHAPE must look like 400x400x1000, not '" + shape +
                                 "'");
    }
    spec.format = seisview::segy::SampleFormat::Ibm32;
    return spec;
}

void prepareFile() {
    if (const char* given = std::getenv("SEISVIEW_BENCH_SEGY"); given != nullptr && *given) {
        gFile.path = given;
    } else {
        const auto spec = specFromShape(envOr("SEISVIEW_BENCH_SHAPE", "400x400x1000"));
        const char* dirEnv = std::getenv("SEISVIEW_BENCH_DIR");
        const std::filesystem::path dir = dirEnv != nullptr && *dirEnv != '\0'
                                              ? std::filesystem::path(dirEnv)
                                              : std::filesystem::temp_directory_path();
        gFile.path =
            (dir / ("seisview_segy_bench_" + std::to_string(::getpid()) + ".sgy")).string();
        std::fprintf(stderr, "segy_bench: writing %lldx%lldx%lld IBM survey to %s\n",
                     static_cast<long long>(spec.inlines), static_cast<long long>(spec.crosslines),
                     static_cast<long long>(spec.samples), gFile.path.c_str());
        seisview::segy::writeSyntheticSurvey(gFile.path, spec);
        gFile.generated = true;
    }
    const SegyFile file(gFile.path);
    gFile.bytes = file.fileSize();
    gFile.traces = file.traceCount();
    gFile.samples = file.samplesPerTrace();
    gFile.format = seisview::segy::sampleFormatName(file.format());
    benchmark::AddCustomContext("segy_file", gFile.path);
    benchmark::AddCustomContext("segy_bytes", std::to_string(gFile.bytes));
    benchmark::AddCustomContext("segy_traces", std::to_string(gFile.traces));
    benchmark::AddCustomContext("segy_samples", std::to_string(gFile.samples));
    benchmark::AddCustomContext("segy_format", gFile.format);
}

void setFileCounters(benchmark::State& state) {
    const auto iterations = static_cast<double>(state.iterations());
    state.SetBytesProcessed(static_cast<std::int64_t>(gFile.bytes) * state.iterations());
    state.counters["traces_per_second"] = benchmark::Counter(
        static_cast<double>(gFile.traces) * iterations, benchmark::Counter::kIsRate);
    state.counters["file_bytes"] = static_cast<double>(gFile.bytes);
    state.SetLabel(gFile.format);
}

// Open + geometry: the trace headers only, read through the map.
void BM_Scan(benchmark::State& state) {
    for (auto _ : state) {
        const SegyFile file(gFile.path);
        const seisview::segy::Geometry geometry = seisview::segy::inferGeometry(file);
        benchmark::DoNotOptimize(geometry.traceIndexGrid.data());
        if (geometry.traceCount != gFile.traces) {
            state.SkipWithError("geometry saw a different trace count");
            break;
        }
    }
    setFileCounters(state);
}

template <typename PerTrace>
void everyTrace(const SegyFile& file, PerTrace perTrace) {
    const std::int64_t n = file.traceCount();
    for (std::int64_t t = 0; t < n; ++t) {
        perTrace(t);
    }
}

// Runs `pass` over a file opened in each iteration (range(0) == 0: the map's page faults are
// timed, as in a real conversion), or over one map opened and walked once before timing starts
// (range(0) == 1: no page faults, only reading mapped memory).
template <typename Pass>
void wholeFile(benchmark::State& state, Pass pass) {
    std::optional<SegyFile> kept;
    if (state.range(0) != 0) {
        kept.emplace(gFile.path);
        pass(*kept);
    }
    for (auto _ : state) {
        if (kept) {
            pass(*kept);
        } else {
            const SegyFile file(gFile.path);
            file.map().adviseSequential();
            pass(file);
        }
    }
    setFileCounters(state);
}

// Every trace decoded to float into one reused trace buffer.
void BM_DecodeIbm(benchmark::State& state) {
    std::vector<float> trace(static_cast<std::size_t>(gFile.samples));
    std::uint64_t flagged = 0;
    wholeFile(state, [&](const SegyFile& file) {
        everyTrace(file, [&](std::int64_t t) {
            const auto stats = file.readTrace(t, trace.data());
            flagged += stats.overflowed + stats.underflowed;
            benchmark::DoNotOptimize(trace.data());
            benchmark::ClobberMemory();
        });
    });
    // Over every pass, the untimed one included; non-zero means the exact fallback was taken.
    state.counters["flagged_samples"] = static_cast<double>(flagged);
}

// The copy floor of BM_DecodeIbm: the same sample bytes copied into one reused trace buffer.
void BM_Memcpy(benchmark::State& state) {
    const std::size_t sampleBytes =
        static_cast<std::size_t>(gFile.samples) * static_cast<std::size_t>(sizeof(float));
    std::vector<std::uint8_t> trace(sampleBytes);
    wholeFile(state, [&](const SegyFile& file) {
        const std::size_t bytes = static_cast<std::size_t>(file.samplesPerTrace()) *
                                  seisview::segy::bytesPerSample(file.format());
        everyTrace(file, [&](std::int64_t t) {
            std::memcpy(trace.data(), file.traceSamples(t), std::min(bytes, sampleBytes));
            benchmark::DoNotOptimize(trace.data());
            benchmark::ClobberMemory();
        });
    });
}

// The read(2) floors, for comparison with the map: the file read with pread in chunks of
// kTracesPerRead whole traces into one reused buffer, copied only (BM_Pread) or with every trace
// decoded from that buffer (BM_DecodeIbmPread, a what-if for a reader that does not map).
constexpr std::int64_t kTracesPerRead = 256;

class Descriptor {
  public:
    explicit Descriptor(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY)) {}
    ~Descriptor() {
        if (fd_ >= 0) {
            ::close(fd_);
        }
    }
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    int get() const { return fd_; }

  private:
    int fd_;
};

template <typename PerChunk>
bool preadTraces(benchmark::State& state, const SegyFile& layout, PerChunk perChunk) {
    const Descriptor fd(gFile.path);
    if (fd.get() < 0) {
        state.SkipWithError("cannot open the file");
        return false;
    }
    const std::size_t stride = layout.traceStride();
    std::vector<std::uint8_t> chunk(stride * kTracesPerRead);
    for (std::int64_t first = 0; first < layout.traceCount(); first += kTracesPerRead) {
        const std::int64_t n = std::min(kTracesPerRead, layout.traceCount() - first);
        const std::size_t want = stride * static_cast<std::size_t>(n);
        std::size_t got = 0;
        while (got < want) {
            const ::ssize_t r = ::pread(fd.get(), chunk.data() + got, want - got,
                                        static_cast<::off_t>(layout.traceOffset(first) + got));
            if (r <= 0) {
                state.SkipWithError("pread failed");
                return false;
            }
            got += static_cast<std::size_t>(r);
        }
        perChunk(chunk.data(), n);
    }
    return true;
}

void BM_Pread(benchmark::State& state) {
    const SegyFile layout(gFile.path);
    for (auto _ : state) {
        if (!preadTraces(state, layout, [](const std::uint8_t* chunk, std::int64_t) {
                benchmark::DoNotOptimize(chunk);
                benchmark::ClobberMemory();
            })) {
            break;
        }
    }
    setFileCounters(state);
}

void BM_DecodeIbmPread(benchmark::State& state) {
    const SegyFile layout(gFile.path);
    const auto samples = static_cast<std::size_t>(layout.samplesPerTrace());
    const std::size_t headerBytes = seisview::segy::kTraceHeaderBytes *
                                    static_cast<std::size_t>(1 + layout.extraTraceHeaders());
    std::vector<float> trace(samples);
    for (auto _ : state) {
        if (!preadTraces(state, layout, [&](const std::uint8_t* chunk, std::int64_t n) {
                for (std::int64_t t = 0; t < n; ++t) {
                    const std::uint8_t* p =
                        chunk + static_cast<std::size_t>(t) * layout.traceStride() + headerBytes;
                    seisview::segy::decodeSamples(p, samples, layout.format(), layout.endian(),
                                                  trace.data());
                    benchmark::DoNotOptimize(trace.data());
                    benchmark::ClobberMemory();
                }
            })) {
            break;
        }
    }
    setFileCounters(state);
}

// Big-endian IBM words of synthetic traces, `bytes` long (a whole number of words).
std::vector<std::uint8_t> ibmBuffer(std::size_t bytes) {
    seisview::segy::SyntheticSpec spec;
    spec.samples = 1000;
    const seisview::segy::SyntheticModel model(spec);
    const std::size_t words = bytes / 4;
    std::vector<float> values(words);
    std::vector<float> trace(static_cast<std::size_t>(spec.samples));
    for (std::size_t done = 0, k = 0; done < words; ++k) {
        model.trace(static_cast<std::int64_t>(k / 100 % 100), static_cast<std::int64_t>(k % 100),
                    trace.data());
        const std::size_t n = std::min(trace.size(), words - done);
        std::copy_n(trace.begin(), n, values.begin() + static_cast<std::ptrdiff_t>(done));
        done += n;
    }
    std::vector<std::uint8_t> ibm(words * 4);
    seisview::segy::encodeSamples(values.data(), words, seisview::segy::SampleFormat::Ibm32,
                                  seisview::segy::Endian::Big, ibm.data());
    return ibm;
}

// Pure decoder speed: an in-memory buffer of IBM words (range(0) bytes), no page faults.
void BM_DecodeIbmInCache(benchmark::State& state) {
    const auto ibm = ibmBuffer(static_cast<std::size_t>(state.range(0)));
    const std::size_t words = ibm.size() / 4;
    std::vector<float> out(words);
    for (auto _ : state) {
        const auto stats =
            seisview::segy::decodeSamples(ibm.data(), words, seisview::segy::SampleFormat::Ibm32,
                                          seisview::segy::Endian::Big, out.data());
        benchmark::DoNotOptimize(stats);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(ibm.size()) * state.iterations());
}

// The copy floor of BM_DecodeIbmInCache.
void BM_MemcpyInCache(benchmark::State& state) {
    const auto bytes = static_cast<std::size_t>(state.range(0));
    std::vector<std::uint8_t> src(bytes, 0x42);
    std::vector<std::uint8_t> dst(bytes);
    for (auto _ : state) {
        std::memcpy(dst.data(), src.data(), bytes);
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}

constexpr std::int64_t kInCacheBytes = 8 << 20;
constexpr std::int64_t kL2Bytes = 64 << 10;

// Whole-file benchmarks: one pass per iteration, best of three repetitions (the runner script
// takes the best repetition, as it does for cat and segyio).
BENCHMARK(BM_Scan)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5)->Repetitions(3);
BENCHMARK(BM_DecodeIbm)
    ->ArgName("keep_map")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_Memcpy)
    ->ArgName("keep_map")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_Pread)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(3);
BENCHMARK(BM_DecodeIbmPread)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_DecodeIbmInCache)
    ->Arg(kInCacheBytes)
    ->Arg(kL2Bytes)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3);
BENCHMARK(BM_MemcpyInCache)
    ->Arg(kInCacheBytes)
    ->Arg(kL2Bytes)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3);

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    try {
        prepareFile();
    } catch (const std::exception& error) {
        std::fprintf(stderr, "segy_bench: %s\n", error.what());
        if (gFile.generated) {
            std::error_code ignored;
            std::filesystem::remove(gFile.path, ignored);
        }
        return 1;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (gFile.generated) {
        std::error_code ignored;
        std::filesystem::remove(gFile.path, ignored);
    }
    return 0;
}
