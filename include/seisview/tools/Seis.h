#pragma once
// The `seis` command: subcommands that users script and that the tests and benchmarks drive.
// Output goes to the streams given; nothing here prints on its own.

#include <ostream>
#include <string>
#include <vector>

namespace seisview::tools {

/// Exit status: 0 success; 1 the input or the work could not be handled; 2 a wrong command line;
/// 3 `seis info` found the work area damaged (and said what is wrong).
enum ExitStatus { kSuccess = 0, kFailure = 1, kUsage = 2, kDamaged = 3 };

/// Runs `seis` with `args` (without the program name). Progress bars go to `err` only when
/// `errIsTerminal`.
int runSeis(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            bool errIsTerminal = false);

}  // namespace seisview::tools
