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

std::vector<std::string> workAreaFolders(const std::string& folder) {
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
    // Writers add, rename and remove entries while this lists: an entry that went meanwhile is
    // skipped, never an error (a range-for would throw on it).
    for (; it != fs::directory_iterator(); it.increment(error)) {
        if (error) {
            throw WorkAreaError(folder, "cannot list: " + error.message());
        }
        const std::string name = it->path().filename().string();
        // Hidden entries are conversions in progress or interrupted, their locks, old work areas
        // being removed: never listed.
        if (!name.empty() && name[0] != '.' && isWorkArea(it->path().string())) {
            candidates.push_back(it->path().string());
        }
    }
    if (error) {
        throw WorkAreaError(folder, "cannot list: " + error.message());
    }
    std::sort(candidates.begin(), candidates.end());
    return candidates;
}

std::vector<WorkAreaEntry> listWorkAreas(const std::string& folder) {
    std::vector<WorkAreaEntry> found;
    for (const std::string& path : workAreaFolders(folder)) {
        try {
            found.push_back({path, readManifest(path)});
        } catch (const std::exception&) {
            // A folder with a broken manifest, or one removed meanwhile, is not listed.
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
