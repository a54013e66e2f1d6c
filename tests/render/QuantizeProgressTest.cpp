// The quantised copy's progress callback and its cancel, alone and through the ray caster.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/RayCaster.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render {
namespace {

// 3 x 2^20 samples and a bit: four chunks a pass, eight reports in all.
volume::Volume rampVolume() {
    const volume::Dims dims{128, 128, 193};
    std::vector<float> samples(dims.count());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i] = static_cast<float>(i % 1000) - 500.0f;
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

TEST(QuantizeProgress, ReportsEachChunkOfBothPassesUpToOne) {
    const volume::Volume volume = rampVolume();
    ThreadPool pool(2);
    std::vector<double> heard;
    const QuantizedVolume withProgress(volume, 16, &pool, [&heard](double fraction) {
        heard.push_back(fraction);  // never two at once: no lock needed here
        return true;
    });
    ASSERT_EQ(heard.size(), 8u);
    EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end()));
    EXPECT_DOUBLE_EQ(heard.back(), 1.0);
    // The same codes as without a callback.
    const QuantizedVolume plain(volume, 16, &pool);
    EXPECT_TRUE(std::equal(plain.codes16(), plain.codes16() + volume.dims().count(),
                           withProgress.codes16()));
}

TEST(QuantizeProgress, FalseStopsTheCopyAndTheRayCasterKeepsNone) {
    const volume::Volume volume = rampVolume();
    int calls = 0;
    const auto cancelAtThird = [&calls](double) { return ++calls < 3; };
    ThreadPool pool(2);
    EXPECT_THROW(QuantizedVolume(volume, 8, &pool, cancelAtThird), QuantizationCancelled);
    // Chunks already handed out may finish, none is started after the cancel.
    EXPECT_GE(calls, 3);
    EXPECT_LT(calls, 8);

    RayCaster caster(volume, Placement{}, 2);
    calls = 0;
    EXPECT_THROW(caster.prepare(Quantization::Bits16, 8, cancelAtThird), QuantizationCancelled);
    // Not kept half made: the next use makes it whole, and it renders.
    const QuantizedVolume& codes = caster.quantized(16);
    const QuantizedVolume reference(volume, 16, &pool);
    EXPECT_TRUE(std::equal(reference.codes16(), reference.codes16() + volume.dims().count(),
                           codes.codes16()));
    caster.prepare(Quantization::Bits16, 8);
    Camera camera;
    camera.position = {64.0, 64.0, 600.0};
    camera.focalPoint = {64.0, 64.0, 96.0};
    TransferFunction transfer;
    transfer.color.addPoint(-500.0, 1.0, 1.0, 1.0);
    transfer.opacity.addPoint(-500.0, 0.5);
    const Image image = caster.render(camera, transfer, 8, 8);
    EXPECT_EQ(image.width, 8);
}

}  // namespace
}  // namespace seisview::render
