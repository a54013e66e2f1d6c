#pragma once
// Progress of a long operation of the segy layer, and how it is cancelled.

#include <functional>

namespace seisview::segy {

/// Progress of a long operation: fraction done in [0, 1]. Returning false cancels it.
using Progress = std::function<bool(double)>;

}  // namespace seisview::segy
