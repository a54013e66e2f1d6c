#include "seisview/scene/Scene.h"

#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkVariant.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "SceneAnnotations.h"
#include "SectionProp.h"
#include "WellActors.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/VtkBridge.h"
#include "seisview/scene/VtkMappers.h"
#include "seisview/volume/WorkAreaHistogram.h"

namespace seisview::scene {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Every region of VTK's 27 cropping regions but the box in the middle (vtkVolumeMapper.h names
// the subvolume, fences and crosses, not this one).
constexpr int kCropInvertedSubVolume = 0x7ffffff & ~VTK_CROP_SUBVOLUME;

constexpr SliceAxis kSliceAxes[] = {SliceAxis::InLine, SliceAxis::CrossLine, SliceAxis::TimeSlice};

// The world axis (0 X inline or x, 1 Y crossline or y, 2 Z time or z) along a slice's normal.
int worldAxis(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::InLine:
            return 0;
        case SliceAxis::CrossLine:
            return 1;
        case SliceAxis::TimeSlice:
            return 2;
    }
    return 0;
}

struct Slice {
    SliceKind kind = SliceKind::Axis;
    SliceAxis axis = SliceAxis::InLine;  // Axis: its axis and index
    std::int64_t index = 0;
    SlicePlane plane;            // Plane: a world point and the unit normal
    std::vector<MapNode> nodes;  // RandomLine
    volume::Section section;     // what it samples now
    ColorMap colorMap;
    vtkNew<vtkImageProperty> property;
    vtkSmartPointer<vtkLookupTable> table;
    std::unique_ptr<SectionProp> drawn;
};

void checkNodes(const std::vector<MapNode>& nodes) {
    if (nodes.empty()) {
        throw std::invalid_argument("a random line needs at least one node");
    }
    for (const MapNode& node : nodes) {
        if (!std::isfinite(node[0]) || !std::isfinite(node[1])) {
            throw std::invalid_argument("a random line's nodes must be finite positions");
        }
    }
}

std::array<double, 3> unit(const std::array<double, 3>& v, const char* what) {
    const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(length > 0.0) || !std::isfinite(length)) {
        throw std::invalid_argument(std::string(what) + " must be a non-zero, finite direction");
    }
    return {v[0] / length, v[1] / length, v[2] / length};
}

Scene::ValueStats statsOf(const volume::Volume& volume) {
    Scene::ValueStats stats;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    const volume::Volume::SequentialPass pass(volume);
    const float* v = volume.data();
    const std::uint64_t n = volume.dims().count();
    for (std::uint64_t i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) {
            ++stats.nonFinite;
            continue;
        }
        lo = std::min<double>(lo, v[i]);
        hi = std::max<double>(hi, v[i]);
    }
    if (lo <= hi) {
        stats.min = lo;
        stats.max = hi;
    }
    return stats;
}

// The kriging method the manifest records ("ordinary", "indicator", ...), or empty.
std::string krigingMethod(const workarea::Manifest& m) {
    const nlohmann::json k = nlohmann::json::parse(m.krigingJson, nullptr, false);
    if (k.is_object() && k.contains("method") && k["method"].is_string()) {
        return k["method"].get<std::string>();
    }
    return {};
}

}  // namespace

const char* rendererName(RendererKind kind) {
    switch (kind) {
        case RendererKind::Improved:
            return "improved";
        case RendererKind::VtkFixed:
            return "vtk-fixed";
        case RendererKind::VtkGpu:
            return "vtk-gpu";
    }
    return "?";
}

std::optional<RendererKind> rendererFromName(const std::string& name) {
    for (RendererKind k : {RendererKind::Improved, RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        if (name == rendererName(k)) {
            return k;
        }
    }
    return std::nullopt;
}

struct Scene::Impl {
    volume::OpenWorkArea workArea;
    Options options;
    SurveyFrame frame;
    AmplitudeRange amplitudes;
    vtkSmartPointer<vtkImageData> image;
    // A kriged work area's arrays: which is shown, each one's range once worked out, and for
    // VTK's mappers a copy of the shown one without NaN where it has any.
    bool kriged = false;
    std::vector<std::string> arrayNames;
    std::size_t shown = 0;
    std::vector<std::optional<ValueStats>> stats;
    std::vector<int> formationCodes;
    std::vector<render::Rgb> formationColours;  // one per code (formationColors)
    std::vector<bool> categoricalArrays;
    vtkSmartPointer<vtkImageData> finiteImage;
    double nanValue = 0.0;  // what NaN are in finiteImage: far below the range, transparent
    std::optional<TransferPreset> preset;
    vtkSmartPointer<vtkScalarBarActor> legend;
    vtkSmartPointer<vtkLookupTable> legendTable;
    bool legendWanted = true;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkMatrix4x4> dataToWorld;
    WellActors wellActors{renderer};  // after the renderer: its props leave it first

    std::map<SliceId, std::unique_ptr<Slice>> slices;
    SliceId nextSlice = 1;
    std::array<std::optional<SliceId>, 3> primary;

    vtkNew<vtkVolume> volume;
    vtkNew<vtkVolumeProperty> property;
    std::unique_ptr<SceneAnnotations> annotations;  // reads `frame`; leaves the renderer first
    vtkSmartPointer<ImprovedVolumeMapper> improved;
    vtkSmartPointer<vtkFixedPointVolumeRayCastMapper> fixed;
    vtkSmartPointer<vtkGPUVolumeRayCastMapper> gpu;
    RendererKind kind = RendererKind::Improved;
    render::TransferFunction transfer;
    double sampleDistance = 0.0;
    double interactiveImageSampleDistance = 2.0;
    double interactiveSampleDistanceFactor = 2.0;
    bool interactiveAdaptive = true;
    std::optional<IndexBox> box;
    bool boxInverted = false;
    std::vector<ClipPlane> clipPlanes;
    bool clipSlices = false;
    std::vector<SliceId> boxSlices;
    double azimuthDeg = 45.0;
    double elevationDeg = 30.0;

    Slice& slice(SliceId id) {
        const auto found = slices.find(id);
        if (found == slices.end()) {
            throw std::invalid_argument("no slice " + std::to_string(id) + " in the scene");
        }
        return *found->second;
    }
    const Slice& slice(SliceId id) const { return const_cast<Impl*>(this)->slice(id); }
    const Slice& axisSlice(SliceId id) const;  // throws std::logic_error for another kind
    SliceId add(std::unique_ptr<Slice> slice);

    double smallestSpacing() const {
        const std::array<double, 3> h = frame.dataSpacing();  // the same three for seismic
        return std::min({h[2], h[1], h[0]});
    }

    const volume::Volume& shownVolume() const {
        return shown == 0 ? workArea.volume : workArea.arrays[shown - 1].second;
    }
    const ValueStats& shownStats() {
        std::optional<ValueStats>& known = stats[shown];
        if (!known) {
            known = statsOf(shownVolume());
        }
        return *known;
    }
    bool categorical() const { return kriged && categoricalArrays[shown]; }
    // NaN in the shown kriged array: VTK's mappers and the slices need to be told.
    bool hasNonFinite() const { return kriged && stats[shown] && stats[shown]->nonFinite > 0; }

    // Read with the work area, or worked out from an older one's volume on the first clip.
    const workarea::AmplitudeHistogram& histogram() { return volume::amplitudeHistogram(workArea); }

    AmplitudeRange shownRange() {
        if (!kriged) {
            return defaultAmplitudeRange(histogram());
        }
        if (categorical()) {
            return categoricalColorMap(formationCodes, formationColours).range;
        }
        const ValueStats& v = shownStats();
        if (!(v.max > v.min)) {  // constant (or nothing finite): a unit range about it
            return {v.min - 0.5, v.max + 0.5};
        }
        return {v.min, v.max};
    }

    ColorMap defaultColorMap() const {
        return categorical() ? categoricalColorMap(formationCodes, formationColours)
                             : ColorMap{ColorMapName::Seismic, amplitudes};
    }

    // The image data that VTK's mappers render: the shown array, or its copy with NaN replaced
    // by a value below its range (their classification of NaN is undefined). Ten spans below:
    // interpolated between it and a node with a value, a sample reaches the range only in the
    // last tenth of the cell, so the see-through stand-in leaves a thin edge only, and the
    // mappers' tables (over the stand-in and the range) still give the range a tenth of theirs.
    vtkImageData* vtkInput() {
        if (!hasNonFinite()) {
            return image;
        }
        if (finiteImage == nullptr) {
            const ValueStats& v = shownStats();
            nanValue = v.min - 10.0 * nanSpan();
            finiteImage = vtkSmartPointer<vtkImageData>::New();
            finiteImage->CopyStructure(image);
            vtkNew<vtkFloatArray> values;
            values->SetName(shownArrayName().c_str());
            const std::uint64_t n = shownVolume().dims().count();
            values->SetNumberOfValues(static_cast<vtkIdType>(n));
            const float* from = shownVolume().data();
            float* to = values->GetPointer(0);
            const auto replacement = static_cast<float>(nanValue);
            for (std::uint64_t i = 0; i < n; ++i) {
                to[i] = std::isfinite(from[i]) ? from[i] : replacement;
            }
            finiteImage->GetPointData()->SetScalars(values);
        }
        return finiteImage;
    }
    const std::string& shownArrayName() const { return arrayNames[shown]; }
    double nanSpan() {
        const ValueStats& v = shownStats();
        return v.max > v.min ? v.max - v.min : std::max(1.0, std::fabs(v.min));
    }

    // The transfer function with the NaN stand-in made transparent: opacity 0 from it to just
    // below the finite minimum, then the function's own opacity from the minimum on, so that no
    // finite sample changes (only VTK's mappers ever meet the stand-in; ours skips NaN).
    render::TransferFunction guarded(const render::TransferFunction& t) {
        if (!hasNonFinite() || t.opacity.points().empty()) {
            return t;
        }
        (void)vtkInput();  // sets nanValue
        const double low = shownStats().min;
        render::TransferFunction g;
        g.color = t.color;
        g.unitDistance = t.unitDistance;
        g.opacity.addPoint(nanValue, 0.0);
        g.opacity.addPoint(low - 0.01 * nanSpan(), 0.0);
        g.opacity.addPoint(low, t.opacity.evaluate(low));
        for (const auto& point : t.opacity.points()) {
            if (point.x > low) {
                g.opacity.addPoint(point.x, point.opacity);
            }
        }
        return g;
    }

    void updateLegend() {
        const bool show = categorical() && legendWanted;
        if (show && legend == nullptr) {
            const workarea::Manifest& m = workArea.manifest;
            legendTable = vtkSmartPointer<vtkLookupTable>::New();
            legendTable->IndexedLookupOn();
            legendTable->SetNumberOfTableValues(static_cast<vtkIdType>(m.formations.size()));
            for (std::size_t i = 0; i < m.formations.size(); ++i) {
                const render::Rgb c = formationColours[i];
                legendTable->SetTableValue(static_cast<vtkIdType>(i), c.r, c.g, c.b, 1.0);
                legendTable->SetAnnotation(
                    vtkVariant(m.formations[i].code),
                    std::to_string(m.formations[i].code) + " " + m.formations[i].name);
            }
            legendTable->Build();
            legend = vtkSmartPointer<vtkScalarBarActor>::New();
            legend->SetLookupTable(legendTable);
            legend->SetTitle("Formation");
            legend->DrawAnnotationsOn();
            legend->SetNumberOfLabels(0);
            legend->SetPosition(0.88, 0.15);
            legend->SetWidth(0.1);
            legend->SetHeight(0.7);
            legend->SetMaximumWidthInPixels(180);
            renderer->AddActor2D(legend);
        }
        if (legend != nullptr) {
            legend->SetVisibility(show ? 1 : 0);
        }
    }
    // What the colour bar shows: the first shown of the primary slices, else the first shown
    // slice, else the volume's colours; nothing for formation codes, which the legend names.
    std::optional<ColorBarContent> colorBarContent() const {
        if (categorical()) {
            return std::nullopt;
        }
        std::string title = shownArrayName();
        if (!title.empty()) {
            title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
        }
        const Slice* chosen = nullptr;
        for (const std::optional<SliceId>& id : primary) {
            const auto found = id ? slices.find(*id) : slices.end();
            if (found != slices.end() && found->second->drawn->visible()) {
                chosen = found->second.get();
                break;
            }
        }
        for (auto i = slices.begin(); chosen == nullptr && i != slices.end(); ++i) {
            if (i->second->drawn->visible()) {
                chosen = i->second.get();
            }
        }
        if (chosen != nullptr) {
            return ColorBarContent{chosen->colorMap, title};
        }
        const auto& points = transfer.color.points();
        if (points.size() < 2 || !(points.back().x > points.front().x)) {
            return std::nullopt;
        }
        const double lo = points.front().x;
        const double span = points.back().x - lo;
        ColorStops stops;
        for (const auto& point : points) {
            stops.push_back({(point.x - lo) / span, point.color});
        }
        stops.back().fraction = 1.0;
        return ColorBarContent{ColorMap(stops, {lo, points.back().x}), title};
    }

    double effectiveSampleDistance() const {
        return sampleDistance > 0.0 ? sampleDistance : 0.5 * smallestSpacing();
    }

    vtkVolumeMapper* mapper() const {
        switch (kind) {
            case RendererKind::Improved:
                return improved;
            case RendererKind::VtkFixed:
                return fixed;
            case RendererKind::VtkGpu:
                return gpu;
        }
        return nullptr;
    }

    void makeMapper(RendererKind k) {
        const auto d = static_cast<float>(effectiveSampleDistance());
        if (k == RendererKind::Improved && improved == nullptr) {
            improved = vtkSmartPointer<ImprovedVolumeMapper>::New();  // skips NaN itself
            improved->SetInputData(image);
            improved->SetNumberOfThreads(static_cast<int>(options.threads));
            improved->SetMemoryBudget(options.memoryBudget);
        } else if (k == RendererKind::VtkFixed && fixed == nullptr) {
            fixed = vtkFixedPointVolumeRayCastMapper::SafeDownCast(
                makeVtkVolumeMapper(k, vtkInput(), d, options.threads));
        } else if (k == RendererKind::VtkGpu && gpu == nullptr) {
            gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(
                makeVtkVolumeMapper(k, vtkInput(), d, options.threads));
        }
        if (improved != nullptr) {
            improved->SetSampleDistance(sampleDistance > 0.0 ? sampleDistance : 0.0);
            improved->SetInteractiveImageSampleDistance(interactiveImageSampleDistance);
            improved->SetInteractiveSampleDistanceFactor(interactiveSampleDistanceFactor);
            improved->SetInteractiveAdaptive(interactiveAdaptive ? 1 : 0);
        }
        setVtkSampleDistance(fixed, d);
        setVtkSampleDistance(gpu, d);
        applyBox();
    }

    void applyBox() {
        for (vtkVolumeMapper* m :
             {static_cast<vtkVolumeMapper*>(improved), static_cast<vtkVolumeMapper*>(fixed),
              static_cast<vtkVolumeMapper*>(gpu)}) {
            if (m == nullptr) {
                continue;
            }
            vtkNew<vtkPlaneCollection> planes;
            for (const ClipPlane& c : clipPlanes) {
                vtkNew<vtkPlane> plane;  // keeps the side its normal points to, in the world
                plane->SetOrigin(c.point.data());
                plane->SetNormal(c.normal.data());
                planes->AddItem(plane);
            }
            m->SetClippingPlanes(clipPlanes.empty() ? nullptr : planes.GetPointer());
            if (!box) {
                m->CroppingOff();
                continue;
            }
            // In the image data's coordinates: index times spacing (origin 0).
            const std::array<double, 3> h = frame.dataSpacing();
            m->SetCroppingRegionPlanes(h[0] * static_cast<double>(box->samples[0]),
                                       h[0] * static_cast<double>(box->samples[1]),
                                       h[1] * static_cast<double>(box->crosslines[0]),
                                       h[1] * static_cast<double>(box->crosslines[1]),
                                       h[2] * static_cast<double>(box->inlines[0]),
                                       h[2] * static_cast<double>(box->inlines[1]));
            if (boxInverted) {
                m->SetCroppingRegionFlags(kCropInvertedSubVolume);
            } else {
                m->SetCroppingRegionFlagsToSubVolume();
            }
            m->CroppingOn();
        }
    }

    // The box or the planes changed: the mappers are told, clipped slices sampled again.
    void clipChanged() {
        applyBox();
        if (clipSlices) {
            for (auto& [id, slice] : slices) {
                resample(*slice);
            }
        }
    }

    // Whether an index point is kept by the volume box and the clip planes.
    bool keptByClip(const volume::IndexPoint& p) const {
        if (box) {
            // The faces are kept either way, so that slices on them (the box between slices)
            // stay.
            const double slack = boxInverted ? -1e-9 : 1e-9;
            const bool inside = p[0] >= static_cast<double>(box->samples[0]) - slack &&
                                p[0] <= static_cast<double>(box->samples[1]) + slack &&
                                p[1] >= static_cast<double>(box->crosslines[0]) - slack &&
                                p[1] <= static_cast<double>(box->crosslines[1]) + slack &&
                                p[2] >= static_cast<double>(box->inlines[0]) - slack &&
                                p[2] <= static_cast<double>(box->inlines[1]) + slack;
            if (inside == boxInverted) {
                return false;
            }
        }
        if (clipPlanes.empty()) {
            return true;
        }
        const std::array<double, 3> w = frame.worldOf(p[0], p[1], p[2]);
        for (const ClipPlane& c : clipPlanes) {
            const double side = c.normal[0] * (w[0] - c.point[0]) +
                                c.normal[1] * (w[1] - c.point[1]) +
                                c.normal[2] * (w[2] - c.point[2]);
            if (side < 0.0) {
                return false;
            }
        }
        return true;
    }

    // Samples the slice's section again (after a move, another array shown, a new clip) and
    // redraws it.
    void resample(Slice& slice) {
        const volume::Dims& dims = workArea.volume.dims();
        switch (slice.kind) {
            case SliceKind::Axis:
                slice.section = frame.axisSection(dims, slice.axis, slice.index);
                break;
            case SliceKind::Plane:
                slice.section = volume::planeSection(dims, frame.indexMetric(),
                                                     frame.indexOf(slice.plane.point),
                                                     frame.sectionPlaneAxes(slice.plane.normal));
                break;
            case SliceKind::RandomLine: {
                std::vector<volume::IndexPoint> at;
                for (const MapNode& node : slice.nodes) {
                    at.push_back(frame.mapIndexOf(node[0], node[1]));
                }
                slice.section = volume::randomLineSection(dims, frame.indexMetric(),
                                                          frame.verticalDataAxis(), at);
                break;
            }
        }
        std::vector<float> values = volume::sampleSection(shownVolume(), slice.section);
        if (clipSlices && (box || !clipPlanes.empty())) {
            for (std::int64_t c = 0; c < slice.section.columnCount(); ++c) {
                for (std::int64_t r = 0; r < slice.section.rows; ++r) {
                    if (!keptByClip(slice.section.pointAt(c, static_cast<double>(r)))) {
                        values[static_cast<std::size_t>(c * slice.section.rows + r)] =
                            std::numeric_limits<float>::quiet_NaN();
                    }
                }
            }
        }
        slice.drawn->show(slice.section, values, frame);
    }

    void followSlices() {
        if (boxSlices.empty()) {
            return;
        }
        const volume::Dims& d = workArea.volume.dims();
        IndexBox b{{0, d.samples - 1}, {0, d.crosslines - 1}, {0, d.inlines - 1}};
        const std::array<std::array<std::int64_t, 2>*, 3> byDataAxis = {&b.samples, &b.crosslines,
                                                                        &b.inlines};
        for (SliceAxis axis : kSliceAxes) {
            std::vector<std::int64_t> at;
            for (SliceId id : boxSlices) {
                const auto found = slices.find(id);
                if (found != slices.end() && found->second->kind == SliceKind::Axis &&
                    found->second->axis == axis) {
                    at.push_back(found->second->index);
                }
            }
            if (at.size() < 2) {
                continue;
            }
            const auto [lo, hi] = std::minmax_element(at.begin(), at.end());
            *byDataAxis[static_cast<std::size_t>(frame.dataAxis(axis))] = {*lo, *hi};
        }
        box = b;
        clipChanged();
    }

    void updateSliceTable(Slice& s) {
        s.table = vtkSmartPointer<vtkLookupTable>::Take(newLookupTable(s.colorMap));
        // NaN: no estimate, outside the volume or clipped away. See through it.
        s.table->SetNanColor(0.0, 0.0, 0.0, 0.0);
        s.property->SetLookupTable(s.table);
        s.property->UseLookupTableScalarRangeOn();
    }

    std::array<double, 6> worldBounds() const {
        const volume::Dims& d = workArea.volume.dims();
        const double last[3] = {static_cast<double>(d.samples - 1),
                                static_cast<double>(d.crosslines - 1),
                                static_cast<double>(d.inlines - 1)};
        std::array<double, 6> b{};
        for (int corner = 0; corner < 8; ++corner) {  // a rotated survey's corners all count
            const auto w = frame.worldOf((corner & 1) ? last[0] : 0.0, (corner & 2) ? last[1] : 0.0,
                                         (corner & 4) ? last[2] : 0.0);
            for (int a = 0; a < 3; ++a) {
                b[2 * a] = corner == 0 ? w[a] : std::min(b[2 * a], w[a]);
                b[2 * a + 1] = corner == 0 ? w[a] : std::max(b[2 * a + 1], w[a]);
            }
        }
        return b;
    }

    void lookFrom(const std::array<double, 3>& direction, const std::array<double, 3>& up) {
        const std::array<double, 6> bounds = worldBounds();
        vtkCamera* camera = renderer->GetActiveCamera();
        const double centre[3] = {0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                                  0.5 * (bounds[4] + bounds[5])};
        camera->SetFocalPoint(centre);
        camera->SetPosition(centre[0] + direction[0], centre[1] + direction[1],
                            centre[2] + direction[2]);
        camera->SetViewUp(up[0], up[1], up[2]);
        camera->SetViewAngle(30.0);
        camera->ParallelProjectionOff();
        double b[6];
        std::copy(bounds.begin(), bounds.end(), b);
        renderer->ResetCamera(b);  // keeps the direction, fits the distance
        // The volume framed, the wells beyond it not clipped.
        const std::array<double, 6> drawn = wellActors.boundsWith(bounds);
        std::copy(drawn.begin(), drawn.end(), b);
        renderer->ResetCameraClippingRange(b);
    }
};

Scene::Scene(volume::OpenWorkArea workArea) : Scene(std::move(workArea), Options{}) {}

Scene::Scene(volume::OpenWorkArea workArea, const Options& options)
    : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    if (workArea.volume.empty()) {
        throw std::invalid_argument(workArea.path + ": the work area has no volume");
    }
    s.workArea = std::move(workArea);
    s.options = options;
    s.frame = SurveyFrame::fromManifest(
        s.workArea.manifest, options.verticalScale > 0.0
                                 ? options.verticalScale
                                 : SurveyFrame::automaticVerticalScale(s.workArea.manifest));
    const volume::Dims& d = s.workArea.volume.dims();
    const std::array<std::int64_t, 3> n = {d.samples, d.crosslines, d.inlines};
    for (SliceAxis axis : kSliceAxes) {
        if (n[static_cast<std::size_t>(s.frame.dataAxis(axis))] != s.frame.count(axis)) {
            throw std::invalid_argument(s.workArea.path +
                                        ": the volume's size differs from the manifest's axes");
        }
    }
    const workarea::Manifest& m = s.workArea.manifest;
    s.kriged = m.kind == workarea::WorkAreaKind::Kriged;
    s.arrayNames.push_back(m.volume.array);
    for (const auto& [name, values] : s.workArea.arrays) {
        if (values.dims().samples != d.samples || values.dims().crosslines != d.crosslines ||
            values.dims().inlines != d.inlines) {
            throw std::invalid_argument(s.workArea.path + ": the array " + name +
                                        " differs in size from the volume");
        }
        s.arrayNames.push_back(name);
    }
    s.stats.resize(s.arrayNames.size());
    // The estimate's range is in the manifest; the other arrays' are worked out when shown.
    s.stats[0] = ValueStats{m.statistics.min, m.statistics.max, m.statistics.nonFinite};
    for (const workarea::Formation& f : m.formations) {
        s.formationCodes.push_back(f.code);
    }
    s.formationColours = formationColors(m.formations);
    const bool indicator = krigingMethod(m) == "indicator" || m.volume.array == "formation";
    for (std::size_t i = 0; i < s.arrayNames.size(); ++i) {
        s.categoricalArrays.push_back(
            !s.formationCodes.empty() &&
            ((i == 0 && indicator) || (i > 0 && s.arrayNames[i] == "rounded_code")));
    }
    s.amplitudes = s.shownRange();
    s.image = vtkSmartPointer<vtkImageData>::Take(newImageDataOver(s.workArea.volume));
    const std::array<double, 3> spacing = s.frame.dataSpacing();
    s.image->SetSpacing(spacing[0], spacing[1], spacing[2]);
    s.dataToWorld->DeepCopy(s.frame.dataToWorld().data());

    s.renderer->SetBackground(0.0, 0.0, 0.0);
    s.volume->SetUserMatrix(s.dataToWorld);
    s.volume->SetProperty(s.property);
    s.makeMapper(RendererKind::Improved);
    s.volume->SetMapper(s.improved);
    s.renderer->AddVolume(s.volume);
    setTransferPreset(*builtInPreset("seismic-strong"));

    if (options.threeSlices) {
        for (SliceAxis axis : kSliceAxes) {
            s.primary[static_cast<std::size_t>(worldAxis(axis))] =
                addSlice(axis, s.frame.count(axis) / 2);
        }
    }
    s.updateLegend();
    s.annotations = std::make_unique<SceneAnnotations>(s.renderer, s.frame, d,
                                                       [&s] { return s.colorBarContent(); });
    resetCamera();
}

Scene::~Scene() {
    impl_->renderer->RemoveAllViewProps();
}

vtkRenderer* Scene::renderer() const {
    return impl_->renderer;
}
const volume::OpenWorkArea& Scene::workArea() const {
    return impl_->workArea;
}
void Scene::setMemoryBudget(std::uint64_t bytes) {
    impl_->options.memoryBudget = bytes;
    if (impl_->improved != nullptr) {
        impl_->improved->SetMemoryBudget(bytes);
    }
}
std::uint64_t Scene::memoryBudget() const {
    return impl_->options.memoryBudget;
}
void Scene::useSliceCopy(std::shared_ptr<const volume::SliceCopy> copy) {
    if (!impl_->kriged && copy != nullptr) {
        impl_->workArea.volume = impl_->workArea.volume.withSliceCopy(std::move(copy));
    }
}
const SurveyFrame& Scene::frame() const {
    return impl_->frame;
}
vtkImageData* Scene::imageData() const {
    return impl_->image;
}
AmplitudeRange Scene::amplitudeRange() const {
    return impl_->amplitudes;
}

// --- Arrays ---------------------------------------------------------------------------------

std::vector<std::string> Scene::arrayNames() const {
    return impl_->arrayNames;
}
const std::string& Scene::shownArray() const {
    return impl_->shownArrayName();
}
const volume::Volume& Scene::shownVolume() const {
    return impl_->shownVolume();
}
Scene::ValueStats Scene::valueStats() const {
    return impl_->shownStats();
}
bool Scene::categorical() const {
    return impl_->categorical();
}
ColorMap Scene::defaultColorMap() const {
    return impl_->defaultColorMap();
}

ColorMap Scene::volumeColorMap(const TransferPreset& preset) const {
    Impl& s = *impl_;
    if (s.categorical()) {
        return categoricalColorMap(s.formationCodes, s.formationColours);
    }
    if (s.kriged) {  // not amplitudes about zero: the whole range, no clip
        return {preset.colorMap, s.amplitudes};
    }
    return {preset.colorMap, defaultAmplitudeRange(s.histogram(), preset.clipPercentile)};
}

const workarea::AmplitudeHistogram& Scene::amplitudeHistogram() const {
    return impl_->histogram();
}

void Scene::showArray(const std::string& name) {
    Impl& s = *impl_;
    const auto found = std::find(s.arrayNames.begin(), s.arrayNames.end(), name);
    if (found == s.arrayNames.end()) {
        throw std::invalid_argument(s.workArea.path + ": no array '" + name + "'");
    }
    const auto index = static_cast<std::size_t>(found - s.arrayNames.begin());
    if (index == s.shown) {
        return;
    }
    const bool wasCategorical = s.categorical();
    s.shown = index;
    (void)s.shownStats();  // worked out once, before anything uses the range
    s.amplitudes = s.shownRange();
    s.image = vtkSmartPointer<vtkImageData>::Take(newImageDataOver(s.shownVolume()));
    const std::array<double, 3> spacing = s.frame.dataSpacing();
    s.image->SetSpacing(spacing[0], spacing[1], spacing[2]);
    s.finiteImage = nullptr;
    if (s.improved != nullptr) {
        s.improved->SetInputData(s.image);
    }
    if (s.fixed != nullptr) {
        s.fixed->SetInputData(s.vtkInput());
    }
    if (s.gpu != nullptr) {
        s.gpu->SetInputData(s.vtkInput());
    }
    const bool codesChanged = wasCategorical != s.categorical();
    for (auto& [id, slice] : s.slices) {
        s.resample(*slice);
        slice->colorMap = codesChanged || s.categorical()
                              ? s.defaultColorMap()
                              : ColorMap{slice->colorMap.stops, s.amplitudes};
        s.updateSliceTable(*slice);
    }
    if (s.preset) {
        setTransferPreset(*s.preset);
    } else {
        setTransferFunction(s.transfer);  // guarded for this array's NaN
    }
    s.updateLegend();
}

void Scene::setLegendVisible(bool visible) {
    impl_->legendWanted = visible;
    impl_->updateLegend();
}
bool Scene::legendVisible() const {
    return impl_->legend != nullptr && impl_->legend->GetVisibility() != 0;
}

// --- Slices ---------------------------------------------------------------------------------

SliceId Scene::addSlice(SliceAxis axis, std::int64_t index) {
    auto slice = std::make_unique<Slice>();
    slice->kind = SliceKind::Axis;
    slice->axis = axis;
    slice->index = std::clamp<std::int64_t>(index, 0, impl_->frame.count(axis) - 1);
    return impl_->add(std::move(slice));
}

SliceId Scene::addSliceAt(SliceAxis axis, double surveyValue) {
    return addSlice(axis, std::llround(impl_->frame.indexOf(axis, surveyValue)));
}

SliceId Scene::addPlane(const SlicePlane& plane) {
    auto slice = std::make_unique<Slice>();
    slice->kind = SliceKind::Plane;
    slice->plane = {plane.point, unit(plane.normal, "a plane's normal")};
    return impl_->add(std::move(slice));
}

SliceId Scene::addRandomLine(const std::vector<MapNode>& nodes) {
    checkNodes(nodes);
    auto slice = std::make_unique<Slice>();
    slice->kind = SliceKind::RandomLine;
    slice->nodes = nodes;
    return impl_->add(std::move(slice));
}

SliceId Scene::Impl::add(std::unique_ptr<Slice> slice) {
    slice->colorMap = defaultColorMap();
    slice->property->SetInterpolationTypeToNearest();  // a sample is a sample: no smoothing
    slice->property->SetOpacity(1.0);
    updateSliceTable(*slice);
    slice->drawn = std::make_unique<SectionProp>(renderer, slice->property);
    resample(*slice);
    const SliceId id = nextSlice++;
    slices.emplace(id, std::move(slice));
    return id;
}

void Scene::removeSlice(SliceId id) {
    Impl& s = *impl_;
    (void)s.slice(id);  // throws for an unknown slice
    s.slices.erase(id);
    for (auto& p : s.primary) {
        if (p == id) {
            p.reset();
        }
    }
    const auto inBox = std::find(s.boxSlices.begin(), s.boxSlices.end(), id);
    if (inBox != s.boxSlices.end()) {
        s.boxSlices.erase(inBox);
        s.followSlices();
    }
}

std::vector<SliceId> Scene::slices() const {
    std::vector<SliceId> ids;
    for (const auto& [id, slice] : impl_->slices) {
        ids.push_back(id);
    }
    return ids;
}

std::vector<SliceId> Scene::slices(SliceAxis axis) const {
    std::vector<SliceId> ids;
    for (const auto& [id, slice] : impl_->slices) {
        if (slice->kind == SliceKind::Axis && slice->axis == axis) {
            ids.push_back(id);
        }
    }
    return ids;
}

std::optional<SliceId> Scene::primarySlice(SliceAxis axis) const {
    return impl_->primary[static_cast<std::size_t>(worldAxis(axis))];
}

bool Scene::hasSlice(SliceId id) const {
    return impl_->slices.count(id) != 0;
}

SliceKind Scene::sliceKind(SliceId id) const {
    return impl_->slice(id).kind;
}

const Slice& Scene::Impl::axisSlice(SliceId id) const {
    const Slice& s = slice(id);
    if (s.kind != SliceKind::Axis) {
        throw std::logic_error("slice " + std::to_string(id) + " is not an axis slice");
    }
    return s;
}

SliceAxis Scene::sliceAxis(SliceId id) const {
    return impl_->axisSlice(id).axis;
}
std::int64_t Scene::sliceIndex(SliceId id) const {
    return impl_->axisSlice(id).index;
}
double Scene::slicePosition(SliceId id) const {
    const Slice& slice = impl_->axisSlice(id);
    return impl_->frame.surveyValueOf(slice.axis, static_cast<double>(slice.index));
}

void Scene::setSliceIndex(SliceId id, std::int64_t index) {
    Impl& s = *impl_;
    Slice& slice = const_cast<Slice&>(s.axisSlice(id));
    const std::int64_t clamped = std::clamp<std::int64_t>(index, 0, s.frame.count(slice.axis) - 1);
    if (clamped == slice.index && !slice.section.empty()) {
        return;
    }
    slice.index = clamped;
    s.resample(slice);
    if (std::find(s.boxSlices.begin(), s.boxSlices.end(), id) != s.boxSlices.end()) {
        s.followSlices();
    }
}

void Scene::setSlicePosition(SliceId id, double surveyValue) {
    const SliceAxis axis = sliceAxis(id);
    setSliceIndex(id, std::llround(impl_->frame.indexOf(axis, surveyValue)));
}

SlicePlane Scene::slicePlane(SliceId id) const {
    const Impl& s = *impl_;
    const Slice& slice = s.slice(id);
    switch (slice.kind) {
        case SliceKind::Plane:
            return slice.plane;
        case SliceKind::Axis: {
            std::array<double, 3> index{0.0, 0.0, 0.0};
            index[static_cast<std::size_t>(s.frame.dataAxis(slice.axis))] =
                static_cast<double>(slice.index);
            return {s.frame.worldOf(index[0], index[1], index[2]), sliceNormal(id)};
        }
        case SliceKind::RandomLine:
            break;
    }
    throw std::logic_error("slice " + std::to_string(id) + " is a random line, not a plane");
}

void Scene::setSlicePlane(SliceId id, const SlicePlane& plane) {
    Impl& s = *impl_;
    Slice& slice = s.slice(id);
    if (slice.kind != SliceKind::Plane) {
        throw std::logic_error("slice " + std::to_string(id) + " is not an oblique plane");
    }
    slice.plane = {plane.point, unit(plane.normal, "a plane's normal")};
    s.resample(slice);
}

const std::vector<MapNode>& Scene::randomLineNodes(SliceId id) const {
    const Slice& slice = impl_->slice(id);
    if (slice.kind != SliceKind::RandomLine) {
        throw std::logic_error("slice " + std::to_string(id) + " is not a random line");
    }
    return slice.nodes;
}

void Scene::setRandomLineNodes(SliceId id, const std::vector<MapNode>& nodes) {
    Impl& s = *impl_;
    Slice& slice = s.slice(id);
    if (slice.kind != SliceKind::RandomLine) {
        throw std::logic_error("slice " + std::to_string(id) + " is not a random line");
    }
    checkNodes(nodes);
    slice.nodes = nodes;
    s.resample(slice);
}

const volume::Section& Scene::sliceSection(SliceId id) const {
    return impl_->slice(id).section;
}

void Scene::moveSliceToWorldPoint(SliceId id, const std::array<double, 3>& world) {
    Impl& s = *impl_;
    Slice& slice = s.slice(id);
    if (slice.kind == SliceKind::Axis) {
        const std::array<double, 3> index = s.frame.indexOf(world);
        setSliceIndex(id,
                      std::llround(index[static_cast<std::size_t>(s.frame.dataAxis(slice.axis))]));
    } else if (slice.kind == SliceKind::Plane) {
        // Along the normal, onto the point.
        const std::array<double, 3>& n = slice.plane.normal;
        std::array<double, 3>& p = slice.plane.point;
        const double along =
            n[0] * (world[0] - p[0]) + n[1] * (world[1] - p[1]) + n[2] * (world[2] - p[2]);
        setSlicePlane(id, {{p[0] + along * n[0], p[1] + along * n[1], p[2] + along * n[2]}, n});
    }
    // A random line is moved by its nodes.
}

std::array<double, 3> Scene::sliceNormal(SliceId id) const {
    const Impl& s = *impl_;
    const Slice& slice = s.slice(id);
    switch (slice.kind) {
        case SliceKind::Axis:  // along its index axis, which a rotated survey turns on the map
            switch (slice.axis) {
                case SliceAxis::InLine:
                    return s.frame.inlineDirection();
                case SliceAxis::CrossLine:
                    return s.frame.crosslineDirection();
                case SliceAxis::TimeSlice:
                    return {0.0, 0.0, 1.0};
            }
            break;
        case SliceKind::Plane:
            return slice.plane.normal;
        case SliceKind::RandomLine:
            break;
    }
    // A random line's first segment, horizontal.
    if (slice.nodes.size() < 2) {
        return {1.0, 0.0, 0.0};
    }
    const auto a = s.frame.mapIndexOf(slice.nodes[0][0], slice.nodes[0][1]);
    const auto b = s.frame.mapIndexOf(slice.nodes[1][0], slice.nodes[1][1]);
    const auto wa = s.frame.worldOf(a[0], a[1], a[2]);
    const auto wb = s.frame.worldOf(b[0], b[1], b[2]);
    const double dx = wb[0] - wa[0];
    const double dy = wb[1] - wa[1];
    const double length = std::hypot(dx, dy);
    return length > 0.0 ? std::array<double, 3>{-dy / length, dx / length, 0.0}
                        : std::array<double, 3>{1.0, 0.0, 0.0};
}

void Scene::setSliceVisible(SliceId id, bool visible) {
    impl_->slice(id).drawn->setVisible(visible);
}
bool Scene::sliceVisible(SliceId id) const {
    return impl_->slice(id).drawn->visible();
}
void Scene::setSliceOpacity(SliceId id, double opacity) {
    impl_->slice(id).property->SetOpacity(std::clamp(opacity, 0.0, 1.0));
}
double Scene::sliceOpacity(SliceId id) const {
    return impl_->slice(id).property->GetOpacity();
}
void Scene::setSliceColorMap(SliceId id, const ColorMap& map) {
    Slice& slice = impl_->slice(id);
    slice.colorMap = map;
    impl_->updateSliceTable(slice);
}
ColorMap Scene::sliceColorMap(SliceId id) const {
    return impl_->slice(id).colorMap;
}
vtkProp3D* Scene::sliceProp(SliceId id) const {
    return impl_->slice(id).drawn->prop();
}
std::optional<SliceId> Scene::sliceOfProp(const vtkProp* prop) const {
    for (const auto& [id, slice] : impl_->slices) {
        if (slice->drawn->owns(prop)) {
            return id;
        }
    }
    return std::nullopt;
}

// --- Volume ---------------------------------------------------------------------------------

void Scene::setVolumeVisible(bool visible) {
    impl_->volume->SetVisibility(visible ? 1 : 0);
}
bool Scene::volumeVisible() const {
    return impl_->volume->GetVisibility() != 0;
}

void Scene::setRendererKind(RendererKind kind) {
    Impl& s = *impl_;
    s.makeMapper(kind);
    s.kind = kind;
    s.volume->SetMapper(s.mapper());
}
RendererKind Scene::rendererKind() const {
    return impl_->kind;
}
std::function<void(const render::QuantizeProgress&)> Scene::volumePreparation() {
    Impl& s = *impl_;
    if (s.kind != RendererKind::Improved || s.improved == nullptr) {
        return {};
    }
    return s.improved->GetPreparation(s.volume.GetPointer());
}

vtkVolume* Scene::volumeProp() const {
    return impl_->volume;
}

void Scene::setTransferFunction(const render::TransferFunction& transfer) {
    impl_->transfer = transfer;
    applyTransfer(impl_->guarded(transfer), impl_->property);
}
void Scene::setTransferPreset(const TransferPreset& preset) {
    if (impl_->kriged) {
        impl_->preset = preset;
    }
    const ColorMap map = volumeColorMap(preset);
    TransferPreset colored = preset;
    colored.colorMap = map.stops;
    setTransferFunction(makeTransferFunction(colored, map.range, impl_->smallestSpacing()));
}
const render::TransferFunction& Scene::transferFunction() const {
    return impl_->transfer;
}

void Scene::setSampleDistance(double distance) {
    if (!(distance >= 0.0) || !std::isfinite(distance)) {
        throw std::invalid_argument("the sample distance must be a finite number >= 0");
    }
    impl_->sampleDistance = distance;
    impl_->makeMapper(impl_->kind);
}
double Scene::sampleDistance() const {
    return impl_->effectiveSampleDistance();
}
void Scene::setInteractiveOptions(double imageSampleDistance, double sampleDistanceFactor,
                                  bool adaptive) {
    impl_->interactiveAdaptive = adaptive;
    impl_->interactiveImageSampleDistance = std::max(1.0, imageSampleDistance);
    impl_->interactiveSampleDistanceFactor = std::max(1.0, sampleDistanceFactor);
    impl_->makeMapper(impl_->kind);
}
void Scene::setInteractive(bool interactive) {
    vtkRenderWindow* window = impl_->renderer->GetRenderWindow();
    if (window != nullptr) {
        // As the window's interactor sets it while dragging, and its still rate.
        window->SetDesiredUpdateRate(interactive ? kInteractiveFrameRate : 0.0001);
    }
}

void Scene::setVolumeBox(const std::optional<IndexBox>& box) {
    Impl& s = *impl_;
    s.boxSlices.clear();
    if (box) {
        const volume::Dims& d = s.workArea.volume.dims();
        IndexBox b = *box;
        const auto clampRange = [](std::array<std::int64_t, 2>& r, std::int64_t n) {
            r[0] = std::clamp<std::int64_t>(r[0], 0, n - 1);
            r[1] = std::clamp<std::int64_t>(r[1], 0, n - 1);
            if (r[0] > r[1]) {
                std::swap(r[0], r[1]);
            }
        };
        clampRange(b.samples, d.samples);
        clampRange(b.crosslines, d.crosslines);
        clampRange(b.inlines, d.inlines);
        s.box = b;
    } else {
        s.box.reset();
    }
    s.clipChanged();
}
std::optional<IndexBox> Scene::volumeBox() const {
    return impl_->box;
}
void Scene::setVolumeBoxInverted(bool inverted) {
    impl_->boxInverted = inverted;
    impl_->clipChanged();
}
bool Scene::volumeBoxInverted() const {
    return impl_->boxInverted;
}
void Scene::setClipPlanes(const std::vector<ClipPlane>& planes) {
    std::vector<ClipPlane> kept;
    for (const ClipPlane& plane : planes) {
        kept.push_back({plane.point, unit(plane.normal, "a clip plane's normal")});
    }
    impl_->clipPlanes = std::move(kept);
    impl_->clipChanged();
}
const std::vector<ClipPlane>& Scene::clipPlanes() const {
    return impl_->clipPlanes;
}
void Scene::setSlicesClipped(bool clipped) {
    Impl& s = *impl_;
    if (clipped == s.clipSlices) {
        return;
    }
    s.clipSlices = clipped;
    for (auto& [id, slice] : s.slices) {
        s.resample(*slice);
    }
}
bool Scene::slicesClipped() const {
    return impl_->clipSlices;
}
void Scene::setVolumeBoxBetweenSlices(const std::vector<SliceId>& slices) {
    for (SliceId id : slices) {
        (void)impl_->slice(id);  // throws for an unknown slice
    }
    impl_->boxSlices = slices;
    impl_->followSlices();
}

// --- Camera ---------------------------------------------------------------------------------

void Scene::resetCamera() {
    setViewAngles(45.0, 30.0);
}

void Scene::setViewAngles(double azimuthDeg, double elevationDeg) {
    Impl& s = *impl_;
    s.azimuthDeg = azimuthDeg;
    s.elevationDeg = std::clamp(elevationDeg, -89.0, 89.0);
    const double az = azimuthDeg * kPi / 180.0;
    const double el = s.elevationDeg * kPi / 180.0;
    // Azimuth 0: on the first-inline side; 90: on the last-crossline side (along the survey's
    // own axes, whatever its rotation on the map).
    const std::array<double, 3> i = s.frame.inlineDirection();
    const std::array<double, 3> x = s.frame.crosslineDirection();
    const double a = -std::cos(el) * std::cos(az);
    const double b = std::cos(el) * std::sin(az);
    s.lookFrom({a * i[0] + b * x[0], a * i[1] + b * x[1], std::sin(el)}, {0.0, 0.0, 1.0});
}

void Scene::viewAlong(SliceAxis axis) {
    // The camera on the side from which the other line axis increases to the right, time down.
    const auto rightOfUp = [](const std::array<double, 3>& right) {
        return std::array<double, 3>{right[1], -right[0], 0.0};  // right x up
    };
    switch (axis) {
        case SliceAxis::InLine:  // crosslines increase to the right
            impl_->lookFrom(rightOfUp(impl_->frame.crosslineDirection()), {0.0, 0.0, 1.0});
            break;
        case SliceAxis::CrossLine:  // inlines increase to the right
            impl_->lookFrom(rightOfUp(impl_->frame.inlineDirection()), {0.0, 0.0, 1.0});
            break;
        case SliceAxis::TimeSlice:  // map view, north up
            impl_->lookFrom({0.0, 0.0, 1.0}, {0.0, 1.0, 0.0});
            break;
    }
}

// --- Annotations ----------------------------------------------------------------------------

void Scene::setAxesVisible(bool visible) {
    impl_->annotations->setAxesVisible(visible);
}
bool Scene::axesVisible() const {
    return impl_->annotations->axesVisible();
}
std::array<AxisAnnotation, 3> Scene::axisAnnotations() const {
    return impl_->annotations->axes();
}
void Scene::setNorthArrowVisible(bool visible) {
    impl_->annotations->setNorthArrowVisible(visible);
}
bool Scene::northArrowVisible() const {
    return impl_->annotations->northArrowVisible();
}
void Scene::setColorBarVisible(bool visible) {
    impl_->annotations->setColorBarVisible(visible);
}
bool Scene::colorBarVisible() const {
    return impl_->annotations->colorBarVisible();
}
vtkScalarBarActor* Scene::colorBar() const {
    return impl_->annotations->colorBar();
}

// --- Wells ----------------------------------------------------------------------------------

void Scene::setWells(std::vector<WellDisplay> wells) {
    Impl& s = *impl_;
    if (!s.frame.georeferenced()) {
        throw std::logic_error("the survey has no coordinates: wells cannot be placed in it");
    }
    const std::array<double, 6> volume = s.worldBounds();
    s.wellActors.set(std::move(wells), s.frame, volume);
    std::array<double, 6> b = s.wellActors.boundsWith(volume);
    s.renderer->ResetCameraClippingRange(b.data());  // wells beyond the volume not clipped
}
const std::vector<WellDisplay>& Scene::wells() const {
    return impl_->wellActors.wells();
}
void Scene::setWellsVisible(bool visible) {
    impl_->wellActors.setVisible(visible);
}
bool Scene::wellsVisible() const {
    return impl_->wellActors.visible();
}

// --- Picking --------------------------------------------------------------------------------

std::optional<SurveyPoint> Scene::surveyPointAt(const std::array<double, 3>& world) const {
    const Impl& s = *impl_;
    const std::array<double, 3> index = s.frame.indexOf(world);
    const volume::Dims& d = s.workArea.volume.dims();
    const std::int64_t n[3] = {d.samples, d.crosslines, d.inlines};
    std::int64_t nearest[3];
    for (int a = 0; a < 3; ++a) {
        if (!(index[a] >= -0.5 && index[a] <= static_cast<double>(n[a]) - 0.5)) {
            return std::nullopt;
        }
        nearest[a] = std::clamp<std::int64_t>(std::llround(index[a]), 0, n[a] - 1);
    }
    SurveyPoint p;
    p.index = {nearest[0], nearest[1], nearest[2]};
    for (SliceAxis axis : kSliceAxes) {
        p.position[static_cast<std::size_t>(worldAxis(axis))] =
            s.frame.surveyValueOf(axis, static_cast<double>(nearest[s.frame.dataAxis(axis)]));
    }
    p.value = s.shownVolume().at(nearest[0], nearest[1], nearest[2]);
    p.map = s.frame.mapOf(s.frame.worldOf(static_cast<double>(nearest[0]),
                                          static_cast<double>(nearest[1]),
                                          static_cast<double>(nearest[2])));
    if (s.kriged) {
        return p;  // a grid has no traces
    }
    p.sampleIndex = nearest[0];
    p.crosslineIndex = nearest[1];
    p.inlineIndex = nearest[2];
    p.inlineNumber = s.frame.inlineNumber(static_cast<double>(p.inlineIndex));
    p.crosslineNumber = s.frame.crosslineNumber(static_cast<double>(p.crosslineIndex));
    p.timeMs = s.frame.timeMs(static_cast<double>(p.sampleIndex));
    const std::size_t trace =
        static_cast<std::size_t>(p.inlineIndex * d.crosslines + p.crosslineIndex);
    p.traceMissing = trace < s.workArea.traceMask.size() && s.workArea.traceMask[trace] == 0;
    return p;
}

std::optional<ScenePick> Scene::pick(double displayX, double displayY) const {
    const Impl& s = *impl_;
    vtkRenderer* r = s.renderer;
    double nearPoint[4];
    double farPoint[4];
    r->SetDisplayPoint(displayX, displayY, 0.0);
    r->DisplayToWorld();
    r->GetWorldPoint(nearPoint);
    r->SetDisplayPoint(displayX, displayY, 1.0);
    r->DisplayToWorld();
    r->GetWorldPoint(farPoint);
    if (nearPoint[3] == 0.0 || farPoint[3] == 0.0) {
        return std::nullopt;
    }
    std::array<double, 3> a{};
    std::array<double, 3> b{};
    for (int c = 0; c < 3; ++c) {
        a[c] = nearPoint[c] / nearPoint[3];
        b[c] = farPoint[c] / farPoint[3];
    }
    std::optional<ScenePick> best;
    double bestT = std::numeric_limits<double>::infinity();
    for (const auto& [id, slice] : s.slices) {
        if (!slice->drawn->visible()) {
            continue;
        }
        const auto hit = slice->drawn->intersect(a, b);
        if (!hit || hit->t >= bestT) {
            continue;
        }
        const auto point = surveyPointAt(hit->world);
        if (!point) {
            continue;
        }
        bestT = hit->t;
        best = ScenePick{id, hit->world, *point};
    }
    return best;
}

}  // namespace seisview::scene
