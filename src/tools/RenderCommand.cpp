// seis render: a work area's scene (seismic or kriged) rendered offscreen (OSMesa) to a PNG, with
// timing and, against a reference image, the image metrics.

#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "Commands.h"
#include "seisview/render/Reference.h"
#include "seisview/scene/ImageFiles.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/Scene.h"
#include "seisview/scene/VtkBridge.h"
#include "seisview/scene/VtkMappers.h"
#include "seisview/scene/Wells.h"
#include "seisview/tools/Seis.h"
#include "seisview/volume/Extract.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/wells/WellStore.h"

namespace seisview::tools {
namespace {

struct RenderOptions {
    std::string workArea;
    std::string output;
    std::string size = "800x600";
    double azimuth = 45.0;
    double elevation = 30.0;
    std::string renderer = "improved";
    double sampleDistance = 0.0;
    std::string transfer = "seismic-strong";
    // Slices, any number per axis, in the order given.
    std::vector<double> inlineNumbers;
    std::vector<double> crosslineNumbers;
    std::vector<double> times;
    std::vector<double> x;  // kriged work areas: slices at grid coordinates
    std::vector<double> y;
    std::vector<double> z;
    bool noVolume = false;
    bool axes = false;
    bool northArrow = false;
    bool colorBar = false;
    // Random lines, each "A,B:A,B[:...]": inline and crossline numbers, or a kriged grid's x,y.
    std::vector<std::string> randomLines;
    std::string array;  // kriged: the array shown; empty: the estimate
    int frames = 1;
    bool interactive = false;     // the window's settings while the camera moves
    bool orbit = false;           // the frames turn a full circle about the vertical
    unsigned threads = 0;         // of every renderer; 0: one per core
    std::uint64_t memoryMiB = 0;  // of the improved renderer's quantised copies; 0: its default
    bool json = false;
    std::string reference;
    double verticalScale = 0.0;
    std::string wells;                   // a well store whose wells are drawn (kriged only)
    std::vector<std::string> wellNames;  // which of them; all when empty
};

// The store's wells as tubes in a kriged scene, coloured as its sections; returns how many.
std::size_t drawWells(scene::Scene& view, const RenderOptions& o) {
    const auto store = wells::WellStore::openExisting(o.wells);
    std::vector<std::string> names = o.wellNames;
    if (names.empty()) {
        for (const auto& w : store->wells()) {
            names.push_back(w.header.name);
        }
    }
    const auto colours = scene::wellColours(view.workArea().manifest, store->formations());
    std::vector<scene::WellDisplay> displays;
    for (const auto& name : names) {
        const auto record = store->well(name);
        if (!record) {
            throw wells::WellStoreError(store->location(), "no well '" + name + "'");
        }
        if (auto display = scene::wellDisplayOf(*record, colours)) {
            displays.push_back(std::move(*display));
        }
    }
    const std::size_t count = displays.size();
    view.setWells(std::move(displays));
    return count;
}

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n == 0 ? 0.0 : (n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]));
}

// A value outside the survey is a wrong command line for this work area: exit status 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

scene::TransferPreset transferPreset(const std::string& nameOrFile) {
    if (const auto preset = scene::builtInPreset(nameOrFile)) {
        return *preset;
    }
    std::error_code ignored;
    if (!std::filesystem::exists(nameOrFile, ignored)) {
        std::string names;
        for (const scene::TransferPreset& p : scene::builtInPresets()) {
            names += (names.empty() ? "" : ", ") + p.name;
        }
        throw UsageError("--transfer: '" + nameOrFile + "' is neither a preset (" + names +
                         ") nor a file");
    }
    return scene::loadTransferPreset(nameOrFile);
}

// The slice position of a survey value, refused when it lies outside the survey.
std::int64_t sliceIndex(const scene::SurveyFrame& frame, scene::SliceAxis axis, double value,
                        const char* option) {
    const double index = frame.indexOf(axis, value);
    const std::int64_t count = frame.count(axis);
    if (!(index >= -0.5 && index <= static_cast<double>(count) - 0.5)) {
        const double first = frame.surveyValueOf(axis, 0.0);
        const double last = frame.surveyValueOf(axis, static_cast<double>(count - 1));
        std::ostringstream message;
        message << option << " " << value << " is outside the "
                << (frame.kriged ? "grid" : "survey") << " (" << std::min(first, last) << " to "
                << std::max(first, last) << ")";
        throw UsageError(message.str());
    }
    return std::llround(index);
}

// A random line's nodes as the scene takes them (inline and crossline numbers, or a kriged grid's
// x and y), refused outside the survey as seis export refuses them: the scene would draw such a
// node see-through, which on a command line is more likely a typing mistake.
std::vector<scene::MapNode> randomLineOf(const scene::Scene& view, const std::string& text) {
    const scene::SurveyFrame& frame = view.frame();
    std::vector<volume::LineNode> nodes;
    try {
        nodes = volume::parseRandomLine("--random-line", text);
    } catch (const std::invalid_argument& e) {
        if (frame.kriged) {
            throw UsageError("--random-line " + text +
                             ": give X,Y:X,Y[:X,Y...], grid coordinates (this work area is a "
                             "kriged grid)");
        }
        throw UsageError(e.what());
    }
    if (!frame.kriged) {
        try {
            (void)volume::randomLineNodes(view.workArea().manifest, nodes);
        } catch (const volume::ExtractError& e) {
            throw UsageError(e.what());
        }
    } else {
        // Extract's check is for line numbers; the same one on the grid's x and y.
        const auto span = [&](scene::SliceAxis axis) {
            const double first = frame.surveyValueOf(axis, 0.0);
            const double last =
                frame.surveyValueOf(axis, static_cast<double>(frame.count(axis) - 1));
            std::ostringstream s;
            s << std::min(first, last) << " to " << std::max(first, last);
            return s.str();
        };
        const auto inside = [&](scene::SliceAxis axis, double value) {
            const double index = frame.indexOf(axis, value);
            return index >= -1e-9 && index <= static_cast<double>(frame.count(axis) - 1) + 1e-9;
        };
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            const volume::LineNode& n = nodes[k];
            if (!inside(scene::SliceAxis::InLine, n.inlineNumber) ||
                !inside(scene::SliceAxis::CrossLine, n.crosslineNumber)) {
                std::ostringstream message;
                message << "--random-line: node " << k + 1 << " (" << n.inlineNumber << ","
                        << n.crosslineNumber << ") is outside the grid: x "
                        << span(scene::SliceAxis::InLine) << ", y "
                        << span(scene::SliceAxis::CrossLine);
                throw UsageError(message.str());
            }
        }
    }
    std::vector<scene::MapNode> map;
    for (const volume::LineNode& n : nodes) {
        map.push_back({n.inlineNumber, n.crosslineNumber});
    }
    return map;
}

int runRender(const RenderOptions& o, std::ostream& out, std::ostream& err) {
    const std::smatch size = [&] {
        std::smatch m;
        static const std::regex pattern("([0-9]{1,5})x([0-9]{1,5})");
        if (!std::regex_match(o.size, m, pattern)) {
            throw UsageError("--size: '" + o.size + "' is not WIDTHxHEIGHT (e.g. 800x600)");
        }
        return m;
    }();
    const int width = std::stoi(size[1].str());
    const int height = std::stoi(size[2].str());
    if (width < 1 || height < 1 || width > 8192 || height > 8192) {
        throw UsageError("--size: " + o.size + " is not within 1x1 .. 8192x8192");
    }
    const bool reference = o.renderer == "reference";
    if (reference && (o.interactive || o.orbit)) {
        throw UsageError(std::string(o.interactive ? "--interactive" : "--orbit") +
                         ": not with the reference renderer (it renders one still view)");
    }
    const scene::TransferPreset preset = transferPreset(o.transfer);

    volume::OpenWorkArea workArea = volume::openWorkArea(o.workArea);
    scene::Scene::Options sceneOptions;
    sceneOptions.threeSlices = false;
    sceneOptions.verticalScale = o.verticalScale;  // 0: automatic
    sceneOptions.threads = o.threads;
    sceneOptions.memoryBudget = o.memoryMiB << 20;
    scene::Scene view(std::move(workArea), sceneOptions);
    // A kriged grid has no lines or times, a survey no x, y, z: the other kind's options are
    // refused rather than guessed at.
    const bool kriged = view.frame().kriged;
    if (kriged && (!o.inlineNumbers.empty() || !o.crosslineNumbers.empty() || !o.times.empty())) {
        throw UsageError(
            "--inline, --crossline and --time are for seismic work areas; place the slices of "
            "this kriged one with --x, --y and --z (grid coordinates)");
    }
    if (!kriged && (!o.x.empty() || !o.y.empty() || !o.z.empty() || !o.array.empty())) {
        throw UsageError(
            "--x, --y, --z and --array are for kriged work areas; place the slices of this "
            "seismic one with --inline, --crossline and --time");
    }
    if (!o.array.empty()) {
        const std::vector<std::string> names = view.arrayNames();
        if (std::find(names.begin(), names.end(), o.array) == names.end()) {
            std::string known;
            for (const std::string& name : names) {
                known += (known.empty() ? "" : ", ") + name;
            }
            throw UsageError("--array: the work area has no array '" + o.array + "' (" + known +
                             ")");
        }
        view.showArray(o.array);
    }
    // Axis by axis (InLine, CrossLine, TimeSlice), each axis's slices in the order given.
    const std::pair<const std::vector<double>&, const char*> axisSlices[2][3] = {
        {{o.inlineNumbers, "--inline"}, {o.crosslineNumbers, "--crossline"}, {o.times, "--time"}},
        {{o.x, "--x"}, {o.y, "--y"}, {o.z, "--z"}}};
    for (std::size_t a = 0; a < 3; ++a) {
        const auto axis = static_cast<scene::SliceAxis>(a);
        const auto& [values, option] = axisSlices[kriged ? 1 : 0][a];
        for (const double value : values) {
            view.addSlice(axis, sliceIndex(view.frame(), axis, value, option));
        }
    }
    for (const std::string& line : o.randomLines) {
        view.addRandomLine(randomLineOf(view, line));
    }
    std::size_t wellsDrawn = 0;
    if (!o.wells.empty()) {
        if (!kriged) {
            throw UsageError(
                "--wells: wells are drawn in kriged work areas (seismic ones are "
                "placed by line numbers, not map coordinates)");
        }
        wellsDrawn = drawWells(view, o);
    }
    view.setTransferPreset(preset);
    // The slices in the preset's colour map over its clip, as the window colours them.
    for (scene::SliceId id : view.slices()) {
        view.setSliceColorMap(id, view.volumeColorMap(preset));
    }
    view.setVolumeVisible(!o.noVolume);
    view.setAxesVisible(o.axes);
    view.setNorthArrowVisible(o.northArrow);
    view.setColorBarVisible(o.colorBar);
    if (o.northArrow && !view.northArrowVisible()) {
        err << "seis render: --north-arrow: the survey has no map coordinates; no north arrow\n";
    }
    view.setSampleDistance(o.sampleDistance);
    if (!reference) {
        view.setRendererKind(*scene::rendererFromName(o.renderer));
    }
    view.setViewAngles(o.azimuth, o.elevation);

    scene::OffscreenWindow window(width, height);
    window.addRenderer(view.renderer());
    struct Detach {
        scene::OffscreenWindow& window;
        scene::Scene& scene;
        ~Detach() { window.removeRenderer(scene.renderer()); }
    } detach{window, view};
    view.renderer()->ResetCameraClippingRange();

    std::vector<double> frameMs;
    std::vector<double> samples;
    double warmupMs = 0.0;
    std::optional<double> stillMs;
    std::optional<int> level;  // of detail of the improved renderer's last frame
    render::Image image;
    if (reference && !o.noVolume) {
        // The slices drawn by VTK, then the reference renderer's volume over them, its rays
        // ending at the slices' depth.
        view.setVolumeVisible(false);
        window.render();
        const render::Image slices = window.image();
        render::DepthImage depth;
        const bool anySlice = !view.slices().empty();
        if (anySlice) {
            std::vector<float> z(static_cast<std::size_t>(width) * height);
            if (window.window()->GetZbufferData(0, 0, width - 1, height - 1, z.data()) == 0) {
                throw std::runtime_error("cannot read the depth buffer of the slices");
            }
            depth = scene::depthFromZBuffer(z, width, height, view.renderer()->GetActiveCamera(),
                                            view.renderer()->GetTiledAspectRatio());
        }
        const double spacing[3] = {view.frame().dataSpacing()[0], view.frame().dataSpacing()[1],
                                   view.frame().dataSpacing()[2]};
        const double origin[3] = {0.0, 0.0, 0.0};
        const scene::PlacedView placed =
            scene::placedView(view.volumeProp()->GetMatrix(), origin, spacing,
                              scene::cameraOf(view.renderer()->GetActiveCamera()));
        render::ReferenceOptions referenceOptions;
        referenceOptions.threads = o.threads;
        for (int f = -1; f < o.frames; ++f) {
            render::RenderReport report;
            const auto start = Clock::now();
            render::DepthImage frameDepth = depth;
            if (placed.mirrored && anySlice) {
                scene::flipColumns(frameDepth);
            }
            render::Image volume = render::renderReference(
                view.shownVolume(), placed.placement, placed.camera, view.transferFunction(), width,
                height, referenceOptions, anySlice ? &frameDepth : nullptr, &report);
            if (placed.mirrored) {
                scene::flipColumns(volume);
            }
            const double ms = millisecondsSince(start);
            if (f < 0) {
                warmupMs = ms;
            } else {
                frameMs.push_back(ms);
                samples.push_back(static_cast<double>(report.samples));
            }
            image = render::Image(width, height);
            for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
                const float a = volume.rgba[i + 3];
                for (int c = 0; c < 3; ++c) {
                    image.rgba[i + c] = volume.rgba[i + c] + (1.0f - a) * slices.rgba[i + c];
                }
                image.rgba[i + 3] = 1.0f;
            }
        }
    } else {
        // (With --no-volume and the reference renderer, only VTK's slices are drawn.)
        auto* improved = scene::ImprovedVolumeMapper::SafeDownCast(view.volumeProp()->GetMapper());
        const auto frame = [&] {
            const auto start = Clock::now();
            window.render();
            const double ms = millisecondsSince(start);
            if (improved != nullptr && !improved->GetLastError().empty()) {
                throw std::runtime_error("the improved renderer drew nothing: " +
                                         improved->GetLastError());
            }
            return ms;
        };
        if (o.interactive) {
            // What the window prepares in the background once a work area opens: the levels of
            // detail of the interactive frames, too.
            if (const auto prepare = view.volumePreparation()) {
                prepare([](double) { return true; });
            }
        }
        warmupMs = frame();  // prepares the renderer (quantised copy, min-max grid)
        if (o.interactive) {
            // Interactive frames are fitted to the last still frame's time: one without the
            // preparation.
            stillMs = frame();
            view.setInteractive(true);
        }
        for (int f = 0; f < o.frames; ++f) {
            if (o.orbit) {
                view.setViewAngles(o.azimuth + 360.0 * f / o.frames, o.elevation);
                view.renderer()->ResetCameraClippingRange();
            }
            frameMs.push_back(frame());
            if (improved != nullptr && !o.noVolume) {
                samples.push_back(static_cast<double>(improved->GetLastReport().samples));
                level = improved->GetLastReport().level;
            }
            if (f == 0) {
                image = window.image();
            }
        }
        view.setInteractive(false);
    }

    std::optional<render::ImageError> error;
    if (!o.reference.empty()) {
        const render::Image expected = scene::readPng(o.reference);
        if (expected.width != width || expected.height != height) {
            err << "seis render: " << o.reference << ": the reference is " << expected.width << "x"
                << expected.height << ", the rendering " << width << "x" << height << "\n";
            return kFailure;
        }
        render::Image rounded = image;  // as the PNG will hold it
        for (float& v : rounded.rgba) {
            v = static_cast<float>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)) / 255.0f;
        }
        error = render::compareImages(rounded, expected);
    }
    // A volume cut short while it was drawn read zeros where its pages were lost: no picture.
    volume::throwIfDamaged(view.workArea());
    scene::writePng(image, o.output);

    // An orbit's frames differ by design: their mean is what turning costs.
    const double msPerFrame =
        o.orbit ? std::accumulate(frameMs.begin(), frameMs.end(), 0.0) / frameMs.size()
                : median(frameMs);
    const double samplesPerFrame = median(samples);
    if (o.json) {
        nlohmann::ordered_json j;
        j["renderer"] = o.renderer;
        j["width"] = width;
        j["height"] = height;
        j["frames"] = o.frames;
        j["ms_per_frame"] = msPerFrame;
        j["frame_ms"] = frameMs;
        j["warmup_ms"] = warmupMs;
        j["interactive"] = o.interactive;
        j["still_ms"] = stillMs ? nlohmann::ordered_json(*stillMs) : nlohmann::ordered_json();
        j["orbit"] = o.orbit;
        j["threads"] = scene::rendererThreads(o.threads);
        j["level"] = level ? nlohmann::ordered_json(*level) : nlohmann::ordered_json();
        // VTK's mappers do not say how many samples they take.
        j["samples_per_second"] = samples.empty() || msPerFrame <= 0.0
                                      ? nlohmann::ordered_json()
                                      : nlohmann::ordered_json(samplesPerFrame / msPerFrame * 1e3);
        j["samples_per_frame"] =
            samples.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(samplesPerFrame);
        j["output"] = o.output;
        j["wells"] = wellsDrawn;
        j["transfer"] = preset.name.empty() ? o.transfer : preset.name;
        j["azimuth"] = o.azimuth;
        j["elevation"] = o.elevation;
        j["vertical_scale"] = view.frame().verticalScale;
        j["array"] = view.shownArray();
        j["sample_distance"] =
            reference ? nlohmann::ordered_json() : nlohmann::ordered_json(view.sampleDistance());
        // Axis slices by axis name: `slices` the first of each axis, as before there could be
        // more, `slice_positions` all of them in order; random lines, which have no one
        // position, apart.
        nlohmann::ordered_json slices = nlohmann::ordered_json::object();
        nlohmann::ordered_json positions = nlohmann::ordered_json::object();
        nlohmann::ordered_json randomLines = nlohmann::ordered_json::array();
        for (scene::SliceId id : view.slices()) {
            switch (view.sliceKind(id)) {
                case scene::SliceKind::Axis: {
                    const char* name = view.frame().axisName(view.sliceAxis(id));
                    if (!slices.contains(name)) {
                        slices[name] = view.slicePosition(id);
                    }
                    positions[name].push_back(view.slicePosition(id));
                    break;
                }
                case scene::SliceKind::RandomLine: {
                    nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
                    for (const scene::MapNode& node : view.randomLineNodes(id)) {
                        nodes.push_back({node[0], node[1]});
                    }
                    randomLines.push_back(nodes);
                    break;
                }
                case scene::SliceKind::Plane:
                    break;  // no option makes one
            }
        }
        j["slices"] = slices;
        j["slice_positions"] = positions;
        j["random_lines"] = randomLines;
        j["volume"] = view.volumeVisible();
        j["axes"] = view.axesVisible();
        j["north_arrow"] = view.northArrowVisible();
        j["color_bar"] = view.colorBarVisible();
        if (error) {
            j["reference"] = {
                {"path", o.reference},
                {"rmse", error->rmse},
                {"psnr", std::isfinite(error->psnr) ? nlohmann::ordered_json(error->psnr)
                                                    : nlohmann::ordered_json()},
                {"max_difference", error->maxDifference},
                {"share_off_by_2", error->shareOffBy2}};
        }
        out << j.dump() << "\n";
    } else {
        out << "wrote " << o.output << " (" << width << "x" << height << ", " << o.renderer << ", "
            << msPerFrame << " ms per frame)\n";
        if (error) {
            out << "against " << o.reference << ": RMSE " << error->rmse << ", max difference "
                << error->maxDifference << " (1/255)\n";
        }
    }
    return kSuccess;
}

}  // namespace

void addRenderCommand(CLI::App& app, Action& action) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* command = app.add_subcommand(
        "render",
        "render a work area offscreen to a PNG (the volume, and slices if asked, in the colour "
        "map and clip of --transfer, as the window colours them). A kriged work area is placed "
        "in its grid's coordinates, z up: its slices are given with --x, --y and --z, its array "
        "with --array; --inline, --crossline and --time are refused for it. The window's "
        "annotations are off unless asked (--axes, --north-arrow, --color-bar), so that the "
        "same command line gives the same image");
    command->add_option("workarea", o->workArea, "the work area folder")->required();
    command->add_option("-o,--output", o->output, "the PNG file to write")->required();
    command->add_option("--size", o->size, "image size WIDTHxHEIGHT (800x600)");
    command
        ->add_option("--azimuth", o->azimuth,
                     "degrees about the vertical: 0 looks from the first inline, 90 from the "
                     "last crossline (45)")
        ->check(CLI::Range(-360.0, 360.0));
    command->add_option("--elevation", o->elevation, "degrees above the horizontal (30)")
        ->check(CLI::Range(-89.0, 89.0));
    command->add_option("--renderer", o->renderer, "improved, vtk-fixed, vtk-gpu or reference")
        ->check(CLI::IsMember({"improved", "vtk-fixed", "vtk-gpu", "reference"}));
    command
        ->add_option("--sample-distance", o->sampleDistance,
                     "world distance between samples along a ray (0: half the smallest spacing)")
        ->check(CLI::Range(0.0, 1e9));
    command->add_option("--transfer", o->transfer,
                        "a preset (seismic-strong, seismic-soft, grey-strong, opaque, "
                        "transparent) or a preset JSON file");
    // One value (or a comma list) per occurrence, so that a slice option never swallows the
    // work area; repeated, it adds more slices.
    command
        ->add_option("--inline", o->inlineNumbers,
                     "inline sections at these inline numbers (comma-separated; may be given "
                     "again: --inline 1010 --inline 1050)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command
        ->add_option("--crossline", o->crosslineNumbers,
                     "crossline sections at these crossline numbers (as --inline)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command
        ->add_option("--time", o->times,
                     "time slices at these times (ms; depth for a depth survey; as --inline)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command
        ->add_option("--random-line", o->randomLines,
                     "a random line through the nodes IL,XL:IL,XL[:IL,XL...] (line numbers; "
                     "kriged work areas: X,Y grid coordinates); may be given again")
        ->allow_extra_args(false);
    command
        ->add_option("--x", o->x,
                     "kriged work areas: sections of constant x at these x (grid coordinates; as "
                     "--inline)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command
        ->add_option("--y", o->y,
                     "kriged work areas: sections of constant y at these y (grid coordinates; as "
                     "--inline)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command
        ->add_option("--z", o->z,
                     "kriged work areas: horizontal slices at these z (grid coordinates, "
                     "elevation: up is positive; as --inline)")
        ->delimiter(',')
        ->allow_extra_args(false);
    command->add_flag("--no-volume", o->noVolume, "the slices only, without the volume rendering");
    // Off by default, unlike the window's north arrow and colour bar, so that a script's
    // images stay as they were.
    command->add_flag("--axes", o->axes,
                      "annotated axes along the survey's edges (inline, crossline, time; x, y, z)");
    command->add_flag("--north-arrow", o->northArrow,
                      "a north arrow in the lower left corner (surveys with map coordinates and "
                      "kriged work areas)");
    command->add_flag("--color-bar", o->colorBar,
                      "a colour bar of the slices' colour map (the volume's without slices), "
                      "with its range and the array's name");
    command->add_option("--array", o->array,
                        "kriged work areas: the array shown (estimate or formation, variance, "
                        "probability, rounded_code; default: the estimate)");
    command->add_flag("--interactive", o->interactive,
                      "render as the window does while the camera moves (its level of detail "
                      "for the frame budget of 25 frames a second, fitted to a still frame "
                      "rendered first)");
    command->add_flag("--orbit", o->orbit,
                      "turn the camera a full circle about the vertical over the --frames "
                      "frames, from --azimuth; ms_per_frame is their mean and the PNG the first");
    command
        ->add_option("--threads", o->threads,
                     "threads of every renderer, VTK's fixed-point mapper too (0: one per "
                     "core)")
        ->check(CLI::Range(0u, 1024u));
    command
        ->add_option("--memory", o->memoryMiB,
                     "MiB the improved renderer's quantised copies may take (default: a quarter "
                     "of the machine's memory); a survey whose copy does not fit renders from "
                     "its levels of detail")
        ->check(CLI::PositiveNumber);
    command->add_option("--frames", o->frames, "frames timed after one warm-up (1)")
        ->check(CLI::Range(1, 10000));
    command->add_option("--wells", o->wells,
                        "a well store (SQLite file or postgresql://): its wells drawn as tubes "
                        "(kriged work areas)");
    command->add_option("--well", o->wellNames, "only these wells of --wells (comma-separated)")
        ->delimiter(',');
    command->add_flag("--json", o->json, "print one JSON object");
    command->add_option("--reference", o->reference,
                        "a PNG to compare the rendering with (image metrics)");
    command
        ->add_option("--vertical-scale", o->verticalScale,
                     "world units per ms along time, or per unit of z of a kriged grid (0: the "
                     "vertical axis as long as the longer horizontal one)")
        ->check(CLI::Range(0.0, 1e9));
    command->callback([o, &action] {
        action = [o](std::ostream& out, std::ostream& err) {
            try {
                return runRender(*o, out, err);
            } catch (const UsageError& e) {
                err << "seis render: " << e.what() << "\n";
                return static_cast<int>(kUsage);
            }
        };
    });
}

}  // namespace seisview::tools
