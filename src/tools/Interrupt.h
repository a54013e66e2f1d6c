#pragma once
// Ctrl-C and SIGTERM turned into a cancel for long subcommands (convert, krige), so that the
// work-area writer removes its temporary files; and the progress bar they draw on a terminal.
// Internal to src/tools.

#include <csignal>
#include <string>

namespace seisview::tools {

/// Catches SIGINT and SIGTERM while it lives; the previous handlers come back after.
class InterruptGuard {
  public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    /// True once a signal came.
    static bool interrupted();

  private:
    struct sigaction previousInt_ {};
    struct sigaction previousTerm_ {};
};

/// "\r<verb> [#####     ]  42%  <rate>  12 s left ": one line redrawn in place.
std::string progressLine(const std::string& verb, double fraction, double seconds,
                         const std::string& rate);

}  // namespace seisview::tools
