#include "WellActors.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkAssembly.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextMapper.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace seisview::scene {

namespace {

// The tube radius as a share of the volume's world diagonal: a few pixels in a view of the whole
// grid, whatever the survey's size.
constexpr double kRadiusShare = 0.007;
constexpr int kTubeSides = 12;
constexpr double kOutlineScale = 1.3;  // the dark rim's radius, of the tube's
// Where no interval is known: a neutral grey between tab20's two greys (categoricalColor 7 and
// 17), so that it reads as "no formation" next to any formation colour.
constexpr std::array<unsigned char, 3> kUnknown = {150, 150, 150};
constexpr int kLabelFontSize = 14;
constexpr double kLabelOffsetPixels = 6.0;  // the name's baseline above the collar

struct Segment {
    double top = 0.0;
    double base = 0.0;
    std::array<unsigned char, 3> colour{};
};

void check(const WellDisplay& well) {
    const auto problem = [&](const std::string& what) {
        return std::invalid_argument("well '" + well.name + "': " + what);
    };
    if (!std::isfinite(well.x) || !std::isfinite(well.y) || !std::isfinite(well.collarZ)) {
        throw problem("its collar's x, y and z must be finite numbers");
    }
    for (const WellDisplay::Interval& interval : well.intervals) {
        if (!std::isfinite(interval.topZ) || !std::isfinite(interval.baseZ)) {
            throw problem("the interval '" + interval.formation + "' has no finite top or base");
        }
        if (interval.baseZ > interval.topZ) {
            throw problem("the interval '" + interval.formation + "' has its base above its top");
        }
    }
}

// The hole from the collar down to the deepest base, once: the intervals from the highest top,
// each cut below what is drawn above it (overlaps drawn once, nothing above the collar), grey
// where no interval is known.
std::vector<Segment> segmentsOf(const WellDisplay& well) {
    std::vector<const WellDisplay::Interval*> sorted;
    for (const WellDisplay::Interval& interval : well.intervals) {
        sorted.push_back(&interval);
    }
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto* a, const auto* b) { return a->topZ > b->topZ; });
    std::vector<Segment> segments;
    double drawnTo = well.collarZ;
    for (const WellDisplay::Interval* interval : sorted) {
        const double top = std::min(interval->topZ, drawnTo);
        if (!(interval->baseZ < top)) {
            continue;  // above the collar, or within what is drawn already
        }
        if (top < drawnTo) {
            segments.push_back({drawnTo, top, kUnknown});
        }
        segments.push_back({top, interval->baseZ, interval->colour});
        drawnTo = interval->baseZ;
    }
    return segments;
}

// A borehole's point (map X/Y, elevation) in the world, through the same frame as the samples.
std::array<double, 3> worldAt(const SurveyFrame& frame, double x, double y, double z) {
    return frame.worldOfMap(x, y, z);
}

// The holes as tubes: in their colours, or (`coloured` false) the dark rim around them.
vtkSmartPointer<vtkActor> tubeActor(vtkPolyData* holes, double radius, bool coloured) {
    vtkNew<vtkTubeFilter> tube;
    tube->SetInputData(holes);
    tube->SetRadius(radius);
    tube->SetNumberOfSides(kTubeSides);
    tube->CappingOn();
    tube->SetVaryRadiusToVaryRadiusOff();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(tube->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    vtkProperty* property = actor->GetProperty();
    if (coloured) {
        mapper->SetScalarModeToUseCellData();
        mapper->SetColorModeToDirectScalars();  // the bytes are the colours, no lookup table
        mapper->ScalarVisibilityOn();
        // Mostly diffuse under the headlight: the side facing the camera shows the formation's
        // own colour, the flanks darken to give the tube its roundness; no highlight to wash the
        // colour out.
        property->SetAmbient(0.15);
        property->SetDiffuse(0.85);
        property->SetSpecular(0.0);
        property->SetInterpolationToPhong();
    } else {
        mapper->ScalarVisibilityOff();
        property->SetColor(0.05, 0.05, 0.05);
        property->LightingOff();
        property->FrontfaceCullingOn();
    }
    return actor;
}

struct Label {
    std::array<double, 3> world{};
    vtkNew<vtkCoordinate> collar;
    vtkNew<vtkTextMapper> mapper;
    vtkNew<vtkActor2D> actor;
    int size[2] = {-1, -1};  // the text's pixels, measured on the first frame
};

constexpr int kLabelGapPixels = 2;  // between two names shown side by side

}  // namespace

struct WellActors::Impl {
    vtkSmartPointer<vtkRenderer> renderer;
    std::vector<WellDisplay> wells;
    bool visible = true;
    double radius = 0.0;
    bool hasTubes = false;
    std::array<double, 6> tubeBounds{};
    vtkSmartPointer<vtkAssembly> tubes;  // one prop: the coloured tubes and their rim
    std::vector<std::unique_ptr<Label>> labels;
    vtkNew<vtkCallbackCommand> beforeRender;
    unsigned long observer = 0;

    void removeProps() {
        if (tubes != nullptr) {
            renderer->RemoveViewProp(tubes);
            tubes = nullptr;
        }
        for (const auto& label : labels) {
            renderer->RemoveViewProp(label->actor);
        }
        labels.clear();
        hasTubes = false;
    }

    // A label is an overlay (never hidden by the volume or the slices), and an overlay of a point
    // behind a perspective camera would show mirrored: those are hidden for this frame. Names
    // that would overlap one nearer the camera are hidden too (nearest first, then in the order
    // given), so a crowd of wells stays readable; turning or zooming brings them back.
    void placeLabels() {
        vtkCamera* camera = renderer->GetActiveCamera();
        double position[3];
        double direction[3];
        camera->GetPosition(position);
        camera->GetDirectionOfProjection(direction);
        const bool perspective = camera->GetParallelProjection() == 0;
        struct Candidate {
            Label* label;
            double ahead;
            double box[4];  // x0, y0, x1, y1 in display pixels
        };
        std::vector<Candidate> candidates;
        for (const auto& label : labels) {
            label->actor->SetVisibility(0);
            double ahead = 0.0;
            for (int c = 0; c < 3; ++c) {
                ahead += (label->world[c] - position[c]) * direction[c];
            }
            if (!visible || (perspective && ahead <= 0.0)) {
                continue;
            }
            if (label->size[0] < 0) {
                label->mapper->GetSize(renderer, label->size);
            }
            const double* at = label->collar->GetComputedDoubleDisplayValue(renderer);

            const double halfWidth = label->size[0] / 2.0 + kLabelGapPixels;
            const double bottom = at[1] + kLabelOffsetPixels - kLabelGapPixels;
            candidates.push_back({label.get(),
                                  ahead,
                                  {at[0] - halfWidth, bottom, at[0] + halfWidth,
                                   bottom + label->size[1] + 2.0 * kLabelGapPixels}});
        }
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.ahead < b.ahead; });
        std::vector<const Candidate*> shown;
        for (const Candidate& c : candidates) {
            const bool overlaps = std::any_of(shown.begin(), shown.end(), [&](const Candidate* o) {
                return c.box[0] < o->box[2] && o->box[0] < c.box[2] && c.box[1] < o->box[3] &&
                       o->box[1] < c.box[3];
            });
            if (!overlaps) {
                c.label->actor->SetVisibility(1);
                shown.push_back(&c);
            }
        }
    }

    static void onStart(vtkObject*, unsigned long, void* self, void*) {
        static_cast<Impl*>(self)->placeLabels();
    }

    void build(const SurveyFrame& frame) {
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> lines;
        vtkNew<vtkUnsignedCharArray> colours;
        colours->SetName("formation colour");
        colours->SetNumberOfComponents(3);
        double low[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
        double high[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (const WellDisplay& well : wells) {
            for (const Segment& s : segmentsOf(well)) {
                const std::array<double, 3> top = worldAt(frame, well.x, well.y, s.top);
                const std::array<double, 3> base = worldAt(frame, well.x, well.y, s.base);
                const vtkIdType ids[2] = {points->InsertNextPoint(top.data()),
                                          points->InsertNextPoint(base.data())};
                lines->InsertNextCell(2, ids);
                colours->InsertNextTypedTuple(s.colour.data());
                for (const auto& p : {top, base}) {
                    for (int c = 0; c < 3; ++c) {
                        low[c] = std::min(low[c], p[c]);
                        high[c] = std::max(high[c], p[c]);
                    }
                }
            }
            if (!well.name.empty()) {
                auto label = std::make_unique<Label>();
                label->world = worldAt(frame, well.x, well.y, well.collarZ);
                label->collar->SetCoordinateSystemToWorld();
                label->collar->SetValue(label->world.data());
                label->mapper->SetInput(well.name.c_str());
                vtkTextProperty* text = label->mapper->GetTextProperty();
                text->SetFontSize(kLabelFontSize);
                text->SetFontFamilyToArial();
                text->BoldOn();
                text->SetColor(1.0, 1.0, 1.0);
                text->ShadowOn();  // dark, legible over bright slices and the black background
                text->SetJustificationToCentered();
                text->SetVerticalJustificationToBottom();
                label->actor->SetMapper(label->mapper);
                // Pixels above the collar's place on screen, whatever the camera.
                vtkCoordinate* at = label->actor->GetPositionCoordinate();
                at->SetCoordinateSystemToDisplay();
                at->SetValue(0.0, kLabelOffsetPixels);
                at->SetReferenceCoordinate(label->collar);
                renderer->AddActor2D(label->actor);
                labels.push_back(std::move(label));
            }
        }
        if (lines->GetNumberOfCells() == 0) {
            return;
        }
        vtkNew<vtkPolyData> holes;
        holes->SetPoints(points);
        holes->SetLines(lines);
        holes->GetCellData()->SetScalars(colours);
        tubes = vtkSmartPointer<vtkAssembly>::New();
        tubes->AddPart(tubeActor(holes, radius, true));
        // A dark rim: the back faces of a slightly wider tube, seen only around the coloured one,
        // so that a tube stands out from a slice of its own formation's colour.
        tubes->AddPart(tubeActor(holes, kOutlineScale * radius, false));
        renderer->AddActor(tubes);
        hasTubes = true;
        const double r = kOutlineScale * radius;
        tubeBounds = {low[0] - r, high[0] + r, low[1] - r, high[1] + r, low[2] - r, high[2] + r};
    }

    void showOrHide() {
        if (tubes != nullptr) {
            tubes->SetVisibility(visible ? 1 : 0);
        }
        for (const auto& label : labels) {
            label->actor->SetVisibility(visible ? 1 : 0);
        }
    }
};

WellActors::WellActors(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
    impl_->renderer = renderer;
    impl_->beforeRender->SetCallback(&Impl::onStart);
    impl_->beforeRender->SetClientData(impl_.get());
}

WellActors::~WellActors() {
    if (impl_->observer != 0) {
        impl_->renderer->RemoveObserver(impl_->observer);
    }
    impl_->removeProps();
}

void WellActors::set(std::vector<WellDisplay> wells, const SurveyFrame& frame,
                     const std::array<double, 6>& volumeBounds) {
    for (const WellDisplay& well : wells) {
        check(well);
    }
    Impl& s = *impl_;
    s.removeProps();
    s.wells = std::move(wells);
    const double diagonal =
        std::hypot(volumeBounds[1] - volumeBounds[0], volumeBounds[3] - volumeBounds[2],
                   volumeBounds[5] - volumeBounds[4]);
    // A grid of one node has no extent: its spacing stands in for it.
    const std::array<double, 3> h = frame.dataSpacing();
    s.radius = kRadiusShare * (diagonal > 0.0 ? diagonal : std::hypot(h[0], h[1], h[2]));
    s.build(frame);
    s.showOrHide();
    if (!s.labels.empty() && s.observer == 0) {
        s.observer = s.renderer->AddObserver(vtkCommand::StartEvent, s.beforeRender);
    }
}

const std::vector<WellDisplay>& WellActors::wells() const {
    return impl_->wells;
}

void WellActors::setVisible(bool visible) {
    impl_->visible = visible;
    impl_->showOrHide();
}

bool WellActors::visible() const {
    return impl_->visible;
}

std::array<double, 6> WellActors::boundsWith(const std::array<double, 6>& bounds) const {
    if (!impl_->hasTubes) {
        return bounds;
    }
    std::array<double, 6> b = bounds;
    for (int c = 0; c < 3; ++c) {
        b[2 * c] = std::min(b[2 * c], impl_->tubeBounds[2 * c]);
        b[2 * c + 1] = std::max(b[2 * c + 1], impl_->tubeBounds[2 * c + 1]);
    }
    return b;
}

}  // namespace seisview::scene
