#pragma once
// Writing the derived caches (the quantised copy, the min-max grid) so that no reader ever sees
// half of one. Internal to the render layer.

#include <functional>
#include <ostream>
#include <string>

namespace seisview::render::detail {

/// Writes `file` through a temporary file beside it, renamed into place, making its folder
/// where missing: a crash leaves the old file or none. `write` fills the stream. Throws
/// std::runtime_error naming the file and `what` it was to hold.
void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write);

}  // namespace seisview::render::detail
