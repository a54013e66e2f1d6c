#pragma once
// Where a work area's samples sit in the scene: InLine numbers along world X, CrossLine numbers
// along world Y, time (ms, or depth) along world Z increasing downwards (Z = -verticalScale * t).
// The volume's index space is (sample, crossline, inline), samples fastest; the prop's user matrix
// maps it into the world (a permutation with the steps as scales), so the samples are never copied.

#include <array>
#include <cstdint>

#include "seisview/workarea/Manifest.h"

namespace seisview::scene {

enum class SliceAxis { InLine, CrossLine, TimeSlice };

const char* sliceAxisName(SliceAxis axis);

struct SurveyFrame {
    workarea::LineAxis inlines;
    workarea::LineAxis crosslines;
    workarea::SampleAxis samples;
    double verticalScale = 1.0;  // world Z units per ms (a vertical exaggeration)

    static SurveyFrame fromManifest(const workarea::Manifest& manifest, double verticalScale = 1.0);
    /// A vertical scale that makes the time axis as long in the world as the longer line axis.
    static double automaticVerticalScale(const workarea::Manifest& manifest);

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

    /// The number of positions along an axis, and the index of a survey value on it (line number
    /// or ms), fractional.
    std::int64_t count(SliceAxis axis) const;
    double indexOf(SliceAxis axis, double surveyValue) const;
    double surveyValueOf(SliceAxis axis, double index) const;

    /// World point of index coordinates (sample, crossline, inline), fractions allowed.
    std::array<double, 3> worldOf(double sample, double crossline, double inlineIndex) const;
    /// Index coordinates (sample, crossline, inline) of a world point.
    std::array<double, 3> indexOf(const std::array<double, 3>& world) const;
    /// The 4x4 matrix (row-major, as vtkMatrix4x4::DeepCopy takes it) from index space to world.
    std::array<double, 16> indexToWorld() const;
    /// The spacing of the image data along (sample, crossline, inline): |step| in world units.
    std::array<double, 3> dataSpacing() const;
    /// The prop matrix from the image data (origin 0, dataSpacing()) to the world: a rotation (the
    /// permutation of the axes) and a translation, so that distances are the same in the data and
    /// in the world, which VTK's mappers need for their sample and unit distances.
    std::array<double, 16> dataToWorld() const;
};

}  // namespace seisview::scene
