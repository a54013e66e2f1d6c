#include "SectionProp.h"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageSlice.h>
#include <vtkImageSliceMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>

#include <cmath>

namespace seisview::scene {

namespace {

using Vec = std::array<double, 3>;

double dot(const Vec& a, const Vec& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec minus(const Vec& a, const Vec& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec worldOf(const SurveyFrame& frame, const volume::IndexPoint& p) {
    return frame.worldOf(p[0], p[1], p[2]);
}

}  // namespace

struct SectionProp::Panel {
    vtkSmartPointer<vtkImageData> image;
    vtkNew<vtkImageSliceMapper> mapper;
    vtkNew<vtkImageSlice> prop;
    vtkNew<vtkMatrix4x4> matrix;
    // The world point of column 0, row 0, and the world steps from a column and a row to the next.
    Vec origin{};
    Vec across{};
    Vec down{};
    std::int64_t columns = 0;
    std::int64_t rows = 0;
};

SectionProp::SectionProp(vtkRenderer* renderer, vtkImageProperty* property)
    : renderer_(renderer), property_(property) {}

SectionProp::~SectionProp() {
    for (const auto& panel : panels_) {
        renderer_->RemoveViewProp(panel->prop);
    }
}

void SectionProp::show(const volume::Section& section, const std::vector<float>& values,
                       const SurveyFrame& frame) {
    if (section.empty()) {
        for (const auto& panel : panels_) {
            renderer_->RemoveViewProp(panel->prop);
        }
        panels_.clear();
        return;
    }
    // A plane is one panel; a random line one per segment between nodes (or one for a single
    // trace).
    std::vector<std::pair<std::int64_t, std::int64_t>> spans;
    if (section.nodeColumns.size() >= 2) {
        for (std::size_t k = 1; k < section.nodeColumns.size(); ++k) {
            if (section.nodeColumns[k] > section.nodeColumns[k - 1]) {
                spans.emplace_back(section.nodeColumns[k - 1], section.nodeColumns[k]);
            }
        }
    }
    if (spans.empty()) {
        spans.emplace_back(0, section.columnCount() - 1);
    }
    // Panels are kept from one showing to the next (a slice moved keeps its props), made or
    // dropped as the count of segments changes.
    while (panels_.size() > spans.size()) {
        renderer_->RemoveViewProp(panels_.back()->prop);
        panels_.pop_back();
    }
    while (panels_.size() < spans.size()) {
        auto panel = std::make_unique<Panel>();
        panel->mapper->SliceFacesCameraOff();
        panel->mapper->SliceAtFocalPointOff();
        panel->mapper->SetOrientationToZ();
        panel->mapper->SetSliceNumber(0);
        panel->prop->SetMapper(panel->mapper);
        panel->prop->SetProperty(property_);
        panel->prop->SetUserMatrix(panel->matrix);
        panel->prop->SetVisibility(visible_ ? 1 : 0);
        renderer_->AddViewProp(panel->prop);
        panels_.push_back(std::move(panel));
    }
    const std::int64_t rows = section.rows;
    for (std::size_t index = 0; index < spans.size(); ++index) {
        const auto [first, last] = spans[index];
        Panel& p = *panels_[index];
        p.columns = last - first + 1;
        p.rows = rows;
        p.origin = worldOf(frame, section.columns[static_cast<std::size_t>(first)]);
        const Vec rowEnd = worldOf(frame, section.pointAt(first, 1.0));
        p.down = minus(rowEnd, p.origin);
        if (p.columns > 1) {
            const Vec end = worldOf(frame, section.columns[static_cast<std::size_t>(last)]);
            const Vec span = minus(end, p.origin);
            const double n = static_cast<double>(p.columns - 1);
            p.across = {span[0] / n, span[1] / n, span[2] / n};
        } else {
            // One trace: a panel one pixel wide, across the line of sight's usual direction.
            const std::array<double, 3> h = frame.dataSpacing();
            p.across = {std::min(h[1], h[2]), 0.0, 0.0};
            if (std::abs(p.down[0]) > 0.0) {
                p.across = {0.0, std::min(h[1], h[2]), 0.0};
            }
        }
        Vec normal = cross(p.across, p.down);
        const double length = std::sqrt(dot(normal, normal));
        normal = length > 0.0 ? Vec{normal[0] / length, normal[1] / length, normal[2] / length}
                              : Vec{0.0, 0.0, 1.0};

        // A new image each time: the mapper sees a new input and uploads it again.
        p.image = vtkSmartPointer<vtkImageData>::New();
        p.image->SetDimensions(static_cast<int>(p.columns), static_cast<int>(rows), 1);
        vtkNew<vtkFloatArray> scalars;
        scalars->SetName("values");
        scalars->SetNumberOfValues(static_cast<vtkIdType>(p.columns * rows));
        float* to = scalars->GetPointer(0);
        for (std::int64_t c = 0; c < p.columns; ++c) {
            const float* column = values.data() + (first + c) * rows;
            for (std::int64_t r = 0; r < rows; ++r) {
                to[r * p.columns + c] = column[r];
            }
        }
        p.image->GetPointData()->SetScalars(scalars);

        for (int i = 0; i < 3; ++i) {
            const auto k = static_cast<std::size_t>(i);
            p.matrix->SetElement(i, 0, p.across[k]);
            p.matrix->SetElement(i, 1, p.down[k]);
            p.matrix->SetElement(i, 2, normal[k]);
            p.matrix->SetElement(i, 3, p.origin[k]);
        }
        p.matrix->Modified();
        p.mapper->SetInputData(p.image);
        // A panel one trace wide or one sample tall would be drawn with no width: whole pixels.
        p.mapper->SetBorder(p.columns == 1 || rows == 1 ? 1 : 0);
    }
}

void SectionProp::setVisible(bool visible) {
    visible_ = visible;
    for (const auto& panel : panels_) {
        panel->prop->SetVisibility(visible ? 1 : 0);
    }
}

vtkProp3D* SectionProp::prop() const {
    return panels_.empty() ? nullptr : panels_.front()->prop.GetPointer();
}

bool SectionProp::owns(const vtkProp* prop) const {
    for (const auto& panel : panels_) {
        if (static_cast<const vtkProp*>(panel->prop.GetPointer()) == prop) {
            return true;
        }
    }
    return false;
}

std::optional<SectionProp::Hit> SectionProp::intersect(const std::array<double, 3>& a,
                                                       const std::array<double, 3>& b) const {
    std::optional<Hit> best;
    for (const auto& panel : panels_) {
        const Panel& p = *panel;
        const Vec normal = cross(p.across, p.down);
        const Vec ray = minus(b, a);
        const double denominator = dot(ray, normal);
        if (denominator == 0.0) {
            continue;
        }
        const double t = dot(minus(p.origin, a), normal) / denominator;
        if (!(t >= 0.0 && t <= 1.0) || (best && t >= best->t)) {
            continue;
        }
        const Vec hit{a[0] + t * ray[0], a[1] + t * ray[1], a[2] + t * ray[2]};
        const Vec d = minus(hit, p.origin);
        // The panels' steps are perpendicular (a plane's in-plane axes; a random line's
        // horizontal and vertical ones), so the column and row are projections.
        const double column = dot(d, p.across) / dot(p.across, p.across);
        const double row = dot(d, p.down) / dot(p.down, p.down);
        const double columnSlack = p.columns == 1 ? 0.5 : 1e-9;
        const double rowSlack = p.rows == 1 ? 0.5 : 1e-9;
        if (column < -columnSlack || column > static_cast<double>(p.columns - 1) + columnSlack ||
            row < -rowSlack || row > static_cast<double>(p.rows - 1) + rowSlack) {
            continue;
        }
        best = Hit{t, hit};
    }
    return best;
}

}  // namespace seisview::scene
