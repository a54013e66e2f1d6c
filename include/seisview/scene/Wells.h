#pragma once
// Boreholes as the scene draws them: plain data (the app fills it from the well store), so the
// scene needs nothing of the store.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seisview/wells/WellStore.h"
#include "seisview/workarea/Manifest.h"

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

using Rgb8 = std::array<unsigned char, 3>;

/// The colours formations take in a work area's scene, by name: those the work area holds in the
/// colours its slices and legend show (formationColors), the store's others in the store's
/// colour, so a borehole's formations match the sections around it.
std::map<std::string, Rgb8> wellColours(const workarea::Manifest& workArea,
                                        const std::vector<wells::FormationRecord>& formations);

/// A store's well as the scene draws it: its tops as intervals (z = elevation - depth; the last
/// one's base the total depth when the top has none; a formation not in `colours` grey). Nullopt
/// when the well has no collar elevation, so it cannot be placed in z.
std::optional<WellDisplay> wellDisplayOf(const wells::WellRecord& well,
                                         const std::map<std::string, Rgb8>& colours);

}  // namespace seisview::scene
