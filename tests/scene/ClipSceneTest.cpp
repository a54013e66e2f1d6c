// The scene's amplitude clip: the default range and every preset's clip percentile follow the
// work area's histogram at any percentile, for work areas made before histograms were kept too.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "SceneTestSupport.h"
#include "TestSupport.h"
#include "seisview/scene/Scene.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/workarea/AmplitudeHistogram.h"
#include "seisview/workarea/Converter.h"

namespace seisview::scene {
namespace {

namespace fs = std::filesystem;

// The magnitude below which `percent` of the finite samples of the present traces lie, from
// the samples sorted.
double exactClip(const volume::OpenWorkArea& area, double percent) {
    const volume::Dims& d = area.volume.dims();
    std::vector<double> magnitudes;
    for (std::size_t t = 0; t < area.traceMask.size(); ++t) {
        for (std::int64_t s = 0; area.traceMask[t] != 0 && s < d.samples; ++s) {
            const float v =
                area.volume
                    .data()[t * static_cast<std::size_t>(d.samples) + static_cast<std::size_t>(s)];
            if (std::isfinite(v)) {
                magnitudes.push_back(std::fabs(v));
            }
        }
    }
    std::sort(magnitudes.begin(), magnitudes.end());
    const double rank = percent / 100.0 * static_cast<double>(magnitudes.size());
    return magnitudes[static_cast<std::size_t>(std::max(std::ceil(rank), 1.0)) - 1];
}

void expectClipAt(const AmplitudeRange& range, double exact) {
    EXPECT_NEAR(range.high, exact, exact * workarea::AmplitudeHistogram::kResolution);
    EXPECT_EQ(range.low, -range.high);
}

TEST(SceneClip, TheDefaultRangeIsTheDefaultPercentileOfTheMagnitudes) {
    const volume::OpenWorkArea area = test::syntheticWorkArea();
    const Scene scene(area);
    expectClipAt(scene.amplitudeRange(), exactClip(area, kDefaultClipPercentile));
    // The slices start there.
    const SliceId il = *scene.primarySlice(SliceAxis::InLine);
    EXPECT_EQ(scene.sliceColorMap(il).range.high, scene.amplitudeRange().high);
    EXPECT_EQ(TransferPreset().clipPercentile, kDefaultClipPercentile);
}

TEST(SceneClip, APresetsClipPercentileIsAnyPercentile) {
    const volume::OpenWorkArea area = test::syntheticWorkArea();
    Scene scene(area);
    TransferPreset preset = *builtInPreset("seismic-strong");
    for (double p : {60.0, 97.3, 99.0, 99.95}) {
        preset.clipPercentile = p;
        const ColorMap map = scene.volumeColorMap(preset);
        expectClipAt(map.range, exactClip(area, p));
        // The volume's transfer function spans the clip.
        scene.setTransferPreset(preset);
        const auto& points = scene.transferFunction().color.points();
        ASSERT_FALSE(points.empty());
        EXPECT_DOUBLE_EQ(points.front().x, map.range.low) << p;
        EXPECT_DOUBLE_EQ(points.back().x, map.range.high) << p;
    }
    // Different percentiles, different clips: none falls back to the largest magnitude.
    preset.clipPercentile = 97.3;
    const double at973 = scene.volumeColorMap(preset).range.high;
    preset.clipPercentile = 99.0;
    EXPECT_LT(at973, scene.volumeColorMap(preset).range.high);
}

TEST(SceneClip, AWorkAreaWithoutAHistogramStillClipsAt97_3) {
    test::TempDir dir;
    segy::SyntheticSpec spec;
    spec.inlines = 14;
    spec.crosslines = 11;
    spec.samples = 120;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    workarea::convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string());
    // As seisview wrote work areas before: no histogram file, none named.
    fs::remove(dir / "wa" / workarea::kHistogramName);
    const fs::path manifestPath = dir / "wa" / "workarea.json";
    nlohmann::ordered_json manifest;
    std::ifstream(manifestPath) >> manifest;
    manifest["statistics"].erase("histogram");
    std::ofstream(manifestPath) << manifest.dump(2) << "\n";

    const volume::OpenWorkArea area = volume::openWorkArea((dir / "wa").string());
    ASSERT_TRUE(area.manifest.statistics.histogramPath.empty());
    const Scene scene(area);
    TransferPreset preset;
    preset.clipPercentile = 97.3;
    expectClipAt(scene.volumeColorMap(preset).range, exactClip(area, 97.3));
    expectClipAt(scene.amplitudeRange(), exactClip(area, kDefaultClipPercentile));
    EXPECT_EQ(scene.amplitudeHistogram().count(), area.manifest.statistics.samples);
}

}  // namespace
}  // namespace seisview::scene
