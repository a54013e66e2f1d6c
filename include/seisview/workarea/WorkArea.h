#pragma once
// Work areas on disk: recognising, listing and deleting them, and noticing a changed source.

#include <string>
#include <vector>

#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {

/// A folder holding a workarea.json.
bool isWorkArea(const std::string& folder);

struct WorkAreaEntry {
    std::string path;
    Manifest manifest;
};

/// The folders directly under `folder` (and `folder` itself) that hold a workarea.json, whether
/// it reads or not, sorted; hidden ones (writers' temporary folders) left out. Throws
/// WorkAreaError when `folder` is not a readable folder.
std::vector<std::string> workAreaFolders(const std::string& folder);

/// The work areas directly under `folder` (and `folder` itself if it is one), sorted by path.
/// Folders whose manifest is unreadable are skipped. Throws WorkAreaError when `folder` is not a
/// readable folder.
std::vector<WorkAreaEntry> listWorkAreas(const std::string& folder);

/// Removes a work area. Refuses (WorkAreaError) a folder that is not one.
void deleteWorkArea(const std::string& folder);

struct SourceStatus {
    bool exists = false;
    bool changed = false;
    std::string description;  // what changed, for the user; empty when unchanged
};

/// Compares the source file now with the size and modification time the manifest recorded.
SourceStatus checkSource(const Manifest& manifest);

/// Bytes the work area's files take on disk.
std::uint64_t workAreaBytes(const std::string& folder);

}  // namespace seisview::workarea
