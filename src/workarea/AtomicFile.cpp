// One file written through a temporary file renamed into place (AtomicFile.h).
#include "seisview/workarea/AtomicFile.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace seisview::workarea {

void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write, bool makeFolder) {
    namespace fs = std::filesystem;
    const fs::path target(file);
    std::error_code error;
    if (makeFolder && target.has_parent_path()) {
        fs::create_directories(target.parent_path(), error);
        if (error) {
            throw std::runtime_error(target.parent_path().string() +
                                     ": cannot make the folder: " + error.message());
        }
    }
    // A name of this process's own, so that two writers never share a temporary file.
    static std::atomic<unsigned> writes{0};
    fs::path temporary = target;
    temporary += ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(writes++);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        try {
            if (out) {
                write(out);
            }
        } catch (...) {  // a failed or cancelled writer leaves no temporary file behind
            out.close();
            fs::remove(temporary, error);
            throw;
        }
        out.close();
        if (!out) {
            fs::remove(temporary, error);
            throw std::runtime_error(
                file + ": cannot write " + what +
                (fs::is_directory(
                     target.parent_path().empty() ? fs::path(".") : target.parent_path(), error)
                     ? std::string(" (disk full, or no permission?)")
                     : std::string(" (no such folder)")));
        }
    }
    fs::rename(temporary, target, error);
    if (error) {
        const std::string reason = error.message();
        fs::remove(temporary, error);
        throw std::runtime_error(file + ": cannot put " + what + " in place: " + reason);
    }
}

}  // namespace seisview::workarea
