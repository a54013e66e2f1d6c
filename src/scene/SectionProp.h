#pragma once
// Internal to the scene: how a section (volume/Section.h) of any kind is drawn in 3-D. A plane
// (an axis slice or an oblique one) is one flat panel, a random line one panel per segment; each
// panel is a vtkImageSlice over a 2-D image of the section's samples, placed by a matrix from
// (column, row) to the world, so every slice shares VTK's image display: the lookup table, NaN
// drawn see-through (no estimate, or clipped away), opacity, picking.

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "seisview/scene/SurveyFrame.h"
#include "seisview/volume/Section.h"

class vtkImageProperty;
class vtkProp;
class vtkProp3D;
class vtkRenderer;

namespace seisview::scene {

class SectionProp {
  public:
    SectionProp(vtkRenderer* renderer, vtkImageProperty* property);
    ~SectionProp();
    SectionProp(const SectionProp&) = delete;
    SectionProp& operator=(const SectionProp&) = delete;

    /// Draws `section` with its `values` (column after column, NaN see-through), replacing what
    /// was drawn.
    void show(const volume::Section& section, const std::vector<float>& values,
              const SurveyFrame& frame);
    void setVisible(bool visible);
    bool visible() const { return visible_; }
    /// The first panel's prop (the whole slice for a plane); null while nothing is drawn.
    vtkProp3D* prop() const;
    bool owns(const vtkProp* prop) const;

    /// The nearest point where the segment a..b (world) crosses a panel, as the fraction along
    /// it and the world point; nullopt when it crosses none.
    struct Hit {
        double t;
        std::array<double, 3> world;
    };
    std::optional<Hit> intersect(const std::array<double, 3>& a,
                                 const std::array<double, 3>& b) const;

  private:
    struct Panel;
    vtkRenderer* renderer_;
    vtkImageProperty* property_;
    bool visible_ = true;
    std::vector<std::unique_ptr<Panel>> panels_;
};

}  // namespace seisview::scene
