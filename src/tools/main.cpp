#include <unistd.h>

#include <iostream>

#include "seisview/tools/Seis.h"

int main(int argc, char** argv) {
    std::ios::sync_with_stdio(false);
    const std::vector<std::string> args(argv + 1, argv + argc);
    return seisview::tools::runSeis(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
