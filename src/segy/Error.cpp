#include "seisview/segy/Error.h"

#include "seisview/segy/EscapedText.h"

namespace seisview::segy {
namespace {

std::string describe(const std::string& path, const std::string& message,
                     std::optional<std::uint64_t> byteOffset, std::optional<std::int64_t> trace) {
    std::string text = path;
    if (trace) {
        text += ": trace " + std::to_string(*trace);
    }
    if (byteOffset) {
        text += (trace ? ", byte " : ": byte ") + std::to_string(*byteOffset);
    }
    return escapedText(text + ": " + message);  // a header's bytes may be quoted
}

}  // namespace

SegyError::SegyError(std::string path, std::string message, std::optional<std::uint64_t> byteOffset,
                     std::optional<std::int64_t> trace)
    : std::runtime_error(describe(path, message, byteOffset, trace)),
      path_(std::move(path)),
      message_(std::move(message)),
      byteOffset_(byteOffset),
      trace_(trace) {}

}  // namespace seisview::segy
