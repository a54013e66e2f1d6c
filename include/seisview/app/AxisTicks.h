#pragma once
// Axis ticks shared by the window's plots and views.

namespace seisview::app {

/// A tick step of 1, 2 or 5 times a power of ten giving about `wanted` ticks over `span`.
double niceTickStep(double span, int wanted);

}  // namespace seisview::app
