#pragma once
// The scene's boreholes (Scene::setWells): one tube actor for every well's intervals and a name
// label per well, on the scene's renderer. Internal to the scene layer; VTK stays in the .cpp.

#include <array>
#include <memory>
#include <vector>

#include "seisview/scene/SurveyFrame.h"
#include "seisview/scene/Wells.h"

class vtkRenderer;

namespace seisview::scene {

class WellActors {
  public:
    explicit WellActors(vtkRenderer* renderer);
    ~WellActors();  // takes its props off the renderer
    WellActors(const WellActors&) = delete;
    WellActors& operator=(const WellActors&) = delete;

    /// Replaces the wells drawn (none: nothing left on the renderer). `frame` places them as it
    /// places the volume; `volumeBounds` (world xmin, xmax, ymin, ymax, zmin, zmax) sizes the
    /// tubes. A well with no interval below its collar shows its name only. Throws
    /// std::invalid_argument for a non-finite coordinate or an interval whose base is above its
    /// top, naming the well; nothing changes then.
    void set(std::vector<WellDisplay> wells, const SurveyFrame& frame,
             const std::array<double, 6>& volumeBounds);
    const std::vector<WellDisplay>& wells() const;

    void setVisible(bool visible);
    bool visible() const;

    /// `bounds` grown to hold the tubes (unchanged without wells): for the camera's clipping range.
    std::array<double, 6> boundsWith(const std::array<double, 6>& bounds) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace seisview::scene
