#pragma once

#include <stdexcept>
#include <string>

#include "seisview/segy/EscapedText.h"

namespace seisview::workarea {

/// A work area could not be made, read or changed; the message names the folder or file. What
/// it quotes of a file's bytes is escaped (segy::escapedText).
class WorkAreaError : public std::runtime_error {
  public:
    WorkAreaError(const std::string& path, const std::string& message)
        : std::runtime_error(segy::escapedText(path + ": " + message)), path_(path) {}
    const std::string& path() const { return path_; }

  private:
    std::string path_;
};

}  // namespace seisview::workarea
