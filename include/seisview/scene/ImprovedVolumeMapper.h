#pragma once
// seisview's ray caster as a VTK volume mapper, interchangeable with
// vtkFixedPointVolumeRayCastMapper and vtkGPUVolumeRayCastMapper: it takes the vtkVolumeProperty's
// RGB transfer function, scalar opacity and unit distance, the prop's matrix, cropping (the
// sub-volume region, or with the region flags 0x7ffdfff everything outside it), the clipping
// planes (vtkPlanes in world coordinates, each keeping the side its normal points to, as VTK's
// mappers do), and the renderer's allocated time (interactive frames are coarser). It
// renders the active camera with render::RayCaster, ends rays at the opaque geometry already in
// the depth buffer, and draws the image as a texture over the viewport, one texel a ray.
//
// Input: one-component float image data. Image data made by newImageDataOver (VtkBridge.h) is
// rendered from the work area's map itself; other float input is copied once.

#include <vtkVolumeMapper.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "seisview/render/Image.h"
#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/Reference.h"
#include "seisview/volume/Volume.h"

class vtkRenderWindow;

namespace seisview::scene {

class ImprovedVolumeMapper : public vtkVolumeMapper {
  public:
    static ImprovedVolumeMapper* New();
    vtkTypeMacro(ImprovedVolumeMapper, vtkVolumeMapper) void PrintSelf(ostream& os,
                                                                       vtkIndent indent) override;

    void Render(vtkRenderer* renderer, vtkVolume* volume) override;
    void ReleaseGraphicsResources(vtkWindow* window) override;

    /// World distance between samples along a ray in still frames; 0: half the smallest spacing.
    vtkSetMacro(SampleDistance, double);
    vtkGetMacro(SampleDistance, double);
    /// Interactive frames, adaptive (the default): the ray caster's level of detail
    /// (render::RayCaster::interactiveOptions) that fits the time the renderer allocates the
    /// volume, from the time of the last still frame; the still settings where they fit.
    vtkSetMacro(InteractiveAdaptive, vtkTypeBool);
    vtkGetMacro(InteractiveAdaptive, vtkTypeBool);
    vtkBooleanMacro(InteractiveAdaptive, vtkTypeBool);
    /// Interactive frames, not adaptive: the sample distance times this factor, one ray every
    /// InteractiveImageSampleDistance pixels (filled in between).
    vtkSetMacro(InteractiveSampleDistanceFactor, double);
    vtkGetMacro(InteractiveSampleDistanceFactor, double);
    vtkSetMacro(InteractiveImageSampleDistance, double);
    vtkGetMacro(InteractiveImageSampleDistance, double);
    /// Adaptive interactive frames are planned for this share of the time allocated: a view's
    /// cost changes while the camera turns faster than the correction follows, so frames
    /// scatter around their plan (31-49 ms for 40 turning 512^3), their mean a little over.
    static constexpr double kInteractiveHeadroom = 0.97;
    /// A frame is interactive when the renderer allocates the volume less than this (seconds).
    vtkSetMacro(InteractiveTimeThreshold, double);
    vtkGetMacro(InteractiveTimeThreshold, double);
    /// End rays at the geometry in the depth buffer (on by default).
    vtkSetMacro(IntermixIntersectingGeometry, vtkTypeBool);
    vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
    vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
    /// Worker threads of the ray caster; 0: one per core. Takes effect for new input.
    vtkSetMacro(NumberOfThreads, int);
    vtkGetMacro(NumberOfThreads, int);
    /// Bytes the ray caster's quantised copies may take (RayCaster::setMemoryBudget); 0, the
    /// default: the ray caster's own (a quarter of the machine's memory).
    void SetMemoryBudget(std::uint64_t bytes);
    std::uint64_t GetMemoryBudget() const { return MemoryBudget; }

    /// The work this mapper's first frame of `prop` would do before casting a ray (the ray
    /// caster's quantised copy and min-max grid: seconds for a big survey), as a function for
    /// another thread: it holds the ray caster and touches no VTK object; its callback hears the
    /// fraction done and may return false to stop it (render::QuantizationCancelled). Empty when
    /// that is done already (by a frame or a preparation). Call on the rendering thread; throws
    /// std::invalid_argument for input this mapper cannot render. A frame rendered while the
    /// work runs waits for it.
    std::function<void(const render::QuantizeProgress&)> GetPreparation(vtkVolume* prop);

    /// What the last frame did: interactive or still, its report, its time, its image and its
    /// ray lengths, as the ray caster made them: premultiplied RGBA, rows from the bottom, one
    /// pixel a ray (the viewport's size in a still frame; interactive frames may cast fewer rays,
    /// which the window's texture fills in between), a mirrored view's columns in the mirrored
    /// world (reversed from the window's).
    bool GetLastFrameInteractive() const { return lastInteractive_; }
    const render::RenderReport& GetLastReport() const { return lastReport_; }
    double GetLastRenderSeconds() const { return lastSeconds_; }
    const render::Image& GetLastImage() const { return lastImage_; }
    const render::DepthImage& GetLastDepth() const { return lastDepth_; }
    /// Why the last frame drew nothing (unsupported input, a mirrored matrix...); empty when it
    /// drew. The same text goes to ErrorEvent observers; nothing is printed.
    const std::string& GetLastError() const { return lastError_; }

    /// For tests: each frame's seconds (GetLastRenderSeconds, what the interactive frames plan
    /// with and learn from) are what `seconds` returns after the frame instead of the clock's,
    /// so that a test can say how long frames take. Empty (the default): the clock.
    void SetFrameSecondsForTesting(std::function<double()> seconds) {
        frameSecondsForTesting_ = std::move(seconds);
    }
    /// For tests: the clock (in seconds) that frame periods are timed with, instead of
    /// std::chrono::steady_clock.
    void SetClockForTesting(std::function<double()> now) { clockForTesting_ = std::move(now); }

    /// What a frame spends besides the ray caster (the depth buffer, the texture and the rest of
    /// the window's frame): the render window's last frame, its start event to its end event
    /// (in an interactive frame with the drawing it queued finished, glFinish: a software
    /// renderer draws only then), less the ray caster's time in it. It comes off the interactive
    /// frames' budget, so that the whole frame keeps the rate asked, not only the volume (but the
    /// ray caster keeps at least half the budget).
    double GetInteractiveOtherSeconds() const { return otherSeconds_; }
    /// The seconds the last interactive frame's settings were planned to take in the ray caster;
    /// 0 for a still frame.
    double GetLastPlannedSeconds() const { return lastPlannedSeconds_; }

  protected:
    ImprovedVolumeMapper();
    ~ImprovedVolumeMapper() override;

    double SampleDistance = 0.0;
    vtkTypeBool InteractiveAdaptive = 1;
    double InteractiveSampleDistanceFactor = 2.0;
    double InteractiveImageSampleDistance = 2.0;
    double InteractiveTimeThreshold = 1.0;
    vtkTypeBool IntermixIntersectingGeometry = 1;
    int NumberOfThreads = 0;
    std::uint64_t MemoryBudget = 0;

  private:
    double Now() const;  // seconds, from the test's clock where one is set
    /// Times the frames of `window` (GetInteractiveOtherSeconds); the one timed before is let go.
    void TimeFramesOf(vtkRenderWindow* window);
    /// The input as a volume (no copy where it can); a new one drops the caster.
    volume::Dims SyncSource();
    /// A ray caster for the source at this placement (a new one when it changed).
    void SyncCaster(const render::Placement& placement);

    ImprovedVolumeMapper(const ImprovedVolumeMapper&) = delete;
    void operator=(const ImprovedVolumeMapper&) = delete;

    struct Internals;
    std::unique_ptr<Internals> internals_;
    bool lastInteractive_ = false;
    render::RenderReport lastReport_;
    double lastSeconds_ = 0.0;
    double lastStillSeconds_ = 0.0;
    // How much longer interactive frames take than the ray caster's estimate from the still
    // frame (rays and samples are not all of a frame's cost); learnt from frame to frame.
    double interactiveCorrection_ = 1.0;
    render::Image lastImage_;
    render::DepthImage lastDepth_;
    std::string lastError_;
    std::function<double()> frameSecondsForTesting_;
    std::function<double()> clockForTesting_;
    double otherSeconds_ = 0.0;
    double lastPlannedSeconds_ = 0.0;
};

}  // namespace seisview::scene
