#include "Interrupt.h"

#include <iomanip>
#include <sstream>

namespace seisview::tools {
namespace {

volatile std::sig_atomic_t signalled = 0;

void onInterrupt(int) {
    signalled = 1;
}

}  // namespace

InterruptGuard::InterruptGuard() {
    signalled = 0;
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previousInt_);
    sigaction(SIGTERM, &action, &previousTerm_);
}

InterruptGuard::~InterruptGuard() {
    sigaction(SIGINT, &previousInt_, nullptr);
    sigaction(SIGTERM, &previousTerm_, nullptr);
}

bool InterruptGuard::interrupted() {
    return signalled != 0;
}

std::string progressLine(const std::string& verb, double fraction, double seconds,
                         const std::string& rate) {
    std::ostringstream line;
    const double left = fraction > 0.0 ? seconds * (1.0 - fraction) / fraction : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    line << "\r" << verb << " [" << std::string(filled, '#') << std::string(width - filled, ' ')
         << "] " << std::setw(3) << static_cast<int>(fraction * 100.0) << "%  " << rate << "  "
         << std::fixed << std::setprecision(0) << std::setw(4) << left << " s left ";
    return line.str();
}

}  // namespace seisview::tools
