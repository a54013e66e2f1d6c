#pragma once
// One file written so that no reader ever sees half of it: the caches, exported tables, images.

#include <functional>
#include <ostream>
#include <string>

namespace seisview::workarea {

/// Writes `file` through a temporary file beside it (a name of this process's own), renamed
/// into place: a crash or an error leaves the old file or none, never a part. `write` fills the
/// stream. With `makeFolder` the file's folder is made where missing (its parent must exist).
/// Throws std::runtime_error naming the file and `what` it was to hold; an exception from `write`
/// (a cancel) is passed on, with the temporary file removed.
void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write, bool makeFolder = false);

}  // namespace seisview::workarea
