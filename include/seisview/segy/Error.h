#pragma once
// Errors of the segy layer. Every error names the file and, where it applies, the byte offset and
// the trace, so that a user can find the fault with a hex editor.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace seisview::segy {

class SegyError : public std::runtime_error {
  public:
    SegyError(std::string path, std::string message, std::optional<std::uint64_t> byteOffset = {},
              std::optional<std::int64_t> trace = {});

    const std::string& path() const { return path_; }
    const std::string& message() const { return message_; }
    std::optional<std::uint64_t> byteOffset() const { return byteOffset_; }
    std::optional<std::int64_t> trace() const { return trace_; }

  private:
    std::string path_;
    std::string message_;
    std::optional<std::uint64_t> byteOffset_;
    std::optional<std::int64_t> trace_;
};

}  // namespace seisview::segy
