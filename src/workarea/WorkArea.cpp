#include "seisview/workarea/WorkArea.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace fs = std::filesystem;

bool isWorkArea(const std::string& folder) {
    std::error_code error;
    return fs::is_directory(folder, error) &&
           fs::is_regular_file(fs::path(folder) / kManifestName, error);
}

std::vector<WorkAreaEntry> listWorkAreas(const std::string& folder) {
    std::error_code error;
    if (!fs::is_directory(folder, error)) {
        throw WorkAreaError(folder, "no such folder");
    }
    std::vector<std::string> candidates;
    if (isWorkArea(folder)) {
        candidates.push_back(folder);
    }
    fs::directory_iterator it(folder, error);
    if (error) {
        throw WorkAreaError(folder, "cannot list: " + error.message());
    }
    for (const auto& entry : it) {
        const std::string name = entry.path().filename().string();
        // Hidden folders include conversions in progress or interrupted.
        if (!name.empty() && name[0] != '.' && isWorkArea(entry.path().string())) {
            candidates.push_back(entry.path().string());
        }
    }
    std::sort(candidates.begin(), candidates.end());
    std::vector<WorkAreaEntry> found;
    for (const std::string& path : candidates) {
        try {
            found.push_back({path, readManifest(path)});
        } catch (const WorkAreaError&) {
            // A folder with a broken manifest is not listed as a work area.
        }
    }
    return found;
}

void deleteWorkArea(const std::string& folder) {
    if (!fs::exists(folder)) {
        throw WorkAreaError(folder, "no such work area");
    }
    if (!isWorkArea(folder)) {
        throw WorkAreaError(folder, "is not a work area (no workarea.json): not deleted");
    }
    readManifest(folder);  // refuses a folder whose workarea.json is not ours
    std::error_code error;
    fs::remove_all(folder, error);
    if (error) {
        throw WorkAreaError(folder, "cannot delete: " + error.message());
    }
}

SourceStatus checkSource(const Manifest& manifest) {
    SourceStatus status;
    struct stat info {};
    if (::stat(manifest.source.path.c_str(), &info) != 0) {
        status.changed = true;
        status.description = "the source " + manifest.source.path + " is gone";
        return status;
    }
    status.exists = true;
    const std::int64_t mtime =
        static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    const auto size = static_cast<std::uint64_t>(info.st_size);
    if (size != manifest.source.size) {
        status.changed = true;
        status.description = "the source changed size since the conversion (" +
                             std::to_string(manifest.source.size) + " -> " + std::to_string(size) +
                             " bytes)";
    } else if (mtime != manifest.source.modificationTimeNs) {
        status.changed = true;
        status.description = "the source was modified after the conversion";
    }
    return status;
}

std::uint64_t workAreaBytes(const std::string& folder) {
    std::uint64_t bytes = 0;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
        if (entry.is_regular_file(error)) {
            bytes += entry.file_size(error);
        }
    }
    return bytes;
}

}  // namespace seisview::workarea
