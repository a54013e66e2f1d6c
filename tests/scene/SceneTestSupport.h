#pragma once
// What the scene tests share: a small synthetic work area held in memory, an offscreen window
// showing a scene, and golden images compared strictly, with the failing image and a
// difference image written next to the test output.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <functional>
#include <string>

#include "seisview/render/Image.h"
#include "seisview/volume/WorkAreaVolume.h"

class vtkRenderer;

namespace seisview::test {

/// 40 samples (4 ms) x 32 crosslines (300, 301, ...) x 24 inlines (100, 102, ...): layered
/// amplitudes with three blobs off centre (a +1 at sample 30, crossline index 8, inline index 6;
/// a -1 at 10, 22, 16; a small +1 at 20, 26, 4), so that any flip or shift shows. Statistics from
/// AmplitudeTally, as the converter records them.
volume::OpenWorkArea syntheticWorkArea();

/// The synthetic work area placed on the map as a real survey lies: the first trace at
/// (600000, 6000000), inlines 25 m apart along azimuth 30 degrees, crosslines 12.5 m apart at
/// right angles to them, clockwise (as seis synth writes its surveys: a mirror image of the
/// line numbers' plan).
volume::OpenWorkArea rotatedWorkArea();
constexpr double kRotatedInlineBin = 25.0;
constexpr double kRotatedCrosslineBin = 12.5;
constexpr double kRotatedAzimuthDeg = 30.0;

/// The same survey geometry with samples from `value(sample, crossline, inline)`.
volume::OpenWorkArea workAreaOf(
    const std::function<float(std::int64_t, std::int64_t, std::int64_t)>& value);

/// Index of the volume's samples for the synthetic work area.
constexpr std::int64_t kSamples = 40;
constexpr std::int64_t kCrosslines = 32;
constexpr std::int64_t kInlines = 24;

/// Where failing images go: <build>/tests/scene/output.
std::filesystem::path testOutputFolder();

/// Compares an image with tests/scene/golden/NAME.png: every channel within `tolerance`/255
/// (exact rendering is expected on the same Debian packages; 2/255 leaves room for rounding).
/// With SEISVIEW_UPDATE_GOLDEN=1 in the environment the golden is rewritten instead. On failure
/// NAME-actual.png and NAME-difference.png are written to testOutputFolder().
::testing::AssertionResult matchesGolden(const render::Image& image, const std::string& name,
                                         double tolerance = 2.0);

/// The file of golden image NAME (tests/scene/golden/NAME.png).
std::string goldenPath(const std::string& name);

/// Whether the image differs from the golden by more than `tolerance` (never rewrites it): to show
/// that the comparison catches a given mistake.
bool differsFromGolden(const render::Image& image, const std::string& name, double tolerance = 2.0);

/// Writes NAME-actual.png (and NAME-expected.png, NAME-difference.png) for a failing comparison
/// between two rendered images.
void writeFailure(const std::string& name, const render::Image& actual,
                  const render::Image* expected);

/// Mean of RGB over the pixels: something was drawn.
double meanRgb(const render::Image& image);

/// Brightness-weighted centre of the pixels brighter than half the brightest, in pixel indices:
/// where a bright feature shows.
std::array<double, 2> brightCentre(const render::Image& image);

/// Where a world point shows in the renderer's window, in pixel indices (VTK's display
/// coordinates put a pixel's centre at index + 0.5).
std::array<double, 2> displayed(vtkRenderer* renderer, const std::array<double, 3>& world);

}  // namespace seisview::test
