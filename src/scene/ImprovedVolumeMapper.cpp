#include "seisview/scene/ImprovedVolumeMapper.h"

#include <vtkActor2D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPointData.h>
#include <vtkPropCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWeakPointer.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ImageQuad.h"
#include "seisview/render/RayCaster.h"
#include "seisview/scene/VtkBridge.h"

namespace seisview::scene {

vtkStandardNewMacro(ImprovedVolumeMapper);

namespace {

// std::lround(std::clamp(v, 0, 1) * 255) for the texture, without the library call per channel
// (a tenth of an interactive frame): the float product is exact in double, and adding a half
// and truncating rounds half away from zero as lround does for values >= 0 (checked for every
// float in (0, 1)). NaN gives 0.
inline unsigned char toByte(float v) {
    if (!(v > 0.0f)) {
        return 0;
    }
    if (v >= 1.0f) {
        return 255;
    }
    return static_cast<unsigned char>(static_cast<int>(static_cast<double>(v * 255.0f) + 0.5));
}

// The cropping region flags that keep every region but the central one: the sub-volume kept
// outside (0x7ffdfff). VTK names VTK_CROP_SUBVOLUME but not its inverse.
constexpr int kCropInvertedSubVolume = 0x7ffffff & ~VTK_CROP_SUBVOLUME;

// A vtkPlane clipping plane (world coordinates; VTK's mappers keep the side its normal points
// to) as the ray caster's: in the placed frame, p = R^T (world - t), the world first mirrored
// across X = 0 where the view is.
render::ClipPlane clipPlaneOf(vtkPlane* plane, const PlacedView& view) {
    double normal[3];
    double origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    if (view.mirrored) {
        normal[0] = -normal[0];
        origin[0] = -origin[0];
    }
    const auto& R = view.rotation;  // row-major
    render::ClipPlane clip;
    render::Vec3 point;
    for (int c = 0; c < 3; ++c) {
        clip.normal[c] = R[c] * normal[0] + R[3 + c] * normal[1] + R[6 + c] * normal[2];
        point[c] = R[c] * (origin[0] - view.translation[0]) +
                   R[3 + c] * (origin[1] - view.translation[1]) +
                   R[6 + c] * (origin[2] - view.translation[2]);
    }
    clip.offset = render::dot(clip.normal, point);
    return clip;
}

// Whether the renderer shows anything besides `volume` that could write the depth buffer in
// front of it: any visible prop but 2-D actors (drawn over the scene) and volumes (which write
// no depth). Widgets' representations are plain vtkProps, assemblies too. Reading the depth
// buffer of a frame without any costs 1.4 ms at 800 x 600 and ends no ray.
bool anyOtherGeometry(vtkRenderer* renderer, vtkVolume* volume) {
    vtkPropCollection* props = renderer->GetViewProps();
    vtkCollectionSimpleIterator cookie;
    props->InitTraversal(cookie);
    while (vtkProp* prop = props->GetNextProp(cookie)) {
        if (prop != volume && prop->GetVisibility() && vtkActor2D::SafeDownCast(prop) == nullptr &&
            vtkVolume::SafeDownCast(prop) == nullptr) {
            return true;
        }
    }
    return false;
}

bool samePlacement(const render::Placement& a, const render::Placement& b) {
    for (int c = 0; c < 3; ++c) {
        if (a.origin[c] != b.origin[c] || a.spacing[c] != b.spacing[c]) {
            return false;
        }
    }
    return true;
}

}  // namespace

struct ImprovedVolumeMapper::Internals {
    ImageQuad display;

    // The input's samples as a Volume (no copy for image data made by newImageDataOver).
    const float* sourceData = nullptr;
    vtkMTimeType sourceTime = 0;
    volume::Volume source;

    // Where the ray caster places it. Shared with a preparation running on another thread.
    render::Placement placement;
    std::shared_ptr<render::RayCaster> caster;
    int casterThreads = -1;
    // Whether the caster has made its quantised copy and min-max grid (a frame or a preparation).
    std::shared_ptr<std::atomic<bool>> casterPrepared;

    vtkVolumeProperty* property = nullptr;
    vtkMTimeType propertyTime = 0;
    render::TransferFunction transfer;

    std::vector<float> zbuffer;
    std::vector<unsigned char> pixels;

    // The render window whose frames are timed from its start to its end event, for what they
    // spend besides the ray caster (GetInteractiveOtherSeconds); idle time between frames is not
    // in them.
    vtkWeakPointer<vtkRenderWindow> timedWindow;
    vtkNew<vtkCallbackCommand> onWindowStart;
    vtkNew<vtkCallbackCommand> onWindowEnd;
    unsigned long startTag = 0;
    unsigned long endTag = 0;
    double windowFrameStart = -1.0;
    bool castInFrame = false;  // the ray caster drew in the window's frame under way
};

ImprovedVolumeMapper::ImprovedVolumeMapper() : internals_(std::make_unique<Internals>()) {
    internals_->onWindowStart->SetClientData(this);
    internals_->onWindowStart->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
        auto* mapper = static_cast<ImprovedVolumeMapper*>(self);
        mapper->internals_->windowFrameStart = mapper->Now();
        mapper->internals_->castInFrame = false;
    });
    internals_->onWindowEnd->SetClientData(this);
    internals_->onWindowEnd->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
        auto* mapper = static_cast<ImprovedVolumeMapper*>(self);
        Internals& in = *mapper->internals_;
        if (in.castInFrame && in.windowFrameStart >= 0.0) {
            // The GL work the frame queued, which a software renderer does only at the finish:
            // part of what an interactive frame costs besides the ray caster. (Not for still
            // frames: a window that swaps before its end event would wait for the display.)
            auto* gl = vtkOpenGLRenderWindow::SafeDownCast(in.timedWindow.GetPointer());
            if (gl != nullptr && mapper->lastInteractive_) {
                gl->WaitForCompletion();
            }
            mapper->otherSeconds_ =
                std::max(0.0, mapper->Now() - in.windowFrameStart - mapper->lastSeconds_);
        }
        in.castInFrame = false;
    });
}

ImprovedVolumeMapper::~ImprovedVolumeMapper() {
    if (vtkRenderWindow* window = internals_->timedWindow) {
        window->RemoveObserver(internals_->startTag);
        window->RemoveObserver(internals_->endTag);
    }
}

double ImprovedVolumeMapper::Now() const {
    return clockForTesting_
               ? clockForTesting_()
               : std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                     .count();
}

void ImprovedVolumeMapper::TimeFramesOf(vtkRenderWindow* window) {
    Internals& in = *internals_;
    if (window == in.timedWindow) {
        return;
    }
    if (vtkRenderWindow* old = in.timedWindow) {
        old->RemoveObserver(in.startTag);
        old->RemoveObserver(in.endTag);
    }
    in.timedWindow = window;
    in.windowFrameStart = -1.0;  // this frame's start was not seen
    in.castInFrame = false;
    if (window != nullptr) {
        in.startTag = window->AddObserver(vtkCommand::StartEvent, in.onWindowStart);
        in.endTag = window->AddObserver(vtkCommand::EndEvent, in.onWindowEnd);
    }
}

void ImprovedVolumeMapper::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "SampleDistance: " << SampleDistance << "\n"
       << indent << "InteractiveAdaptive: " << InteractiveAdaptive << "\n"
       << indent << "InteractiveSampleDistanceFactor: " << InteractiveSampleDistanceFactor << "\n"
       << indent << "InteractiveImageSampleDistance: " << InteractiveImageSampleDistance << "\n"
       << indent << "InteractiveTimeThreshold: " << InteractiveTimeThreshold << "\n"
       << indent << "IntermixIntersectingGeometry: " << IntermixIntersectingGeometry << "\n"
       << indent << "NumberOfThreads: " << NumberOfThreads << "\n";
}

void ImprovedVolumeMapper::ReleaseGraphicsResources(vtkWindow* window) {
    internals_->display.releaseGraphicsResources(window);
}

volume::Dims ImprovedVolumeMapper::SyncSource() {
    Internals& in = *internals_;
    vtkImageData* input = vtkImageData::SafeDownCast(GetInput());
    if (input == nullptr) {
        throw std::invalid_argument("no input");
    }
    vtkDataArray* scalars = input->GetPointData()->GetScalars();
    auto* floats = vtkFloatArray::SafeDownCast(scalars);
    if (floats == nullptr || floats->GetNumberOfComponents() != 1) {
        throw std::invalid_argument("the input is not one-component float image data");
    }
    int dimensions[3];
    input->GetDimensions(dimensions);
    const volume::Dims dims{dimensions[0], dimensions[1], dimensions[2]};
    if (!dims.valid() || floats->GetNumberOfTuples() != static_cast<vtkIdType>(dims.count())) {
        throw std::invalid_argument("the input's scalars do not fill its dimensions");
    }
    const float* data = floats->GetPointer(0);
    if (data != in.sourceData || floats->GetMTime() != in.sourceTime) {
        const auto over = volumeOverArray(data);
        if (over && over->dims().samples == dims.samples &&
            over->dims().crosslines == dims.crosslines && over->dims().inlines == dims.inlines) {
            in.source = *over;
        } else {
            in.source =
                volume::Volume::fromSamples(dims, std::vector<float>(data, data + dims.count()));
        }
        in.sourceData = data;
        in.sourceTime = floats->GetMTime();
        in.caster.reset();
    }
    return dims;
}

void ImprovedVolumeMapper::SetMemoryBudget(std::uint64_t bytes) {
    if (bytes == MemoryBudget) {
        return;
    }
    const auto effective = [](std::uint64_t b) {
        return b > 0 ? b : render::RayCaster::defaultMemoryBudget();
    };
    const std::uint64_t before = effective(MemoryBudget);
    MemoryBudget = bytes;
    Internals& in = *internals_;
    if (in.caster != nullptr) {
        if (effective(bytes) < before) {
            // The copies made for the larger budget would stay: a new caster holds only what
            // the smaller one allows (its levels come back from the work area's cache). A
            // preparation still running keeps the old one alive until it ends.
            in.caster.reset();
        } else {
            in.caster->setMemoryBudget(effective(bytes));
            // A finer level may be taken now: prepared again as a first frame's work is. A new
            // flag, so that a preparation still running for the old budget marks only its own.
            in.casterPrepared = std::make_shared<std::atomic<bool>>(false);
        }
    }
    Modified();
}

void ImprovedVolumeMapper::SyncCaster(const render::Placement& placement) {
    Internals& in = *internals_;
    if (in.caster == nullptr || !samePlacement(placement, in.placement) ||
        in.casterThreads != NumberOfThreads) {
        in.caster = std::make_shared<render::RayCaster>(
            in.source, placement, static_cast<unsigned>(std::max(0, NumberOfThreads)));
        in.placement = placement;
        in.casterThreads = NumberOfThreads;
        if (MemoryBudget > 0) {
            in.caster->setMemoryBudget(MemoryBudget);
        }
        in.casterPrepared = std::make_shared<std::atomic<bool>>(false);
        interactiveCorrection_ = 1.0;  // learnt of another caster
    }
}

std::function<void(const render::QuantizeProgress&)> ImprovedVolumeMapper::GetPreparation(
    vtkVolume* prop) {
    SyncSource();
    auto* input = vtkImageData::SafeDownCast(GetInput());
    double origin[3];
    double spacing[3];
    int extent[6];
    input->GetOrigin(origin);
    input->GetSpacing(spacing);
    input->GetExtent(extent);
    const double firstPoint[3] = {origin[0] + extent[0] * spacing[0],
                                  origin[1] + extent[2] * spacing[1],
                                  origin[2] + extent[4] * spacing[2]};
    // The placement depends on the prop's matrix alone; any camera does.
    SyncCaster(placedView(prop->GetMatrix(), firstPoint, spacing, render::Camera{}).placement);
    if (internals_->casterPrepared->load()) {
        return {};
    }
    return [caster = internals_->caster,
            prepared = internals_->casterPrepared](const render::QuantizeProgress& progress) {
        // What the frames ask for (RenderOptions' quantisation and block size), and the levels
        // of detail the interactive frames of a large volume take.
        const render::RenderOptions frame;
        caster->prepareAll(frame.quantization, frame.blockSize, progress);
        *prepared = true;
    };
}

void ImprovedVolumeMapper::Render(vtkRenderer* renderer, vtkVolume* prop) {
    lastError_.clear();
    TimeFramesOf(renderer->GetRenderWindow());
    try {
        Internals& in = *internals_;
        const volume::Dims dims = SyncSource();
        vtkImageData* input = vtkImageData::SafeDownCast(GetInput());

        // The part to render: VTK's sub-volume cropping, kept inside or outside, planes in the
        // image data's coordinates, handed to the ray caster as a box of index coordinates (no
        // copy).
        double origin[3];
        double spacing[3];
        input->GetOrigin(origin);
        input->GetSpacing(spacing);
        int extent[6];
        input->GetExtent(extent);
        std::optional<render::IndexBox> crop;
        bool cropInverted = false;
        if (GetCropping()) {
            const int flags = GetCroppingRegionFlags();
            if (flags != VTK_CROP_SUBVOLUME && flags != kCropInvertedSubVolume) {
                throw std::invalid_argument(
                    "only sub-volume cropping (the sub-volume kept or removed) is supported");
            }
            cropInverted = flags == kCropInvertedSubVolume;
            const double* planes = GetCroppingRegionPlanes();
            const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
            render::IndexBox box;
            bool empty = false;
            for (int a = 0; a < 3; ++a) {
                const double lo = (planes[2 * a] - origin[a]) / spacing[a] - extent[2 * a];
                const double hi = (planes[2 * a + 1] - origin[a]) / spacing[a] - extent[2 * a];
                box.lo[a] = std::max(0.0, std::min(lo, hi));
                box.hi[a] = std::min(static_cast<double>(n[a] - 1), std::max(lo, hi));
                empty = empty || box.lo[a] > box.hi[a];
            }
            if (empty && !cropInverted) {
                lastImage_ = render::Image();
                return;  // the cropping region is empty: nothing to draw
            }
            if (!empty) {
                crop = box;  // an empty one kept outside removes nothing
            }
        }

        // Where it sits, and the camera in the frame where it is axis-aligned.
        const double firstPoint[3] = {origin[0] + extent[0] * spacing[0],
                                      origin[1] + extent[2] * spacing[1],
                                      origin[2] + extent[4] * spacing[2]};
        vtkCamera* camera = renderer->GetActiveCamera();
        const render::Camera worldCamera = cameraOf(camera);
        const PlacedView view = placedView(prop->GetMatrix(), firstPoint, spacing, worldCamera);
        SyncCaster(view.placement);
        std::vector<render::ClipPlane> clipPlanes;
        if (vtkPlaneCollection* planes = GetClippingPlanes()) {
            vtkCollectionSimpleIterator cookie;
            planes->InitTraversal(cookie);
            while (vtkPlane* plane = planes->GetNextPlane(cookie)) {
                clipPlanes.push_back(clipPlaneOf(plane, view));
            }
        }

        vtkVolumeProperty* property = prop->GetProperty();
        if (property != in.property || property->GetMTime() != in.propertyTime ||
            property->GetRGBTransferFunction(0)->GetMTime() > in.propertyTime ||
            property->GetScalarOpacity(0)->GetMTime() > in.propertyTime) {
            in.transfer = transferOf(property);
            in.property = property;
            in.propertyTime =
                std::max({property->GetMTime(), property->GetRGBTransferFunction(0)->GetMTime(),
                          property->GetScalarOpacity(0)->GetMTime()});
        }

        int width = 0;
        int height = 0;
        int x0 = 0;
        int y0 = 0;
        renderer->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
        if (width <= 0 || height <= 0) {
            return;
        }

        // Ray lengths from the depth buffer: the opaque geometry drawn before the volume.
        render::DepthImage depth = std::move(lastDepth_);  // its memory, for this frame's
        depth.width = depth.height = 0;
        depth.distance.clear();
        const render::DepthImage* depthPointer = nullptr;
        if (IntermixIntersectingGeometry && anyOtherGeometry(renderer, prop)) {
            in.zbuffer.resize(static_cast<std::size_t>(width) * height);
            if (renderer->GetRenderWindow()->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1,
                                                            in.zbuffer.data()) == 0) {
                throw std::runtime_error("cannot read the depth buffer");
            }
            depthFromZBuffer(in.zbuffer, width, height, camera, renderer->GetTiledAspectRatio(),
                             depth);
            const bool any = std::any_of(depth.distance.begin(), depth.distance.end(),
                                         [](double d) { return std::isfinite(d); });
            if (any) {
                depthPointer = &depth;
            }
        }

        render::RenderOptions options;
        options.sampleDistance = SampleDistance;
        options.crop = crop;
        options.cropInverted = cropInverted && crop.has_value();
        options.clipPlanes = std::move(clipPlanes);
        options.fillBetweenRays = false;  // the texture fills in between the rays
        // Still frames take a coarser level only where its voxels are far below a pixel.
        options.level = in.caster->levelForScreen(view.camera, width, height);
        const double allocated = prop->GetAllocatedRenderTime();
        double plannedSeconds = 0.0;
        lastInteractive_ = allocated < InteractiveTimeThreshold;
        if (lastInteractive_ && InteractiveAdaptive) {
            const double frameBudget = kInteractiveHeadroom * allocated;
            const double castBudget = std::max(0.5 * frameBudget, frameBudget - otherSeconds_);
            options = in.caster->interactiveOptions(
                options, lastStillSeconds_ * interactiveCorrection_, castBudget, &plannedSeconds);
        } else if (lastInteractive_) {
            const double still =
                SampleDistance > 0.0
                    ? SampleDistance
                    : 0.5 * std::min({view.placement.spacing.x, view.placement.spacing.y,
                                      view.placement.spacing.z});
            options.sampleDistance = still * std::max(1.0, InteractiveSampleDistanceFactor);
            options.imageSampleDistance = std::max(1.0, InteractiveImageSampleDistance);
        }
        lastPlannedSeconds_ = plannedSeconds;
        lastReport_ = render::RenderReport();
        const auto start = std::chrono::steady_clock::now();
        if (view.mirrored && depthPointer != nullptr) {
            flipColumns(depth);
        }
        in.caster->recycle(std::exchange(lastImage_, {}));  // this frame draws into its memory
        lastImage_ = in.caster->render(view.camera, in.transfer, width, height, options,
                                       depthPointer, &lastReport_);
        *in.casterPrepared = true;
        lastSeconds_ =
            frameSecondsForTesting_
                ? frameSecondsForTesting_()
                : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        in.castInFrame = true;
        if (lastInteractive_ && InteractiveAdaptive && plannedSeconds > 0.0) {
            // Halfway (geometrically) towards what this frame took against what its settings
            // were expected to take: against the plan, not the budget, so that settings the
            // budget does not fill exactly (levels come in halves) do not move it.
            interactiveCorrection_ = std::clamp(
                interactiveCorrection_ * std::sqrt(lastSeconds_ / plannedSeconds), 0.25, 16.0);
        }
        if (!lastInteractive_) {
            lastStillSeconds_ = lastSeconds_;
        }
        lastDepth_ = std::move(depth);

        // To bytes for the texture, one texel a ray; a mirrored view's columns are reversed by
        // the quad.
        in.pixels.resize(lastImage_.rgba.size());
        std::transform(lastImage_.rgba.begin(), lastImage_.rgba.end(), in.pixels.begin(), toByte);
        // The rays' spacing, also where there are as many rays as pixels (a spacing just over 1):
        // they were cast at rayPixel's places, which the quad puts back.
        const double raySpacing = std::max(1.0, options.imageSampleDistance);
        in.display.draw(renderer, in.pixels.data(), lastImage_.width, lastImage_.height, raySpacing,
                        view.mirrored, width, height);
    } catch (const std::exception& e) {
        lastError_ = e.what();
        InvokeEvent(vtkCommand::ErrorEvent, const_cast<char*>(lastError_.c_str()));
    }
}

}  // namespace seisview::scene
