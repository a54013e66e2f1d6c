#pragma once
// Boreholes as the scene draws them: plain data (the app fills it from the well store), so the
// scene needs nothing of the store.

#include <array>
#include <string>
#include <vector>

namespace seisview::scene {

/// A vertical borehole: its collar at (x, y, collarZ) in the work area's coordinates (a kriged
/// work area's x, y, z, up positive), formation intervals down the hole.
struct WellDisplay {
    struct Interval {
        double topZ = 0.0;   // higher
        double baseZ = 0.0;  // lower
        // RGB as drawn: the formation's colour in the legend, so that tubes and slices agree.
        std::array<unsigned char, 3> colour{200, 200, 200};
        std::string formation;
    };
    std::string name;
    double x = 0.0;
    double y = 0.0;
    double collarZ = 0.0;
    // Shallowest first. Drawn from the collar to the deepest base: grey where no interval is
    // known, an overlap once (the higher interval's), nothing above the collar.
    std::vector<Interval> intervals;
};

}  // namespace seisview::scene
