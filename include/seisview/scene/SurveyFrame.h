#pragma once
// Where a work area's samples sit in the scene. The world is the map: metres (or the survey's
// map units) east and north of a local origin, so that the survey shows at its true bin sizes and
// rotation and world coordinates stay small enough for the renderers' floats.
// - Seismic with coordinates: world X/Y = map X/Y of the trace - mapOrigin (the first trace), on
//   the survey's rigid bin grid (workarea::BinGrid), Z = -verticalScale * t increasing downwards
//   (t in ms, or depth). Index space (sample, crossline, inline), samples fastest.
// - Seismic without coordinates: the line numbers are the map (X = inline number, Y = crossline
//   number, one unit a line).
// - Kriged: the grid's own coordinates, world X = x, Y = y, Z = verticalScale * z (z is elevation:
//   up). Index space (x, y, z), x fastest.
// The prop's user matrix maps index space into the world (a rotation with the steps as scales),
// so the samples are never copied.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "seisview/volume/Section.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/SurveyMap.h"

namespace seisview::scene {

/// The three slice orientations, named after the world axis along their normal: InLine slices
/// are normal to world X, CrossLine to Y, TimeSlice to Z. For a kriged work area they are the
/// sections of constant x ("X"), of constant y ("Y") and the horizontal slices of constant z ("Z").
enum class SliceAxis { InLine, CrossLine, TimeSlice };

/// The seismic names: "inline", "crossline", "time" (SurveyFrame::axisName knows kriged ones).
const char* sliceAxisName(SliceAxis axis);

struct SurveyFrame {
    workarea::LineAxis inlines;
    workarea::LineAxis crosslines;
    workarea::SampleAxis samples;
    /// World Z units per ms or depth unit (seismic, a vertical exaggeration: world metres per ms,
    /// 1 the true scale at 2000 m/s two-way) or per unit of z (kriged).
    double verticalScale = 1.0;
    /// Seismic: the survey's bin grid on the map; nothing where its traces carry no coordinates
    /// (the world is then the line numbers).
    std::optional<workarea::BinGrid> bins;
    /// The map point at world X = Y = 0: the first trace of a survey with coordinates, else 0.
    workarea::MapPoint mapOrigin;
    /// The two-way velocity that places depths (boreholes) in a time survey's world, m/s.
    static constexpr double kTimeDepthVelocity = 2000.0;
    /// A kriged work area: `grid` (x, y, z) places it, the line and sample axes are unused.
    bool kriged = false;
    std::array<workarea::GridAxis, 3> grid{};

    static SurveyFrame fromManifest(const workarea::Manifest& manifest, double verticalScale = 1.0);
    /// A vertical scale that makes the vertical axis (time, or z) as long in the world as the
    /// longer horizontal one (in map units where the survey has coordinates).
    static double automaticVerticalScale(const workarea::Manifest& manifest);

    // Seismic only.
    double inlineNumber(double inlineIndex) const {
        return inlines.first + inlineIndex * inlines.step;
    }
    double crosslineNumber(double crosslineIndex) const {
        return crosslines.first + crosslineIndex * crosslines.step;
    }
    double timeMs(double sampleIndex) const {
        return samples.firstMs + sampleIndex * samples.intervalUs / 1000.0;
    }
    double inlineIndexOf(double inlineNumber) const {
        return (inlineNumber - inlines.first) / inlines.step;
    }
    double crosslineIndexOf(double crosslineNumber) const {
        return (crosslineNumber - crosslines.first) / crosslines.step;
    }
    double sampleIndexOf(double timeMs) const {
        return (timeMs - samples.firstMs) * 1000.0 / samples.intervalUs;
    }

    /// The index axis (0 the fastest) that a slice of `axis` holds fixed: seismic 2 (inline),
    /// 1 (crossline), 0 (sample); kriged 0 (x), 1 (y), 2 (z).
    int dataAxis(SliceAxis axis) const;
    /// The axis's name in JSON and on command lines: "inline", "crossline", "time"; kriged "x",
    /// "y", "z".
    const char* axisName(SliceAxis axis) const;
    /// For the user: "Inline", "Crossline", "Time"; kriged "X", "Y", "Z".
    const char* axisTitle(SliceAxis axis) const;
    /// The unit of a position along the axis: "" for line numbers, the sample unit ("ms");
    /// kriged the grid axis's unit (often empty: the samples' file does not say).
    std::string axisUnit(SliceAxis axis) const;

    /// The number of positions along an axis, and the index of a survey value on it (line number,
    /// ms, or a grid coordinate), fractional.
    std::int64_t count(SliceAxis axis) const;
    double indexOf(SliceAxis axis, double surveyValue) const;
    double surveyValueOf(SliceAxis axis, double index) const;

    /// World point of index coordinates, fastest first ((sample, crossline, inline) or (x, y,
    /// z)), fractions allowed.
    std::array<double, 3> worldOf(double i0, double i1, double i2) const;
    /// Index coordinates (fastest first) of a world point.
    std::array<double, 3> indexOf(const std::array<double, 3>& world) const;
    /// The 4x4 matrix (row-major, as vtkMatrix4x4::DeepCopy takes it) from index space to world.
    std::array<double, 16> indexToWorld() const;
    /// The spacing of the image data along the index axes: |step| in world units.
    std::array<double, 3> dataSpacing() const;
    /// The prop matrix from the image data (origin 0, dataSpacing()) to the world: a rotation (the
    /// permutation of the axes) and a translation, so that distances are the same in the data and
    /// in the world, which VTK's mappers need for their sample and unit distances.
    std::array<double, 16> dataToWorld() const;

    // --- Sections (volume/Section.h) in this frame's world -----------------------------------
    /// The length of one index step along each index axis in world units (dataSpacing()): the
    /// metric that makes sections' distances and planes world ones.
    volume::IndexMetric indexMetric() const { return dataSpacing(); }
    /// An axis slice as the scene and the 2-D view show it: an InLine's columns along the
    /// crosslines, a CrossLine's along the inlines, rows down the vertical axis from its top (time
    /// down; a kriged grid's z from its highest node); a TimeSlice (kriged: horizontal) as a map,
    /// columns along the inlines (x), rows from the highest crossline (y) down. Throws
    /// volume::VolumeError for an index outside the volume.
    volume::Section axisSection(const volume::Dims& dims, SliceAxis axis, std::int64_t index) const;
    /// The in-plane directions (index metric space) of a plane with this world normal, as the
    /// 2-D view shows it: rows down the screen along the world's down (or, for a horizontal
    /// plane, along -Y, a map), columns along +X where they can be.
    volume::PlaneAxes sectionPlaneAxes(const std::array<double, 3>& worldNormal) const;
    /// A direction in the world as one in index metric space, and back.
    std::array<double, 3> metricDirectionOf(const std::array<double, 3>& worldDirection) const;
    std::array<double, 3> worldDirectionOf(const std::array<double, 3>& metricDirection) const;
    // --- The map ------------------------------------------------------------------------------
    /// Whether the world is the map (a kriged grid, or a survey with coordinates).
    bool georeferenced() const { return kriged || bins.has_value(); }
    /// The map X/Y of a world point; nothing where the world is line numbers.
    std::optional<workarea::MapPoint> mapOf(const std::array<double, 3>& world) const;
    /// The world point of a map position and an elevation (metres, up; a borehole's z): kriged
    /// grids take it as it is; a depth survey as depth below elevation 0 (in its depth unit); a
    /// time survey in two-way time at kTimeDepthVelocity. Throws std::logic_error where the world
    /// is line numbers.
    std::array<double, 3> worldOfMap(double x, double y, double elevation) const;
    /// The horizontal world directions (unit) of increasing inline and crossline index (kriged:
    /// x and y), and whether they make a mirror image of the plan (inline x crossline pointing
    /// down).
    std::array<double, 3> inlineDirection() const;
    std::array<double, 3> crosslineDirection() const;
    bool mirrored() const;

    /// The index point of a map position given along the InLine and CrossLine axes (line numbers,
    /// or a kriged grid's x and y); its vertical coordinate 0.
    volume::IndexPoint mapIndexOf(double inlineValue, double crosslineValue) const;
    /// The index axis that points down the screen in vertical sections (seismic 0, kriged 2).
    int verticalDataAxis() const { return dataAxis(SliceAxis::TimeSlice); }
};

}  // namespace seisview::scene
