// The ray caster's inner loop alone (src/render/RayRun.h): samples per second of the portable
// and the vector runs (AVX2, AVX-512) along long oblique rays through a 64^3 volume of random
// codes, with weak opacities so that no ray ends early. What a frame costs beyond this is the ray
// set-up, the leaps and the tiles.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "RayRun.h"
#include "seisview/render/RayCaster.h"

namespace {

using seisview::render::detail::RunInputs;

struct RunFixture {
    static constexpr std::int64_t kSize = 64;
    std::vector<std::uint16_t> codes;
    std::vector<std::array<float, 4>> table;
    RunInputs in;

    RunFixture() {
        std::mt19937 random(1);
        std::uniform_int_distribution<int> code(1, 65535);
        codes.resize(kSize * kSize * kSize + seisview::render::detail::kCodePadding);
        for (auto& c : codes) {
            c = static_cast<std::uint16_t>(code(random));
        }
        table.resize(4098);
        for (std::size_t i = 0; i < table.size(); ++i) {
            const float a = 1e-6f * static_cast<float>(i % 7);
            table[i] = {a, a, a, a};
        }
        in.codes = codes.data();
        in.bits = 16;
        for (int a = 0; a < 3; ++a) {
            in.last[a] = kSize - 1;
            in.maxIndex[a] = kSize - 2;
        }
        in.strideY = kSize;
        in.strideZ = kSize * kSize;
        in.cornerY = kSize;
        in.cornerZ = kSize * kSize;
        in.table = table.data();
        in.tableShift = 4;
        in.threshold = 0.99f;
    }
};

template <seisview::render::detail::RunKind Kind>
void BM_RayRun(benchmark::State& state) {
    if (!seisview::render::detail::runAvailable(Kind)) {
        state.SkipWithError("this CPU lacks this version of the run");
        return;
    }
    RunFixture f;
    std::int64_t samples = 0;
    std::uint64_t ray = 0;
    for (auto _ : state) {
        // A diagonal ray from a different corner each time: 100 samples of 0.5 voxel.
        const double offset = static_cast<double>(ray++ % 16);
        f.in.start[0] = 2.0 + offset;
        f.in.start[1] = 3.0 + 0.5 * offset;
        f.in.start[2] = 1.0;
        f.in.step[0] = 0.25;
        f.in.step[1] = 0.2;
        f.in.step[2] = 0.35;
        float color[4] = {0.0f, 0.0f, 0.0f, 1.0f};  // transmittance 1
        const std::int64_t end = seisview::render::detail::compositeRun(Kind, f.in, 0, 160, color);
        benchmark::DoNotOptimize(color);
        samples += end;
    }
    state.counters["samples/s"] =
        benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
using seisview::render::detail::RunKind;
BENCHMARK(BM_RayRun<RunKind::Portable>)->Name("RayRun/portable");
BENCHMARK(BM_RayRun<RunKind::Avx2>)->Name("RayRun/avx2");
BENCHMARK(BM_RayRun<RunKind::Avx512>)->Name("RayRun/avx512");

// What a frame costs beyond its samples: 512^2 rays through a 256^3 volume whose every block is
// transparent, so that each ray is set up, enters the box and leaps to its exit.
void BM_EmptyFrame(benchmark::State& state) {
    using namespace seisview;
    const volume::Dims dims{256, 256, 256};
    std::vector<float> samples(dims.count());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i] = static_cast<float>((i * 2654435761u) % 1000) / 1000.0f;
    }
    render::RayCaster caster(volume::Volume::fromSamples(dims, std::move(samples)), {});
    render::TransferFunction transfer;
    transfer.color.addPoint(0.0, 1.0, 1.0, 1.0);
    transfer.opacity.addPoint(0.0, 0.0);
    transfer.opacity.addPoint(2.0, 0.0);
    transfer.opacity.addPoint(3.0, 1.0);  // above every sample: nothing shows
    render::Camera camera;
    camera.focalPoint = {127.5, 127.5, 127.5};
    camera.position = {-250.0, -420.0, 480.0};
    camera.viewUp = {0.0, 0.0, 1.0};
    render::RenderReport report;
    for (auto _ : state) {
        report = {};
        benchmark::DoNotOptimize(caster.render(camera, transfer, 512, 512, {}, nullptr, &report));
    }
    state.counters["rays hit"] = static_cast<double>(report.raysHit);
    state.counters["leaps/ray"] =
        static_cast<double>(report.blocksLeapt) / static_cast<double>(report.raysHit);
}
BENCHMARK(BM_EmptyFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
