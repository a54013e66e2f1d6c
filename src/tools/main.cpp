#include <unistd.h>

#include <csignal>
#include <iostream>

#include "seisview/tools/Seis.h"

int main(int argc, char** argv) {
    // Past the file size limit (ulimit -f) a write is to fail with EFBIG, which the writers turn
    // into a message and a clean-up, not to kill the process with SIGXFSZ.
    std::signal(SIGXFSZ, SIG_IGN);
    std::ios::sync_with_stdio(false);
    const std::vector<std::string> args(argv + 1, argv + argc);
    return seisview::tools::runSeis(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
