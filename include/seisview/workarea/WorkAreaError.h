#pragma once

#include <stdexcept>
#include <string>

namespace seisview::workarea {

/// A work area could not be made, read or changed; the message names the folder or file.
class WorkAreaError : public std::runtime_error {
  public:
    WorkAreaError(const std::string& path, const std::string& message)
        : std::runtime_error(path + ": " + message), path_(path) {}
    const std::string& path() const { return path_; }

  private:
    std::string path_;
};

}  // namespace seisview::workarea
