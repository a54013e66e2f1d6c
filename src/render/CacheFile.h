#pragma once
// Writing the derived caches (the quantised copy, the min-max grid) so that no reader ever sees
// half of one. Internal to the render layer.

#include <functional>
#include <istream>
#include <ostream>
#include <string>

namespace seisview::render::detail {

/// A fixed-size field of a cache file, in this machine's (little-endian) byte order.
template <typename T>
void writeValue(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
bool readValue(std::istream& in, T& value) {
    return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(T)));
}

/// Writes `file` through a temporary file beside it, renamed into place, making its folder
/// where missing: a crash leaves the old file or none. `write` fills the stream. Throws
/// std::runtime_error naming the file and `what` it was to hold.
void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write);

}  // namespace seisview::render::detail
