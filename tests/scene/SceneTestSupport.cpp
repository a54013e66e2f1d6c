#include "SceneTestSupport.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include <vtkRenderer.h>

#include "seisview/scene/ImageFiles.h"
#include "seisview/workarea/AmplitudeTally.h"

namespace seisview::test {

volume::OpenWorkArea workAreaOf(
    const std::function<float(std::int64_t, std::int64_t, std::int64_t)>& value) {
    const volume::Dims dims{kSamples, kCrosslines, kInlines};
    std::vector<float> samples(dims.count());
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                samples[(static_cast<std::size_t>(k) * dims.crosslines + j) * dims.samples + i] =
                    value(i, j, k);
            }
        }
    }
    volume::OpenWorkArea w;
    w.path = "synthetic work area";
    w.manifest.inlines = {100, 100 + 2 * (kInlines - 1), 2, kInlines};
    w.manifest.crosslines = {300, 300 + kCrosslines - 1, 1, kCrosslines};
    w.manifest.samples.count = kSamples;
    w.manifest.samples.intervalUs = 4000.0;
    w.manifest.samples.firstMs = 0.0;
    workarea::AmplitudeTally tally;
    tally.add(samples.data(), samples.size());
    w.manifest.statistics = tally.statistics();
    w.traceMask.assign(static_cast<std::size_t>(kInlines * kCrosslines), 1);
    w.traceMask[5 * kCrosslines + 7] = 0;  // one missing trace
    w.volume = volume::Volume::fromSamples(dims, std::move(samples));
    return w;
}

volume::OpenWorkArea syntheticWorkArea() {
    const auto blob = [](double i, double j, double k, double ci, double cj, double ck, double r) {
        const double d2 = (i - ci) * (i - ci) + (j - cj) * (j - cj) + (k - ck) * (k - ck);
        return std::exp(-d2 / (r * r));
    };
    return workAreaOf([&](std::int64_t i, std::int64_t j, std::int64_t k) {
        const double v = 0.25 * std::sin(0.55 * i + 0.08 * j - 0.05 * k) +
                         1.2 * blob(i, j, k, 30, 8, 6, 4.0) - 1.2 * blob(i, j, k, 10, 22, 16, 4.0) +
                         1.2 * blob(i, j, k, 20, 26, 4, 2.0);
        return static_cast<float>(v);
    });
}

volume::OpenWorkArea rotatedWorkArea() {
    volume::OpenWorkArea w = syntheticWorkArea();
    const double a = kRotatedAzimuthDeg * 3.14159265358979323846 / 180.0;
    const auto at = [&](std::int64_t i, std::int64_t j) {
        return std::array<double, 2>{
            600000.0 + i * kRotatedInlineBin * std::sin(a) + j * kRotatedCrosslineBin * std::cos(a),
            6000000.0 + i * kRotatedInlineBin * std::cos(a) -
                j * kRotatedCrosslineBin * std::sin(a)};
    };
    workarea::Coordinates c;
    const workarea::Manifest& m = w.manifest;
    const std::array<std::array<std::int64_t, 2>, 4> corners = {
        {{0, 0}, {0, kCrosslines - 1}, {kInlines - 1, kCrosslines - 1}, {kInlines - 1, 0}}};
    for (std::size_t k = 0; k < 4; ++k) {
        const auto [i, j] = corners[k];
        const auto p = at(i, j);
        c.corners[k] = {m.inlines.first + i * m.inlines.step,
                        m.crosslines.first + j * m.crosslines.step, p[0], p[1]};
    }
    c.rotationDeg = 90.0 + kRotatedAzimuthDeg;
    c.inlineSpacing = kRotatedInlineBin;
    c.crosslineSpacing = kRotatedCrosslineBin;
    w.manifest.coordinates = c;
    w.path = "rotated synthetic work area";
    return w;
}

std::filesystem::path testOutputFolder() {
    const std::filesystem::path folder = std::filesystem::path(SEISVIEW_SCENE_TEST_OUTPUT);
    std::error_code ignored;
    std::filesystem::create_directories(folder, ignored);
    return folder;
}

namespace {

// The image as its PNG holds it: 8-bit channels, opaque.
render::Image asPng(const render::Image& image) {
    render::Image rounded = image;
    for (float& v : rounded.rgba) {
        v = static_cast<float>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)) / 255.0f;
    }
    for (std::size_t i = 3; i < rounded.rgba.size(); i += 4) {
        rounded.rgba[i] = 1.0f;
    }
    return rounded;
}

}  // namespace

void writeFailure(const std::string& name, const render::Image& actual,
                  const render::Image* expected) {
    const std::filesystem::path folder = testOutputFolder();
    scene::writePng(actual, (folder / (name + "-actual.png")).string());
    if (expected != nullptr && expected->width == actual.width &&
        expected->height == actual.height) {
        scene::writePng(*expected, (folder / (name + "-expected.png")).string());
        scene::writePng(scene::differenceImage(actual, *expected),
                        (folder / (name + "-difference.png")).string());
    }
}

std::string goldenPath(const std::string& name) {
    return (std::filesystem::path(SEISVIEW_SCENE_GOLDEN) / (name + ".png")).string();
}

::testing::AssertionResult matchesGolden(const render::Image& image, const std::string& name,
                                         double tolerance) {
    const std::filesystem::path golden = goldenPath(name);
    const char* update = std::getenv("SEISVIEW_UPDATE_GOLDEN");
    if (update != nullptr && std::string(update) == "1") {
        scene::writePng(image, golden.string());
        return ::testing::AssertionSuccess() << "golden " << golden << " rewritten";
    }
    if (!std::filesystem::exists(golden)) {
        writeFailure(name, image, nullptr);
        return ::testing::AssertionFailure()
               << "no golden image " << golden << " (SEISVIEW_UPDATE_GOLDEN=1 makes it)";
    }
    const render::Image expected = scene::readPng(golden.string());
    if (expected.width != image.width || expected.height != image.height) {
        writeFailure(name, image, nullptr);
        return ::testing::AssertionFailure()
               << name << ": " << image.width << "x" << image.height << ", golden "
               << expected.width << "x" << expected.height;
    }
    // The golden is 8-bit: compare the image as the PNG would hold it.
    const render::Image rounded = asPng(image);
    const render::ImageError error = render::compareImages(rounded, expected);
    if (error.maxDifference > tolerance + 1e-6) {
        writeFailure(name, rounded, &expected);
        return ::testing::AssertionFailure()
               << name << " differs from its golden: largest channel difference "
               << error.maxDifference << "/255 (tolerance " << tolerance << "), RMSE " << error.rmse
               << ", " << 100.0 * error.shareOffBy2 << "% of pixels off by more than 2; images in "
               << testOutputFolder();
    }
    return ::testing::AssertionSuccess();
}

bool differsFromGolden(const render::Image& image, const std::string& name, double tolerance) {
    const std::filesystem::path golden = goldenPath(name);
    const render::Image expected = scene::readPng(golden.string());
    const render::Image rounded = asPng(image);
    return render::compareImages(rounded, expected).maxDifference > tolerance + 1e-6;
}

double meanRgb(const render::Image& image) {
    double sum = 0.0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        sum += image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2];
    }
    return image.rgba.empty() ? 0.0 : sum / (0.75 * static_cast<double>(image.rgba.size()));
}

std::array<double, 2> brightCentre(const render::Image& image) {
    double brightest = 0.0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        brightest =
            std::max<double>(brightest, image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2]);
    }
    double sum = 0.0;
    double sx = 0.0;
    double sy = 0.0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            const double b = p[0] + p[1] + p[2];
            if (b > 0.5 * brightest) {
                sum += b;
                sx += b * x;
                sy += b * y;
            }
        }
    }
    return {sum > 0.0 ? sx / sum : -1.0, sum > 0.0 ? sy / sum : -1.0};
}

std::array<double, 2> displayed(vtkRenderer* renderer, const std::array<double, 3>& world) {
    renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
    renderer->WorldToDisplay();
    const double* d = renderer->GetDisplayPoint();
    return {d[0] - 0.5, d[1] - 0.5};
}

}  // namespace seisview::test
