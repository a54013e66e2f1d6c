#pragma once
// A work area as a VTK scene: the volume (rendered by seisview's ray caster or by one of VTK's
// mappers, chosen by one setting) and any number of slices per axis, all placed in survey
// coordinates (SurveyFrame.h). A kriged work area is shown the same way, in its grid's
// coordinates, with one of its arrays (the estimate, variance, ...) chosen to be shown. The scene
// owns a vtkRenderer; whoever shows it (the Qt window, the offscreen window of `seis render`) adds
// that renderer to its render window. Nothing here prints; errors throw.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/TransferFunction.h"
#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/SurveyFrame.h"
#include "seisview/scene/TransferPresets.h"
#include "seisview/scene/Wells.h"
#include "seisview/volume/WorkAreaVolume.h"

class vtkImageData;
class vtkProp;
class vtkProp3D;
class vtkRenderer;
class vtkScalarBarActor;
class vtkVolume;

namespace seisview::scene {

enum class RendererKind {
    Improved,  // seisview's RayCaster in ImprovedVolumeMapper
    VtkFixed,  // vtkFixedPointVolumeRayCastMapper
    VtkGpu,    // vtkGPUVolumeRayCastMapper (vtkOpenGLGPUVolumeRayCastMapper)
};
const char* rendererName(RendererKind kind);  // "improved", "vtk-fixed", "vtk-gpu"
std::optional<RendererKind> rendererFromName(const std::string& name);

/// Frames a second asked of the renderers while the camera moves (the render window's desired
/// update rate then; vtkRenderWindowInteractor's default is 15).
constexpr double kInteractiveFrameRate = 25.0;

/// A slice, valid until removed. Ids are never reused within a scene.
using SliceId = int;

/// What a slice cuts through the volume: an axis slice (an InLine, CrossLine or TimeSlice at an
/// index), an oblique plane, or a random line (vertical panels through map nodes). Every kind is
/// sampled by volume::Section's one sampler and drawn the same way.
enum class SliceKind { Axis, Plane, RandomLine };

/// A plane in the world: a point on it and its unit normal.
struct SlicePlane {
    std::array<double, 3> point{};
    std::array<double, 3> normal{0.0, 0.0, 1.0};
};

/// A map position along the InLine and CrossLine axes: inline and crossline numbers, or a kriged
/// grid's x and y.
using MapNode = std::array<double, 2>;

/// A plane that clips the volume rendering (and, if asked, the slices): it keeps the points p of
/// the world with dot(normal, p - point) >= 0, as a vtkPlane does as a mapper's clipping plane.
struct ClipPlane {
    std::array<double, 3> point{};
    std::array<double, 3> normal{0.0, 0.0, 1.0};
};

/// Inclusive index ranges of the part of the volume that is rendered, fastest axis first whatever
/// the fields' names: for a kriged work area `samples` is x, `crosslines` y and `inlines` z.
struct IndexBox {
    std::array<std::int64_t, 2> samples{};
    std::array<std::int64_t, 2> crosslines{};
    std::array<std::int64_t, 2> inlines{};
};

/// What lies at a point of the survey.
struct SurveyPoint {
    // Seismic work areas only (zero for a kriged one).
    double inlineNumber = 0.0;
    double crosslineNumber = 0.0;
    double timeMs = 0.0;
    std::int64_t inlineIndex = 0;  // the nearest sample
    std::int64_t crosslineIndex = 0;
    std::int64_t sampleIndex = 0;
    // Every work area: the positions along the slice axes InLine, CrossLine, TimeSlice
    // (SurveyFrame::surveyValueOf: line numbers and ms, or x, y, z) of the nearest sample, and
    // its indices fastest first (as volume::Volume::at takes them).
    std::array<double, 3> position{};
    std::array<std::int64_t, 3> index{};
    float value = 0.0f;  // of the array shown, at the nearest sample; NaN: no estimate
    /// The nearest sample's map X/Y; nothing where the survey has no coordinates.
    std::optional<workarea::MapPoint> map;
    bool traceMissing = false;  // the survey had no trace there (the value is a fill)
};

/// An axis of the 3-D view's annotations (Scene::setAxesVisible): the survey edge it lies on.
struct AxisAnnotation {
    std::array<double, 3> point1{};  // world: where range[0] is
    std::array<double, 3> point2{};  // where range[1] is
    std::array<double, 2> range{};   // line numbers, ms (or depth), grid coordinates; increasing
    std::string title;               // "Inline", "Time (ms)", "X (m)"
    bool shown = false;              // drawn: wanted, and not seen end on
};

struct ScenePick {
    std::optional<SliceId> slice;  // the slice hit, if any
    std::array<double, 3> world{};
    SurveyPoint point;
};

class Scene {
  public:
    struct Options {
        /// World units per ms along Z; 0: SurveyFrame::automaticVerticalScale (time as long as
        /// the longer line axis).
        double verticalScale = 1.0;
        bool threeSlices = true;  // an InLine, a CrossLine and a TimeSlice through the middle
        unsigned threads = 0;     // of the improved ray caster; 0: one per core
        /// Bytes the improved ray caster's quantised copies may take; 0: its default (a quarter
        /// of the machine's memory). A survey whose copy does not fit renders from its levels.
        std::uint64_t memoryBudget = 0;
    };

    explicit Scene(volume::OpenWorkArea workArea);
    Scene(volume::OpenWorkArea workArea, const Options& options);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    vtkRenderer* renderer() const;
    const volume::OpenWorkArea& workArea() const;
    /// From now on the volume's crossline and time slices (the sections, Export) are read from
    /// `copy` (volume::SliceCopy, made by the window in the background once a work area opens):
    /// the same samples, bit for bit, so nothing is drawn again. It must be of the volume's
    /// dims; ignored for a kriged work area, which has none.
    void useSliceCopy(std::shared_ptr<const volume::SliceCopy> copy);
    const SurveyFrame& frame() const;
    /// The samples as image data over the map (no copy): axes (sample, crossline, inline), origin
    /// 0, spacing frame().dataSpacing(). The props place it with frame().dataToWorld().
    vtkImageData* imageData() const;
    /// The default colour range: for a seismic work area symmetric about zero at the
    /// kDefaultClipPercentile of |amplitude| (defaultAmplitudeRange); for a kriged one the shown
    /// array's finite minimum to maximum (formation codes: lowest code - 0.5 to highest + 0.5).
    AmplitudeRange amplitudeRange() const;
    /// The volume's amplitude histogram, for clips at any percentile: the work area's own, or
    /// for one made before histograms were kept, worked out from its volume once (and cached).
    const workarea::AmplitudeHistogram& amplitudeHistogram() const;

    // --- Arrays -------------------------------------------------------------------------------
    /// The arrays that can be shown: the volume's (manifest.volume.array: "amplitude",
    /// "estimate", "formation") first, then OpenWorkArea::arrays in order ("variance",
    /// "probability", "rounded_code").
    std::vector<std::string> arrayNames() const;
    const std::string& shownArray() const;
    /// Shows another array in the volume and the slices: the colour range becomes its range
    /// (worked out once, on the first showing, NaN left out), slices take the default colour map
    /// over it (their colour stops are kept unless formation codes come or go), and the last
    /// transfer preset is applied again. Throws std::invalid_argument for an unknown name.
    void showArray(const std::string& name);
    /// The samples of the shown array (the work area's volume, or one of its arrays).
    const volume::Volume& shownVolume() const;
    /// Finite samples' range and how many are NaN or infinite, of the shown array.
    struct ValueStats {
        double min = 0.0;
        double max = 0.0;
        std::uint64_t nonFinite = 0;
    };
    ValueStats valueStats() const;
    /// Whether the shown array holds formation codes (a kriged work area with formations,
    /// showing indicator kriging's most probable formation or the rounded code): it is coloured
    /// by categoricalColorMap, one colour per formation, with a legend of their names.
    bool categorical() const;
    /// The colour map slices get by default: seismic over amplitudeRange(), or the formations'.
    ColorMap defaultColorMap() const;
    /// The colour map the volume gets from a preset: its stops over the range its clip gives (the
    /// formations' map where categorical()).
    ColorMap volumeColorMap(const TransferPreset& preset) const;
    /// The legend of the formations (a vtkScalarBarActor naming them): shown by default while a
    /// categorical array is shown.
    void setLegendVisible(bool visible);
    bool legendVisible() const;

    // --- Slices -------------------------------------------------------------------------------
    /// Adds a slice at an index along its axis (clamped into the volume); defaultColorMap(),
    /// opaque, visible. NaN samples of a kriged work area are transparent on it.
    SliceId addSlice(SliceAxis axis, std::int64_t index);
    /// Adds a slice at a line number, time or grid coordinate (the nearest position).
    SliceId addSliceAt(SliceAxis axis, double surveyValue);
    /// Adds an oblique plane (world coordinates; any orientation, sampled trilinearly): drawn
    /// where it cuts the volume, nothing where it misses it. Throws std::invalid_argument for a
    /// zero normal.
    SliceId addPlane(const SlicePlane& plane);
    /// Adds a random line through map nodes (a vertical section between two of them): traces no
    /// further apart than a bin, through every node, every sample of the vertical axis. Nodes
    /// outside the survey are drawn see-through there. Throws std::invalid_argument without
    /// nodes.
    SliceId addRandomLine(const std::vector<MapNode>& nodes);
    void removeSlice(SliceId id);
    std::vector<SliceId> slices() const;
    std::vector<SliceId> slices(SliceAxis axis) const;
    /// The first slice of each axis made by Options::threeSlices (nullopt once removed).
    std::optional<SliceId> primarySlice(SliceAxis axis) const;
    bool hasSlice(SliceId id) const;

    SliceKind sliceKind(SliceId id) const;
    // Axis slices only (std::logic_error for another kind).
    SliceAxis sliceAxis(SliceId id) const;
    std::int64_t sliceIndex(SliceId id) const;
    double slicePosition(SliceId id) const;                 // line number, ms or x, y, z
    void setSliceIndex(SliceId id, std::int64_t index);     // clamped into the volume
    void setSlicePosition(SliceId id, double surveyValue);  // nearest position
    /// An axis slice's or an oblique plane's plane in the world (std::logic_error for a random
    /// line); setSlicePlane moves and turns an oblique one.
    SlicePlane slicePlane(SliceId id) const;
    void setSlicePlane(SliceId id, const SlicePlane& plane);
    /// A random line's nodes (std::logic_error for another kind).
    const std::vector<MapNode>& randomLineNodes(SliceId id) const;
    void setRandomLineNodes(SliceId id, const std::vector<MapNode>& nodes);
    /// What the slice samples now, column after column as the 2-D view shows it (axis slices:
    /// SurveyFrame::axisSection): the same section the 2-D view and extraction take.
    const volume::Section& sliceSection(SliceId id) const;
    /// Moves the slice to the position nearest to a world point (dragging): an axis slice along
    /// its axis, a plane along its normal; a random line stays.
    void moveSliceToWorldPoint(SliceId id, const std::array<double, 3>& world);
    /// The slice's normal in the world (unit), for dragging along it (a random line: its first
    /// segment's, horizontal).
    std::array<double, 3> sliceNormal(SliceId id) const;

    void setSliceVisible(SliceId id, bool visible);
    bool sliceVisible(SliceId id) const;
    void setSliceOpacity(SliceId id, double opacity);  // 0..1; below 1 the slice is translucent
    double sliceOpacity(SliceId id) const;
    void setSliceColorMap(SliceId id, const ColorMap& map);
    ColorMap sliceColorMap(SliceId id) const;
    /// The slice's prop (a vtkImageSlice; a random line's first panel), e.g. for a picker's pick
    /// list; null for a plane that misses the volume.
    vtkProp3D* sliceProp(SliceId id) const;
    std::optional<SliceId> sliceOfProp(const vtkProp* prop) const;

    // --- Volume -------------------------------------------------------------------------------
    void setVolumeVisible(bool visible);
    bool volumeVisible() const;
    void setRendererKind(RendererKind kind);
    RendererKind rendererKind() const;
    /// Bytes the improved renderer's quantised copies may take (Options::memoryBudget; 0: its
    /// default, a quarter of the machine's memory). A smaller one than the volume's copy needs
    /// makes the next frames, and volumePreparation, take a coarser level of detail.
    void setMemoryBudget(std::uint64_t bytes);
    std::uint64_t memoryBudget() const;
    vtkVolume* volumeProp() const;
    /// What the improved renderer's first frame of the volume would build before casting a ray
    /// (the quantised copy and the min-max grid: seconds for a big survey), as a function to run
    /// on a worker thread meanwhile: it touches no VTK object, and its callback hears the
    /// fraction done and may return false to stop it (render::QuantizationCancelled). Empty
    /// when that is built already or another renderer is chosen.
    std::function<void(const render::QuantizeProgress&)> volumePreparation();

    /// The transfer function every renderer gets (converted to a vtkVolumeProperty). Where the
    /// shown kriged array holds NaN, VTK's mappers render a copy whose NaN are a value below the
    /// range that the property makes transparent (seisview's mapper skips NaN itself).
    void setTransferFunction(const render::TransferFunction& transfer);
    /// A preset over this survey's amplitudes (the preset's clip percentile); over a kriged
    /// array's range (no clip), in the formations' colours where categorical(). Kept, and applied
    /// again when another array is shown.
    void setTransferPreset(const TransferPreset& preset);
    const render::TransferFunction& transferFunction() const;

    /// World distance between samples along a ray in still frames; 0: half the smallest spacing.
    void setSampleDistance(double distance);
    double sampleDistance() const;
    /// Interactive frames (the renderer allocates the volume less than a second: while the user
    /// drags) of the improved renderer take, by default, the ray caster's level of detail that
    /// fits the allocated time. This sets fixed coarser settings instead (one ray every
    /// imageSampleDistance pixels, the sample distance times the factor); `adaptive` true goes
    /// back to the default.
    void setInteractiveOptions(double imageSampleDistance, double sampleDistanceFactor,
                               bool adaptive = false);
    /// Sets the render window's desired update rate so that the next frames are interactive
    /// (coarse) or still (full quality), as a vtkRenderWindowInteractor does while dragging.
    void setInteractive(bool interactive);

    /// Renders only this part of the volume (cropping planes); nullopt: the whole volume.
    void setVolumeBox(const std::optional<IndexBox>& box);
    std::optional<IndexBox> volumeBox() const;
    /// Renders what lies outside the volume box instead of inside it (VTK's inverted
    /// sub-volume cropping), in every renderer alike.
    void setVolumeBoxInverted(bool inverted);
    bool volumeBoxInverted() const;
    /// Planes that clip the volume in every renderer alike (the mappers' clipping planes),
    /// keeping what both they and the box keep. Throws std::invalid_argument for a zero normal.
    void setClipPlanes(const std::vector<ClipPlane>& planes);
    const std::vector<ClipPlane>& clipPlanes() const;
    /// Whether the slices are clipped by the box and the planes too (see-through where clipped
    /// away). Off by default.
    void setSlicesClipped(bool clipped);
    bool slicesClipped() const;
    /// Renders only the box between the given slices, and keeps following them as they move: on
    /// each axis with two or more of them, from the lowest to the highest; other axes whole.
    void setVolumeBoxBetweenSlices(const std::vector<SliceId>& slices);

    // --- Camera -------------------------------------------------------------------------------
    /// The whole volume in view, looking obliquely from the first inline, last crossline side
    /// (kriged: the low-x, high-y side), time pointing down the screen (z up).
    void resetCamera();
    /// Looks along an axis at the volume (InLine: the camera on the low-inline side, looking at
    /// an inline section; TimeSlice: from above, map view), time down where it is on screen.
    void viewAlong(SliceAxis axis);
    /// Orbits the camera from resetCamera's position: azimuth about world Z, elevation above
    /// the horizontal, degrees.
    void setViewAngles(double azimuthDeg, double elevationDeg);

    // --- Annotations ------------------------------------------------------------------------
    // All off by default (the window turns the north arrow and the colour bar on). Each is placed
    // again before every frame, from the camera then: they follow the camera as it turns.
    /// Three axes along the survey's edges, labelled in survey units: inline and crossline
    /// numbers, time in ms (increasing downwards; depth in m or ft); kriged x, y and z
    /// (increasing upwards). They lie along the survey's own edges (SurveyFrame::worldOf of its
    /// corners), so they label a rotated survey truly; the edges are the outline's as the camera
    /// sees the survey (horizontal axes on the top face, the vertical one on the left), and an
    /// axis seen end on is hidden.
    void setAxesVisible(bool visible);
    bool axesVisible() const;
    /// Each axis (InLine, CrossLine, TimeSlice order) as placed for the last frame.
    std::array<AxisAnnotation, 3> axisAnnotations() const;
    /// A compass in the lower left corner: map north (+Y) and the map plane as the camera sees
    /// them. Drawn only where the world is the map (SurveyFrame::georeferenced: kriged grids and
    /// surveys with coordinates); northArrowVisible says whether it is drawn.
    void setNorthArrowVisible(bool visible);
    bool northArrowVisible() const;
    /// A colour bar (a vtkScalarBarActor) of the slices' colour map: the first shown of the
    /// primary InLine, CrossLine and TimeSlice, else the first shown slice, else the volume's;
    /// titled with the array shown, at the right edge. None for formation codes (categorical()):
    /// the formations' legend names them there.
    void setColorBarVisible(bool visible);
    bool colorBarVisible() const;  // drawn now
    /// The bar with what it shows now (its lookup table's range is the map's); null until first
    /// wanted.
    vtkScalarBarActor* colorBar() const;

    // --- Wells -------------------------------------------------------------------------------
    /// Draws these boreholes, replacing those drawn before: tubes down each hole coloured by
    /// formation (grey where no interval is known), the name at the collar, at their map X/Y
    /// (SurveyFrame::worldOfMap: in a time survey at kTimeDepthVelocity) with the scene's vertical
    /// scale. Wells outside the volume are drawn too. A survey without coordinates cannot place
    /// them: throws std::logic_error.
    void setWells(std::vector<WellDisplay> wells);
    const std::vector<WellDisplay>& wells() const;
    void setWellsVisible(bool visible);
    bool wellsVisible() const;

    // --- Picking ------------------------------------------------------------------------------
    /// The survey point at a world point; nullopt outside the volume.
    std::optional<SurveyPoint> surveyPointAt(const std::array<double, 3>& world) const;
    /// Picks the visible slices at a display position (pixels, origin bottom left).
    std::optional<ScenePick> pick(double displayX, double displayY) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace seisview::scene
