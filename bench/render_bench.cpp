// The improved ray caster side by side with VTK (issue 4, "Measured, side by side with VTK"): the
// same scene rendered by seisview's RayCaster, by vtkFixedPointVolumeRayCastMapper and by
// vtkOpenGLGPUVolumeRayCastMapper on Mesa's llvmpipe, offscreen through OSMesa (DESIGN.md,
// "Offscreen rendering"), with the same volume, placement, camera, image size, transfer function
// (one definition, given to both as points), sample distance, auto-adjustment off, black
// background. Every image is compared with seisview's reference renderer.
//
//   render_bench [--volume N] [--sizes 512,1024] [--frames 5] [--sample-distance 0.5]
//                [--reference-step 0.0625] [--reference-size N] [--threads T] [--out DIR]
//                [--transfers typical,sparse] [--skip-gpu] [--skip-fixed] [--no-variants]
//                [--orientation-only] [--sweep [--plot FILE.png]]
//
// --sweep renders, in place of the variants, every setting of a one-at-a-time sweep from the
// defaults (sample distance, image sample distance, quantisation, termination opacity, level of
// detail) and prints it with its time relative to VTK's mappers; --plot draws error against time
// for each swept setting with VTK's charts.
//
// Errors are on RGB composited over black, in 1/255 units, of each renderer's image as 8-bit
// values (what a screen shows; VTK's images are 8-bit anyway) against the reference in floating
// point. Times are the median (and minimum) of --frames frames after one warm-up frame: for
// RayCaster::render the call itself, for VTK vtkRenderWindow::Render then glFinish (the image
// is in the buffer). A plain program, run by hand, never by ctest.

#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkChartXY.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "seisview/render/Camera.h"
#include "seisview/render/Image.h"
#include "seisview/render/RayCaster.h"
#include "seisview/render/Reference.h"
#include "seisview/render/TransferFunction.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/OsmesaContext.h"
#include "seisview/scene/VtkMappers.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/volume/Volume.h"

namespace {

using Clock = std::chrono::steady_clock;
using seisview::scene::OsmesaContext;
namespace render = seisview::render;
namespace scene = seisview::scene;
namespace volume = seisview::volume;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// One transfer function definition, given to seisview and to VTK as the same points.

struct ColorPoint {
    double x, r, g, b;
};
struct OpacityPoint {
    double x, a;
};
struct TransferDefinition {
    std::string name;
    std::vector<ColorPoint> color;
    std::vector<OpacityPoint> opacity;
    double unitDistance = 1.0;

    render::TransferFunction seisview() const {
        render::TransferFunction t;
        for (const ColorPoint& p : color) {
            t.color.addPoint(p.x, p.r, p.g, p.b);
        }
        for (const OpacityPoint& p : opacity) {
            t.opacity.addPoint(p.x, p.a);
        }
        t.unitDistance = unitDistance;
        return t;
    }

    vtkSmartPointer<vtkVolumeProperty> vtk() const {
        vtkNew<vtkColorTransferFunction> c;
        c->SetColorSpaceToRGB();
        c->SetClamping(1);
        for (const ColorPoint& p : color) {
            c->AddRGBPoint(p.x, p.r, p.g, p.b);
        }
        vtkNew<vtkPiecewiseFunction> o;
        o->SetClamping(1);
        for (const OpacityPoint& p : opacity) {
            o->AddPoint(p.x, p.a);
        }
        auto property = vtkSmartPointer<vtkVolumeProperty>::New();
        property->SetColor(c);
        property->SetScalarOpacity(o);
        property->SetScalarOpacityUnitDistance(unitDistance);
        property->SetInterpolationTypeToLinear();
        property->ShadeOff();
        return property;
    }
};

// Red (negative) - white (zero) - blue (positive), as seismic displays colour amplitudes.
std::vector<ColorPoint> redWhiteBlue(double amplitude) {
    return {{-amplitude, 1.0, 0.0, 0.0}, {0.0, 1.0, 1.0, 1.0}, {amplitude, 0.0, 0.0, 1.0}};
}

// ---------------------------------------------------------------------------------------------
// Images as RGB over black, rows from the bottom, channels in [0, 1].

struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;
};

float to8(float v) {
    return static_cast<float>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)) / 255.0f;
}

// A premultiplied seisview image over black is its RGB; `quantize` rounds to 8-bit values.
RgbImage fromSeisview(const render::Image& image, bool quantize) {
    RgbImage out{image.width, image.height, {}};
    out.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
    for (std::size_t p = 0; p < static_cast<std::size_t>(image.width) * image.height; ++p) {
        for (int c = 0; c < 3; ++c) {
            const float v = image.rgba[p * 4 + c];
            out.rgb[p * 3 + c] = quantize ? to8(v) : v;
        }
    }
    return out;
}

RgbImage flipped(const RgbImage& image, bool rows, bool columns) {
    RgbImage out = image;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const int sy = rows ? image.height - 1 - y : y;
            const int sx = columns ? image.width - 1 - x : x;
            for (int c = 0; c < 3; ++c) {
                out.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + c] =
                    image.rgb[(static_cast<std::size_t>(sy) * image.width + sx) * 3 + c];
            }
        }
    }
    return out;
}

struct RgbError {
    double rmse = 0.0;           // over the three channels, 1/255 units
    double maxDifference = 0.0;  // 1/255 units
    double shareOffBy2 = 0.0;    // pixels with a channel off by more than 2/255
};

RgbError compareRgb(const RgbImage& image, const RgbImage& reference) {
    if (image.width != reference.width || image.height != reference.height) {
        throw std::invalid_argument("images of different sizes");
    }
    RgbError e;
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    double squares = 0.0;
    std::size_t off = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
        bool pixelOff = false;
        for (int c = 0; c < 3; ++c) {
            const double d = 255.0 * std::fabs(static_cast<double>(image.rgb[p * 3 + c]) -
                                               reference.rgb[p * 3 + c]);
            squares += d * d;
            e.maxDifference = std::max(e.maxDifference, d);
            pixelOff = pixelOff || d > 2.0;
        }
        off += pixelOff;
    }
    e.rmse = std::sqrt(squares / static_cast<double>(pixels * 3));
    e.shareOffBy2 = static_cast<double>(off) / static_cast<double>(pixels);
    return e;
}

// Mean brightness of an image, a sanity check that something was drawn.
double meanValue(const RgbImage& image) {
    double s = 0.0;
    for (float v : image.rgb) {
        s += v;
    }
    return image.rgb.empty() ? 0.0 : s / static_cast<double>(image.rgb.size());
}

// Nearest-neighbour halving, so that an error can be computed against a smaller reference.
RgbImage downsample(const RgbImage& image, int factor) {
    if (factor == 1) {
        return image;
    }
    RgbImage out{image.width / factor, image.height / factor, {}};
    out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 0.0f);
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                double s = 0.0;
                for (int dy = 0; dy < factor; ++dy) {
                    for (int dx = 0; dx < factor; ++dx) {
                        s += image.rgb[(static_cast<std::size_t>(y * factor + dy) * image.width +
                                        (x * factor + dx)) *
                                           3 +
                                       c];
                    }
                }
                out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] =
                    static_cast<float>(s / (factor * factor));
            }
        }
    }
    return out;
}

void writePng(const RgbImage& image, const std::string& path) {
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* p = static_cast<unsigned char*>(data->GetScalarPointer());
    for (std::size_t i = 0; i < image.rgb.size(); ++i) {
        p[i] =
            static_cast<unsigned char>(std::lround(std::clamp(image.rgb[i], 0.0f, 1.0f) * 255.0f));
    }
    vtkNew<vtkPNGWriter> writer;  // VTK images are rows from the bottom, as ours
    writer->SetInputData(data);
    writer->SetFileName(path.c_str());
    writer->Write();
}

// ---------------------------------------------------------------------------------------------
// VTK offscreen: the scene's own offscreen window (an OSMesa context under a
// vtkGenericOpenGLRenderWindow), with one renderer on a black background.

class VtkOffscreen {
  public:
    VtkOffscreen(int width, int height) : window_(width, height) {
        renderer_->SetBackground(0.0, 0.0, 0.0);
        renderer_->SetBackgroundAlpha(0.0);
        window_.addRenderer(renderer_);
    }
    ~VtkOffscreen() {
        renderer_->RemoveAllViewProps();
        window_.removeRenderer(renderer_);
    }

    vtkRenderer* renderer() { return renderer_; }

    void setCamera(const render::Camera& c) {
        vtkCamera* camera = renderer_->GetActiveCamera();
        camera->SetPosition(c.position.x, c.position.y, c.position.z);
        camera->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
        camera->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
        camera->SetViewAngle(c.viewAngleDeg);
        camera->SetUseHorizontalViewAngle(0);
        camera->SetParallelProjection(c.parallel ? 1 : 0);
        camera->SetParallelScale(c.parallelScale);
        renderer_->ResetCameraClippingRange();
    }

    // One frame, until it is in the buffer. Seconds.
    double renderFrame() {
        const auto start = Clock::now();
        window_.render();
        return secondsSince(start);
    }

    // What the window shows (rows from the bottom, over black).
    RgbImage image() const { return fromSeisview(window_.image(), false); }

  private:
    scene::OffscreenWindow window_;
    vtkNew<vtkRenderer> renderer_;
};

vtkSmartPointer<vtkImageData> vtkImageOf(const volume::Volume& v, const render::Placement& place) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    const volume::Dims& d = v.dims();
    image->SetDimensions(static_cast<int>(d.samples), static_cast<int>(d.crosslines),
                         static_cast<int>(d.inlines));
    image->SetSpacing(place.spacing.x, place.spacing.y, place.spacing.z);
    image->SetOrigin(place.origin.x, place.origin.y, place.origin.z);
    vtkNew<vtkFloatArray> scalars;
    scalars->SetNumberOfComponents(1);
    // Samples fastest, then crosslines, then inlines: VTK's x fastest. No copy; the volume owns
    // the samples (save = 1) and outlives the image.
    scalars->SetArray(const_cast<float*>(v.data()), static_cast<vtkIdType>(d.count()), 1);
    scalars->SetName("amplitude");
    image->GetPointData()->SetScalars(scalars);
    return image;
}

enum class VtkKind { Fixed, Gpu };

// As the scene sets them up for the window and `seis render`, on `threads` threads like the
// ray caster.
vtkSmartPointer<vtkVolumeMapper> makeMapper(VtkKind kind, vtkImageData* image,
                                            double sampleDistance, unsigned threads) {
    return scene::makeVtkVolumeMapper(
        kind == VtkKind::Fixed ? scene::RendererKind::VtkFixed : scene::RendererKind::VtkGpu, image,
        sampleDistance, threads);
}

// ---------------------------------------------------------------------------------------------

struct Timing {
    double warmup = 0.0;
    std::vector<double> frames;
    double median() const {
        std::vector<double> s = frames;
        std::sort(s.begin(), s.end());
        return s.empty() ? 0.0
                         : (s.size() % 2 ? s[s.size() / 2]
                                         : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]));
    }
    double minimum() const {
        return frames.empty() ? 0.0 : *std::min_element(frames.begin(), frames.end());
    }
};

struct VtkResult {
    Timing timing;
    RgbImage image;
};

VtkResult renderVtk(VtkOffscreen& vtk, VtkKind kind, vtkImageData* image,
                    const TransferDefinition& transfer, const render::Camera& camera,
                    double sampleDistance, unsigned threads, int frames) {
    auto mapper = makeMapper(kind, image, sampleDistance, threads);
    vtkNew<vtkVolume> actor;
    actor->SetMapper(mapper);
    actor->SetProperty(transfer.vtk());
    vtk.renderer()->RemoveAllViewProps();
    vtk.renderer()->AddVolume(actor);
    vtk.setCamera(camera);
    VtkResult result;
    result.timing.warmup = vtk.renderFrame();
    for (int f = 0; f < frames; ++f) {
        result.timing.frames.push_back(vtk.renderFrame());
    }
    result.image = vtk.image();
    vtk.renderer()->RemoveAllViewProps();
    return result;
}

struct Options {
    int volumeSize = 256;
    std::vector<int> sizes{512};
    int frames = 5;
    double sampleDistance = 0.5;
    double referenceStep = 1.0 / 16.0;
    int referenceSize = 0;  // 0: the image size
    unsigned threads = 0;
    std::string out;
    bool gpu = true;
    bool fixed = true;
    bool variants = true;
    bool orientationOnly = false;
    bool sweep = false;  // the speed/accuracy sweep instead of the variants
    std::string plot;    // PNG of the sweep
    std::vector<std::string> transfers{"typical", "sparse"};
};

// ---------------------------------------------------------------------------------------------
// Orientation: an asymmetric volume (three different sizes, blobs of either sign off centre) in a
// non-square image. The renderers agree when the error of the image as it is is far smaller than
// that of the image flipped either way.

bool checkOrientation(const Options& options) {
    const volume::Dims dims{48, 40, 32};
    std::vector<float> samples(dims.count(), 0.0f);
    const auto blob = [&](double cx, double cy, double cz, double radius, float value) {
        for (std::int64_t k = 0; k < dims.inlines; ++k) {
            for (std::int64_t j = 0; j < dims.crosslines; ++j) {
                for (std::int64_t i = 0; i < dims.samples; ++i) {
                    const double r2 =
                        (i - cx) * (i - cx) + (j - cy) * (j - cy) + (k - cz) * (k - cz);
                    if (r2 < radius * radius) {
                        samples[(static_cast<std::size_t>(k) * dims.crosslines + j) * dims.samples +
                                i] = value;
                    }
                }
            }
        }
    };
    blob(36, 10, 8, 6, 1.0f);    // blue, high sample index, low crossline and inline
    blob(10, 28, 22, 5, -1.0f);  // red
    blob(24, 34, 5, 3, 1.0f);    // small blue
    const volume::Volume v = volume::Volume::fromSamples(dims, samples);
    const render::Placement place{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
    TransferDefinition transfer;
    transfer.name = "orientation";
    transfer.color = redWhiteBlue(1.0);
    transfer.opacity = {{-1.0, 0.6}, {-0.4, 0.0}, {0.4, 0.0}, {1.0, 0.6}};
    const render::Vec3 centre{23.5, 19.5, 15.5};
    render::Camera camera;
    camera.focalPoint = centre;
    camera.position = centre + render::normalized(render::Vec3{-0.4, 0.7, 0.6}) * 120.0;
    camera.viewUp = {-1.0, 0.0, 0.0};
    camera.viewAngleDeg = 30.0;
    const int w = 96;
    const int h = 72;
    render::ReferenceOptions ro;
    ro.stepVoxels = 1.0 / 16.0;
    ro.threads = options.threads;
    const RgbImage reference = fromSeisview(
        render::renderReference(v, place, camera, transfer.seisview(), w, h, ro), false);
    render::RayCaster caster(v, place, options.threads);
    render::RenderOptions opts;
    opts.sampleDistance = options.sampleDistance;
    const RgbImage improved =
        fromSeisview(caster.render(camera, transfer.seisview(), w, h, opts), true);

    auto image = vtkImageOf(v, place);
    VtkOffscreen vtk(w, h);
    std::printf("OpenGL: %s, %s\n", OsmesaContext::version(), OsmesaContext::renderer());
    bool ok = true;
    const auto report = [&](const char* name, const RgbImage& img) {
        const double direct = compareRgb(img, reference).rmse;
        const double rows = compareRgb(flipped(img, true, false), reference).rmse;
        const double columns = compareRgb(flipped(img, false, true), reference).rmse;
        const bool good = direct < 0.5 * std::min(rows, columns) && meanValue(img) > 0.005;
        ok = ok && good;
        std::printf(
            "  %-28s mean %.4f  RMSE as is %7.3f, rows flipped %7.3f, columns flipped %7.3f: %s\n",
            name, meanValue(img), direct, rows, columns, good ? "agrees" : "DISAGREES");
    };
    std::printf("orientation check (%lldx%lldx%lld volume with off-centre blobs, %dx%d image):\n",
                static_cast<long long>(dims.samples), static_cast<long long>(dims.crosslines),
                static_cast<long long>(dims.inlines), w, h);
    std::printf("  reference mean %.4f\n", meanValue(reference));
    report("seisview RayCaster", improved);
    std::vector<std::pair<const char*, VtkKind>> kinds;
    if (options.fixed) {
        kinds.push_back({"vtkFixedPoint", VtkKind::Fixed});
    }
    if (options.gpu) {
        kinds.push_back({"vtkOpenGLGPU", VtkKind::Gpu});
    }
    for (const auto& [name, kind] : kinds) {
        VtkResult r = renderVtk(vtk, kind, image, transfer, camera, options.sampleDistance,
                                options.threads, 0);
        report(name, r.image);
        if (!options.out.empty()) {
            writePng(r.image, options.out + "/orientation-" +
                                  (kind == VtkKind::Fixed ? "fixed" : "gpu") + ".png");
        }
    }
    if (!options.out.empty()) {
        writePng(reference, options.out + "/orientation-reference.png");
        writePng(improved, options.out + "/orientation-improved.png");
    }
    std::printf("orientation: %s\n\n", ok ? "all renderers agree" : "MISMATCH");
    return ok;
}

// ---------------------------------------------------------------------------------------------

double percentile(std::vector<float> values, double p) {
    const auto n = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n), values.end());
    return values[n];
}

std::vector<int> parseList(const std::string& s) {
    std::vector<int> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) {
        out.push_back(std::stoi(item));
    }
    return out;
}

Options parse(int argc, char** argv) {
    Options o;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        const auto next = [&]() -> std::string {
            if (a + 1 >= argc) {
                throw std::invalid_argument(arg + " needs a value");
            }
            return argv[++a];
        };
        if (arg == "--volume") {
            o.volumeSize = std::stoi(next());
        } else if (arg == "--sizes") {
            o.sizes = parseList(next());
        } else if (arg == "--frames") {
            o.frames = std::stoi(next());
        } else if (arg == "--sample-distance") {
            o.sampleDistance = std::stod(next());
        } else if (arg == "--reference-step") {
            o.referenceStep = std::stod(next());
        } else if (arg == "--reference-size") {
            o.referenceSize = std::stoi(next());
        } else if (arg == "--threads") {
            o.threads = static_cast<unsigned>(std::stoi(next()));
        } else if (arg == "--out") {
            o.out = next();
        } else if (arg == "--skip-gpu") {
            o.gpu = false;
        } else if (arg == "--skip-fixed") {
            o.fixed = false;
        } else if (arg == "--no-variants") {
            o.variants = false;
        } else if (arg == "--transfers") {
            o.transfers.clear();
            std::stringstream in(next());
            std::string item;
            while (std::getline(in, item, ',')) {
                if (item != "typical" && item != "sparse") {
                    throw std::invalid_argument("--transfers takes typical and/or sparse");
                }
                o.transfers.push_back(item);
            }
        } else if (arg == "--sweep") {
            o.sweep = true;
        } else if (arg == "--plot") {
            o.plot = next();
        } else if (arg == "--orientation-only") {
            o.orientationOnly = true;
        } else {
            throw std::invalid_argument("unknown argument " + arg);
        }
    }
    return o;
}

std::string formatNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// The speed/accuracy trade as a chart: error (RMSE) against milliseconds per frame, both on log
// scales, one line per swept setting through the defaults, VTK's mappers as single points.
struct PlotPoint {
    std::string series;
    double ms;
    double rmse;
    double setting = 0.0;  // the swept value: points are joined in its order
};

void plotSweep(const std::vector<PlotPoint>& points, const std::string& title,
               const std::string& path) {
    constexpr int kWidth = 1000;
    constexpr int kHeight = 700;
    VtkOffscreen window(kWidth, kHeight);
    window.renderer()->SetBackground(1.0, 1.0, 1.0);
    window.renderer()->SetBackgroundAlpha(1.0);
    vtkNew<vtkChartXY> chart;
    chart->SetTitle(title);
    chart->SetShowLegend(true);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("milliseconds per frame (log)");
    chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
    chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMSE against the reference, 1/255 (log)");
    chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
    std::vector<std::string> series;
    for (const PlotPoint& p : points) {
        if (std::find(series.begin(), series.end(), p.series) == series.end()) {
            series.push_back(p.series);
        }
    }
    const unsigned char colors[][3] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                       {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                       {227, 119, 194}, {127, 127, 127}};
    std::vector<vtkSmartPointer<vtkTable>> tables;
    for (std::size_t s = 0; s < series.size(); ++s) {
        std::vector<PlotPoint> mine;
        for (const PlotPoint& p : points) {
            if (p.series == series[s]) {
                mine.push_back(p);
            }
        }
        std::sort(mine.begin(), mine.end(),
                  [](const PlotPoint& a, const PlotPoint& b) { return a.setting < b.setting; });
        auto table = vtkSmartPointer<vtkTable>::New();
        vtkNew<vtkFloatArray> x;
        x->SetName("ms");
        vtkNew<vtkFloatArray> y;
        y->SetName(series[s].c_str());
        for (const PlotPoint& p : mine) {
            x->InsertNextValue(static_cast<float>(p.ms));
            y->InsertNextValue(static_cast<float>(std::max(p.rmse, 1e-3)));
        }
        table->AddColumn(x);
        table->AddColumn(y);
        tables.push_back(table);
        vtkPlot* plot = chart->AddPlot(mine.size() > 1 ? vtkChart::LINE : vtkChart::POINTS);
        plot->SetInputData(table, 0, 1);
        const unsigned char* c = colors[s % (sizeof colors / sizeof colors[0])];
        plot->SetColor(c[0], c[1], c[2], 255);
        plot->SetWidth(1.0);
        if (auto* points2d = vtkPlotPoints::SafeDownCast(plot)) {
            points2d->SetMarkerStyle(vtkPlotPoints::CIRCLE);
            points2d->SetMarkerSize(mine.size() > 1 ? 8.0f : 14.0f);
        }
    }
    vtkNew<vtkContextScene> scene;
    scene->AddItem(chart);
    vtkNew<vtkContextActor> actor;
    actor->SetScene(scene);
    scene->SetRenderer(window.renderer());
    window.renderer()->AddActor(actor);
    // The plots take the axes' log scales on their first update, after the first frame has
    // set the axes up: the second frame is the chart.
    window.renderFrame();
    chart->RecalculateBounds();
    window.renderFrame();
    writePng(window.image(), path);
    window.renderer()->RemoveAllViewProps();
}

struct Row {
    int size;
    std::string transfer;
    std::string renderer;
    Timing timing;
    RgbError error;
    double samplesPerSecondPerCore = 0.0;  // seisview only
    std::string notes;
};

// The sweep per image size and transfer function: each setting's time against VTK's mappers'
// in the same run, and its error; then the chart.
void printSweep(const std::vector<Row>& rows, double sampleDistance, const std::string& plotPath) {
    std::vector<std::pair<int, std::string>> groups;
    for (const Row& r : rows) {
        if (std::find(groups.begin(), groups.end(), std::make_pair(r.size, r.transfer)) ==
            groups.end()) {
            groups.emplace_back(r.size, r.transfer);
        }
    }
    for (const auto& [size, transfer] : groups) {
        double fixedMs = 0.0;
        double gpuMs = 0.0;
        const Row* defaults = nullptr;
        for (const Row& r : rows) {
            if (r.size != size || r.transfer != transfer) {
                continue;
            }
            if (r.renderer == "vtkFixedPointVolumeRayCastMapper") {
                fixedMs = r.timing.median() * 1e3;
            } else if (r.renderer == "vtkOpenGLGPUVolumeRayCastMapper") {
                gpuMs = r.timing.median() * 1e3;
            } else if (r.renderer == "seisview RayCaster") {
                defaults = &r;
            }
        }
        std::printf(
            "\nSweep, %dx%d, %s transfer function (one setting changed at a time from "
            "the defaults):\n\n",
            size, size, transfer.c_str());
        std::printf(
            "| renderer / setting | ms/frame | fixed point / this | GPU / this | RMSE | "
            "PSNR dB | max diff | share >2/255 |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
        std::vector<PlotPoint> points;
        for (const Row& r : rows) {
            if (r.size != size || r.transfer != transfer) {
                continue;
            }
            const double ms = r.timing.median() * 1e3;
            char fixedRatio[16] = "";
            char gpuRatio[16] = "";
            if (fixedMs > 0.0) {
                std::snprintf(fixedRatio, sizeof fixedRatio, "%.2f", fixedMs / ms);
            }
            if (gpuMs > 0.0) {
                std::snprintf(gpuRatio, sizeof gpuRatio, "%.2f", gpuMs / ms);
            }
            const double psnr =
                r.error.rmse > 0.0 ? 20.0 * std::log10(255.0 / r.error.rmse) : 999.0;
            std::string name = r.renderer;
            name.erase(0, name.find_first_not_of(' '));
            std::printf("| %s | %.1f | %s | %s | %.3f | %.1f | %.1f | %.2f%% |\n", name.c_str(), ms,
                        fixedRatio, gpuRatio, r.error.rmse, psnr, r.error.maxDifference,
                        100.0 * r.error.shareOffBy2);
            // The series a point belongs to: the words of its setting before the value.
            if (r.renderer == "vtkFixedPointVolumeRayCastMapper") {
                points.push_back({"VTK fixed point", ms, r.error.rmse});
            } else if (r.renderer == "vtkOpenGLGPUVolumeRayCastMapper") {
                points.push_back({"VTK GPU (llvmpipe)", ms, r.error.rmse});
            } else if (&r != defaults) {
                const std::size_t space = name.find_last_of(' ');
                const std::string value = name.substr(space + 1);
                const double setting =
                    value == "float" ? 32.0 : std::strtod(value.c_str(), nullptr);
                points.push_back({name.substr(0, space), ms, r.error.rmse, setting});
            }
        }
        if (defaults != nullptr) {
            // Every sweep passes through the defaults.
            std::vector<std::string> series;
            for (const PlotPoint& p : points) {
                if (p.series.rfind("VTK", 0) != 0 &&
                    std::find(series.begin(), series.end(), p.series) == series.end()) {
                    series.push_back(p.series);
                }
            }
            const render::RenderOptions still;
            for (const std::string& name : series) {
                const double setting = name == "sample distance"         ? sampleDistance
                                       : name == "image sample distance" ? 1.0
                                       : name == "termination"           ? still.terminationOpacity
                                                                         : 16.0;  // 16-bit
                points.push_back(
                    {name, defaults->timing.median() * 1e3, defaults->error.rmse, setting});
            }
            points.push_back(
                {"seisview defaults", defaults->timing.median() * 1e3, defaults->error.rmse});
        }
        if (!plotPath.empty()) {
            std::string path = plotPath;
            const std::size_t dot = path.rfind(".png");
            path.insert(dot == std::string::npos ? path.size() : dot,
                        "-" + transfer + "-" + std::to_string(size));
            plotSweep(points,
                      "seisview RayCaster, " + std::to_string(size) + "x" + std::to_string(size) +
                          ", " + transfer + " transfer function",
                      path);
            std::printf("\nplot: %s\n", path.c_str());
        }
    }
}

int run(const Options& options) {
    const unsigned cores =
        options.threads != 0 ? options.threads : std::thread::hardware_concurrency();
    std::printf("render_bench: %u threads for seisview (hardware: %u)\n\n", cores,
                std::thread::hardware_concurrency());
    if (!checkOrientation(options)) {
        return 1;
    }
    if (options.orientationOnly) {
        return 0;
    }

    // The synthetic survey, made in memory trace by trace.
    const auto madeAt = Clock::now();
    const std::int64_t n = options.volumeSize;
    seisview::segy::SyntheticSpec spec;
    spec.inlines = n;
    spec.crosslines = n;
    spec.samples = n;
    spec.format = seisview::segy::SampleFormat::Ieee32;
    const seisview::segy::SyntheticModel model(spec);
    const volume::Dims dims{n, n, n};
    std::vector<float> samples(dims.count());
    for (std::int64_t i = 0; i < n; ++i) {
        for (std::int64_t j = 0; j < n; ++j) {
            model.trace(i, j, samples.data() + (static_cast<std::size_t>(i) * n + j) * n);
        }
    }
    std::vector<float> magnitudes(samples.size() / 7 + 1);
    for (std::size_t s = 0, m = 0; s < samples.size() && m < magnitudes.size(); s += 7, ++m) {
        magnitudes[m] = std::fabs(samples[s]);
    }
    const double p50 = percentile(magnitudes, 0.50);
    const double p70 = percentile(magnitudes, 0.70);
    const double p99 = percentile(magnitudes, 0.99);
    const double p995 = percentile(magnitudes, 0.995);
    const double p999 = percentile(magnitudes, 0.999);
    const double peak =
        static_cast<double>(*std::max_element(magnitudes.begin(), magnitudes.end()));
    const volume::Volume v = volume::Volume::fromSamples(dims, std::move(samples));
    std::printf(
        "volume: %lld^3 synthetic survey (%.1f s to make); |amplitude| p50 %.1f, p70 %.1f, "
        "p99 %.1f, p99.9 %.1f, max %.1f\n",
        static_cast<long long>(n), secondsSince(madeAt), p50, p70, p99, p999, peak);

    const render::Placement place{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
    const double middle = 0.5 * static_cast<double>(n - 1);
    render::Camera camera;
    camera.focalPoint = {middle, middle, middle};
    // Oblique, time (the sample axis, x) pointing down the screen.
    camera.position = camera.focalPoint + render::normalized(render::Vec3{-0.35, 0.75, 0.55}) *
                                              (3.4 * static_cast<double>(n));
    camera.viewUp = {-1.0, 0.0, 0.0};
    camera.viewAngleDeg = 30.0;

    std::vector<TransferDefinition> transfers(2);
    transfers[0].name = "typical";
    transfers[0].color = redWhiteBlue(p999);
    transfers[0].opacity = {{-p999, 0.25}, {-p70, 0.0}, {p70, 0.0}, {p999, 0.25}};
    transfers[0].unitDistance = 1.0;
    transfers[1].name = "sparse";
    transfers[1].color = redWhiteBlue(p999);
    transfers[1].opacity = {{-p995, 1.0}, {-p99, 0.0}, {p99, 0.0}, {p995, 1.0}};
    transfers[1].unitDistance = 1.0;
    for (const TransferDefinition& t : transfers) {
        std::printf("transfer %s: opacity", t.name.c_str());
        for (const OpacityPoint& p : t.opacity) {
            std::printf(" (%.1f, %.2f)", p.x, p.a);
        }
        std::printf("; colour red %.1f, white 0, blue %.1f; unit distance %.2f\n", -p999, p999,
                    t.unitDistance);
    }
    std::printf(
        "camera: position (%.1f, %.1f, %.1f), focal point (%.1f, %.1f, %.1f), view up "
        "(-1, 0, 0), view angle 30; sample distance %.3g voxels; reference step %.4g voxels\n\n",
        camera.position.x, camera.position.y, camera.position.z, camera.focalPoint.x,
        camera.focalPoint.y, camera.focalPoint.z, options.sampleDistance, options.referenceStep);

    auto image = vtkImageOf(v, place);
    render::RayCaster caster(v, place, options.threads);
    std::vector<Row> rows;

    for (const int size : options.sizes) {
        const int refSize =
            options.referenceSize > 0 ? std::min(options.referenceSize, size) : size;
        const int factor = size / refSize;
        if (factor * refSize != size) {
            throw std::invalid_argument("--reference-size must divide the image size");
        }
        std::unique_ptr<VtkOffscreen> vtk;
        if (options.fixed || options.gpu) {
            vtk = std::make_unique<VtkOffscreen>(size, size);
        }
        for (const TransferDefinition& transfer : transfers) {
            if (std::find(options.transfers.begin(), options.transfers.end(), transfer.name) ==
                options.transfers.end()) {
                continue;
            }
            const render::TransferFunction tf = transfer.seisview();
            const std::string tag = transfer.name + "-" + std::to_string(size);
            render::ReferenceOptions ro;
            ro.stepVoxels = options.referenceStep;
            ro.threads = options.threads;
            const auto refAt = Clock::now();
            const RgbImage reference = fromSeisview(
                render::renderReference(v, place, camera, tf, refSize, refSize, ro), false);
            const double refSeconds = secondsSince(refAt);
            std::printf("[%s] reference %dx%d: %.1f s (mean %.4f)\n", tag.c_str(), refSize, refSize,
                        refSeconds, meanValue(reference));
            if (!options.out.empty()) {
                writePng(reference, options.out + "/" + tag + "-reference.png");
            }
            const auto errorOf = [&](const RgbImage& img) {
                return compareRgb(downsample(img, factor), reference);
            };

            // The contenders: seisview's RayCaster with its defaults, a few variants that show
            // where its time goes, and VTK's two mappers. They take turns, one frame each per
            // round, so that a slower or faster spell of the machine falls on all of them alike.
            struct Contender {
                std::string name;
                std::function<void()> frame;      // one frame
                std::function<RgbImage()> image;  // right after its own frame
                Timing timing;
                RgbImage last;
                render::RenderOptions options;  // seisview only
                render::RenderReport report;    // seisview only
                bool seisview = false;
                VtkKind kind = VtkKind::Fixed;
                vtkAbstractVolumeMapper* mapper = nullptr;  // VTK only
            };
            std::vector<std::unique_ptr<Contender>> contenders;
            render::RenderOptions base;
            base.sampleDistance = options.sampleDistance;
            std::vector<std::pair<std::string, render::RenderOptions>> variants;
            variants.push_back({"seisview RayCaster", base});
            if (options.sweep) {
                for (double d : {0.125, 0.25, 1.0, 2.0}) {
                    render::RenderOptions o = base;
                    o.sampleDistance = d;
                    variants.push_back({"  sample distance " + formatNumber(d), o});
                }
                for (double d : {1.5, 2.0, 3.0, 4.0}) {
                    render::RenderOptions o = base;
                    o.imageSampleDistance = d;
                    variants.push_back({"  image sample distance " + formatNumber(d), o});
                }
                for (render::Quantization q :
                     {render::Quantization::Bits8, render::Quantization::Float}) {
                    render::RenderOptions o = base;
                    o.quantization = q;
                    variants.push_back(
                        {std::string("  quantisation ") + render::quantizationName(q), o});
                }
                for (double t : {0.9, 0.95, 0.999, 1.0}) {
                    render::RenderOptions o = base;
                    o.terminationOpacity = t;
                    variants.push_back({"  termination " + formatNumber(t), o});
                }
                // The levels of detail (the sample distance scaled with each level's spacing).
                for (int level = 1; level <= std::min(3, caster.levelCount()); ++level) {
                    render::RenderOptions o = base;
                    o.level = level;
                    variants.push_back({"  level " + std::to_string(level), o});
                }
            } else if (options.variants) {
                render::RenderOptions o = base;
                o.quantization = render::Quantization::Bits8;
                variants.push_back({"  (8-bit)", o});
                o = base;
                o.blockSize = 4;
                variants.push_back({"  (4^3 blocks)", o});
                o = base;
                o.blockSize = 8;
                variants.push_back({"  (8^3 blocks)", o});
                o = base;
                o.blockSize = 16;
                variants.push_back({"  (16^3 blocks)", o});
                o = base;
                o.blockSize = 32;
                variants.push_back({"  (32^3 blocks)", o});
                o = base;
                o.emptySpaceSkipping = false;
                variants.push_back({"  (no skipping)", o});
                o = base;
                o.quantization = render::Quantization::Float;
                variants.push_back({"  (float)", o});
            }
            for (const auto& [name, renderOptions] : variants) {
                auto c = std::make_unique<Contender>();
                Contender* self = c.get();
                c->name = name;
                c->options = renderOptions;
                c->seisview = true;
                auto held = std::make_shared<render::Image>();
                c->frame = [&caster, &camera, &tf, size, self, held] {
                    *held = caster.render(camera, tf, size, size, self->options, nullptr,
                                          &self->report);
                };
                c->image = [held] { return fromSeisview(*held, true); };
                contenders.push_back(std::move(c));
            }
            std::vector<vtkSmartPointer<vtkVolume>> actors;
            const auto addVtk = [&](const std::string& name, VtkKind kind) {
                auto actor = vtkSmartPointer<vtkVolume>::New();
                actor->SetMapper(makeMapper(kind, image, options.sampleDistance, options.threads));
                actor->SetProperty(transfer.vtk());
                actor->VisibilityOff();
                vtk->renderer()->AddVolume(actor);
                actors.push_back(actor);
                auto c = std::make_unique<Contender>();
                c->name = name;
                c->kind = kind;
                c->mapper = actor->GetMapper();
                VtkOffscreen* window = vtk.get();
                const std::vector<vtkSmartPointer<vtkVolume>>* all = &actors;
                vtkVolume* mine = actor;
                c->frame = [window, all, mine] {
                    for (const auto& a : *all) {
                        a->SetVisibility(a.GetPointer() == mine ? 1 : 0);
                    }
                    // From the visible props' bounds: with none visible VTK keeps its default
                    // range (far plane at 1000), which would clip the volume.
                    window->renderer()->ResetCameraClippingRange();
                    window->renderFrame();
                };
                c->image = [window] { return window->image(); };
                contenders.push_back(std::move(c));
            };
            if (vtk) {
                vtk->renderer()->RemoveAllViewProps();
                actors.reserve(2);
                if (options.fixed) {
                    addVtk("vtkFixedPointVolumeRayCastMapper", VtkKind::Fixed);
                }
                if (options.gpu) {
                    addVtk("vtkOpenGLGPUVolumeRayCastMapper", VtkKind::Gpu);
                }
                vtk->setCamera(camera);
            }
            for (int round = -1; round < options.frames; ++round) {
                for (auto& c : contenders) {
                    const auto at = Clock::now();
                    c->frame();
                    const double seconds = secondsSince(at);
                    if (round < 0) {
                        c->timing.warmup = seconds;
                    } else {
                        c->timing.frames.push_back(seconds);
                    }
                    if (round == options.frames - 1 || (options.frames == 0 && round < 0)) {
                        c->last = c->image();
                    }
                }
            }
            if (vtk) {
                vtk->renderer()->RemoveAllViewProps();
            }

            for (auto& c : contenders) {
                Row row{size, transfer.name, c->name, c->timing, errorOf(c->last), 0.0, {}};
                char notes[512] = "";
                if (c->seisview) {
                    const render::RenderReport& report = c->report;
                    row.samplesPerSecondPerCore =
                        static_cast<double>(report.samples) / row.timing.median() / cores;
                    double busiest = 0.0;
                    double total = 0.0;
                    for (double t : report.threadSeconds) {
                        busiest = std::max(busiest, t);
                        total += t;
                    }
                    // A 1x1 render: the per-frame cost that does not depend on the image (tables).
                    const auto at = Clock::now();
                    (void)caster.render(camera, tf, 1, 1, c->options);
                    const double fixedCost = secondsSince(at);
                    std::snprintf(
                        notes, sizeof notes,
                        "%.1f M samples, %.1f k blocks leapt, %.1f k runs, %.0f%% of rays ended "
                        "early, busy %.0f/%.0f ms (busiest/mean thread), 1x1 frame %.1f ms",
                        report.samples / 1e6, report.blocksLeapt / 1e3, report.runs / 1e3,
                        report.raysHit ? 100.0 * report.raysEndedEarly / report.raysHit : 0.0,
                        busiest * 1e3,
                        total * 1e3 / std::max<std::size_t>(1, report.threadSeconds.size()),
                        fixedCost * 1e3);
                } else {
                    auto* fixedMapper = vtkFixedPointVolumeRayCastMapper::SafeDownCast(c->mapper);
                    if (fixedMapper != nullptr) {
                        std::snprintf(notes, sizeof notes, "mean %.4f, %d threads",
                                      meanValue(c->last), fixedMapper->GetNumberOfThreads());
                    } else {
                        std::snprintf(notes, sizeof notes, "mean %.4f", meanValue(c->last));
                    }
                }
                row.notes = notes;
                std::printf("[%s] %-34s %8.1f ms (warm-up %.1f ms)  RMSE %.3f  max %.1f  %s\n",
                            tag.c_str(), c->name.c_str(), row.timing.median() * 1e3,
                            row.timing.warmup * 1e3, row.error.rmse, row.error.maxDifference,
                            notes);
                if (!options.out.empty() && (c->name == "seisview RayCaster" || !c->seisview)) {
                    const char* suffix =
                        c->seisview ? "-improved.png"
                                    : (c->kind == VtkKind::Fixed ? "-fixed.png" : "-gpu.png");
                    writePng(c->last, options.out + "/" + tag + suffix);
                }
                rows.push_back(row);
            }
            std::fflush(stdout);
        }
    }

    std::printf(
        "\n| image | transfer | renderer | ms/frame (median) | min | warm-up ms | RMSE | max diff "
        "| "
        "share >2/255 | samples/s/core |\n");
    std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
        char sps[32] = "";
        if (r.samplesPerSecondPerCore > 0.0) {
            std::snprintf(sps, sizeof sps, "%.1f M", r.samplesPerSecondPerCore / 1e6);
        }
        std::printf("| %dx%d | %s | %s | %.1f | %.1f | %.1f | %.3f | %.1f | %.2f%% | %s |\n",
                    r.size, r.size, r.transfer.c_str(), r.renderer.c_str(), r.timing.median() * 1e3,
                    r.timing.minimum() * 1e3, r.timing.warmup * 1e3, r.error.rmse,
                    r.error.maxDifference, 100.0 * r.error.shareOffBy2, sps);
    }
    if (options.sweep) {
        printSweep(rows, options.sampleDistance, options.plot);
    }
    std::printf(
        "\nErrors: RGB over black, 1/255 units, 8-bit images against the reference in floating "
        "point (step %.4g voxels%s).\n",
        options.referenceStep,
        options.referenceSize > 0 ? ", computed at the reference size, images box-filtered down"
                                  : "");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(parse(argc, argv));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_bench: %s\n", e.what());
        return 1;
    }
}
