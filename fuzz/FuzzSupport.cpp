#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "FuzzEntries.h"

namespace seisview::fuzz {

const std::vector<Entry>& entries() {
    static const std::vector<Entry> list = {
        {"segy", segyEntry},
        {"manifest", manifestEntry},
        {"workarea", workAreaEntry},
        {"borehole", boreholeEntry},
        {"transfer_preset", transferPresetEntry},
    };
    return list;
}

namespace {

struct Scratch {
    std::string path;
    Scratch() {
        std::error_code error;
        // /dev/shm keeps the millions of small writes off the disk.
        std::filesystem::path base = "/dev/shm";
        if (!std::filesystem::is_directory(base, error)) {
            base = std::filesystem::temp_directory_path();
        }
        path = (base / ("seisview-fuzz-" + std::to_string(::getpid()))).string();
        std::filesystem::remove_all(path, error);
        std::filesystem::create_directories(path);
    }
    ~Scratch() {
        std::error_code error;
        std::filesystem::remove_all(path, error);
    }
};

}  // namespace

const std::string& scratchFolder() {
    static const Scratch scratch;
    return scratch.path;
}

std::string writeScratchFile(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = scratchFolder() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) {
        // The harness, not the input, failed: stop rather than report a false finding.
        std::abort();
    }
    return path;
}

}  // namespace seisview::fuzz
