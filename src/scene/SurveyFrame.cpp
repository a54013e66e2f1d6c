#include "seisview/scene/SurveyFrame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seisview::scene {

const char* sliceAxisName(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::InLine:
            return "inline";
        case SliceAxis::CrossLine:
            return "crossline";
        case SliceAxis::TimeSlice:
            return "time";
    }
    return "?";
}

SurveyFrame SurveyFrame::fromManifest(const workarea::Manifest& manifest, double verticalScale) {
    if (manifest.inlines.step == 0 || manifest.crosslines.step == 0 ||
        !(manifest.samples.intervalUs > 0.0)) {
        throw std::invalid_argument("the work area's line steps or sample interval are zero");
    }
    if (!(verticalScale > 0.0)) {
        throw std::invalid_argument("the vertical scale must be positive");
    }
    SurveyFrame f;
    f.inlines = manifest.inlines;
    f.crosslines = manifest.crosslines;
    f.samples = manifest.samples;
    f.verticalScale = verticalScale;
    return f;
}

double SurveyFrame::automaticVerticalScale(const workarea::Manifest& m) {
    const double inlines =
        std::fabs(static_cast<double>(m.inlines.step)) * static_cast<double>(m.inlines.count - 1);
    const double crosslines = std::fabs(static_cast<double>(m.crosslines.step)) *
                              static_cast<double>(m.crosslines.count - 1);
    const double time = m.samples.intervalUs / 1000.0 * static_cast<double>(m.samples.count - 1);
    const double horizontal = std::max({inlines, crosslines, 1.0});
    return time > 0.0 ? horizontal / time : 1.0;
}

std::int64_t SurveyFrame::count(SliceAxis axis) const {
    switch (axis) {
        case SliceAxis::InLine:
            return inlines.count;
        case SliceAxis::CrossLine:
            return crosslines.count;
        case SliceAxis::TimeSlice:
            return samples.count;
    }
    return 0;
}

double SurveyFrame::indexOf(SliceAxis axis, double surveyValue) const {
    switch (axis) {
        case SliceAxis::InLine:
            return inlineIndexOf(surveyValue);
        case SliceAxis::CrossLine:
            return crosslineIndexOf(surveyValue);
        case SliceAxis::TimeSlice:
            return sampleIndexOf(surveyValue);
    }
    return 0.0;
}

double SurveyFrame::surveyValueOf(SliceAxis axis, double index) const {
    switch (axis) {
        case SliceAxis::InLine:
            return inlineNumber(index);
        case SliceAxis::CrossLine:
            return crosslineNumber(index);
        case SliceAxis::TimeSlice:
            return timeMs(index);
    }
    return 0.0;
}

std::array<double, 3> SurveyFrame::worldOf(double sample, double crossline,
                                           double inlineIndex) const {
    return {inlineNumber(inlineIndex), crosslineNumber(crossline), -verticalScale * timeMs(sample)};
}

std::array<double, 3> SurveyFrame::indexOf(const std::array<double, 3>& world) const {
    return {sampleIndexOf(-world[2] / verticalScale), crosslineIndexOf(world[1]),
            inlineIndexOf(world[0])};
}

std::array<double, 16> SurveyFrame::indexToWorld() const {
    // Columns: the sample axis goes to -Z, the crossline axis to Y, the inline axis to X.
    const double dz = -verticalScale * samples.intervalUs / 1000.0;
    return {0.0,
            0.0,
            static_cast<double>(inlines.step),
            static_cast<double>(inlines.first),
            0.0,
            static_cast<double>(crosslines.step),
            0.0,
            static_cast<double>(crosslines.first),
            dz,
            0.0,
            0.0,
            -verticalScale * samples.firstMs,
            0.0,
            0.0,
            0.0,
            1.0};
}

std::array<double, 3> SurveyFrame::dataSpacing() const {
    return {verticalScale * samples.intervalUs / 1000.0,
            std::fabs(static_cast<double>(crosslines.step)),
            std::fabs(static_cast<double>(inlines.step))};
}

std::array<double, 16> SurveyFrame::dataToWorld() const {
    // The sample axis to -Z, the crossline axis to +-Y, the inline axis to +-X (the sign of the
    // step; a survey with one decreasing axis is mirrored, which the improved mapper refuses).
    const double x = inlines.step > 0 ? 1.0 : -1.0;
    const double y = crosslines.step > 0 ? 1.0 : -1.0;
    return {0.0,  0.0, x,   static_cast<double>(inlines.first),
            0.0,  y,   0.0, static_cast<double>(crosslines.first),
            -1.0, 0.0, 0.0, -verticalScale * samples.firstMs,
            0.0,  0.0, 0.0, 1.0};
}

}  // namespace seisview::scene
