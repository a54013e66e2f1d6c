// The derived caches' checksum (src/render/CacheFile.h) against memcpy of the same bytes: what
// verifying a cache adds to reading it. A quantised copy is hashed in the reader's 16 MiB
// pieces; a min-max grid whole.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "CacheFile.h"

namespace {

std::vector<char> bytes(std::size_t size) {
    std::vector<char> data(size);
    std::uint32_t x = 1;
    for (char& c : data) {
        x = x * 1664525u + 1013904223u;
        c = static_cast<char>(x >> 24);
    }
    return data;
}

void BM_ChecksumInPieces(benchmark::State& state) {
    const auto size = static_cast<std::size_t>(state.range(0));
    const std::vector<char> data = bytes(size);
    constexpr std::size_t kPiece = std::size_t{16} << 20;
    for (auto _ : state) {
        seisview::render::detail::Checksum sum;
        for (std::size_t at = 0; at < size; at += kPiece) {
            sum.add(data.data() + at, std::min(kPiece, size - at));
        }
        benchmark::DoNotOptimize(sum.value());
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
}

void BM_Memcpy(benchmark::State& state) {
    const auto size = static_cast<std::size_t>(state.range(0));
    const std::vector<char> data = bytes(size);
    std::vector<char> copy(size);
    for (auto _ : state) {
        std::memcpy(copy.data(), data.data(), size);
        benchmark::DoNotOptimize(copy.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
}

}  // namespace

// 256 KiB: a grid in cache; 512 MiB: a quantised copy from memory.
BENCHMARK(BM_ChecksumInPieces)->Arg(256 << 10)->Arg(512 << 20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Memcpy)->Arg(256 << 10)->Arg(512 << 20)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
