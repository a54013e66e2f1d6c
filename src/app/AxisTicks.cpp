// Axis ticks (AxisTicks.h).
#include "seisview/app/AxisTicks.h"

#include <algorithm>
#include <cmath>

namespace seisview::app {

double niceTickStep(double span, int wanted) {
    const double raw = std::abs(span) / std::max(wanted, 1);
    if (!(raw > 0.0) || !std::isfinite(raw)) {
        return 1.0;
    }
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double factor : {1.0, 2.0, 5.0}) {
        if (factor * power >= raw) {
            return factor * power;
        }
    }
    return 10.0 * power;
}

}  // namespace seisview::app
