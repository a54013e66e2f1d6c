#pragma once
// Internal to the scene: the 3-D view's annotations (Scene.h, "Annotations"): axes along the
// survey's edges labelled in survey units, a north arrow in a corner, a colour bar. They live on
// the scene's renderer and are placed again before every frame (the renderer's StartEvent), from
// the camera and the survey frame as they are then, so that they follow the camera, a new
// vertical scale and a new colour map without the scene telling them.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/Scene.h"
#include "seisview/scene/SurveyFrame.h"
#include "seisview/volume/Volume.h"

class vtkRenderer;
class vtkScalarBarActor;

namespace seisview::scene {

/// What the colour bar shows: a colour map and its title.
struct ColorBarContent {
    ColorMap map;
    std::string title;
};

class SceneAnnotations {
  public:
    /// `frame` is read before every frame and must outlive this; `colorBar` says what the bar
    /// shows (nothing: no bar, as while the formations' legend is shown).
    SceneAnnotations(vtkRenderer* renderer, const SurveyFrame& frame, const volume::Dims& dims,
                     std::function<std::optional<ColorBarContent>()> colorBar);
    ~SceneAnnotations();  // takes its props off the renderer
    SceneAnnotations(const SceneAnnotations&) = delete;
    SceneAnnotations& operator=(const SceneAnnotations&) = delete;

    void setAxesVisible(bool visible);
    bool axesVisible() const;
    /// As placed for the last frame (or for the camera now, before the first).
    std::array<AxisAnnotation, 3> axes() const;

    /// Wanted; drawn only where the world is the map (SurveyFrame::georeferenced).
    void setNorthArrowVisible(bool visible);
    bool northArrowVisible() const;

    void setColorBarVisible(bool visible);
    bool colorBarVisible() const;
    /// The bar with what it shows now; null until it is first wanted.
    vtkScalarBarActor* colorBar() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace seisview::scene
