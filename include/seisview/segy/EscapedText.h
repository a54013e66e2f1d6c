#pragma once
// Text from a file, made safe to quote in a message: a broken manifest or header can hold any
// bytes, and an error message must never carry raw control characters or invalid UTF-8 to a
// terminal or a dialog.

#include <cstddef>
#include <string>
#include <string_view>

namespace seisview::segy {

/// `text` with printable ASCII and valid UTF-8 kept as they are, and every control character, DEL
/// and byte that is not part of valid UTF-8 written as \n, \t, \r or \xNN. Escaping twice
/// changes nothing, so that an error wrapping another's message may escape it again. At most
/// `maxBytes` of `text` are quoted; "..." marks a cut.
std::string escapedText(std::string_view text, std::size_t maxBytes = std::string_view::npos);

}  // namespace seisview::segy
