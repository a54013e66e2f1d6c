#pragma once
// What a work area holds, checked against what its manifest says, without reading samples: the
// files present and of the right kind and size, the .vti headers' extent, type and offset, the
// trace mask, every path inside the folder. `seis info` reports it; opening refuses a damaged one.

#include <optional>
#include <string>
#include <vector>

#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {

struct WorkAreaProblem {
    std::string file;  // the file or folder at fault, as a path the user can open
    std::string what;  // what is wrong with it, to follow "FILE: "; contents quoted escaped
};

struct WorkAreaHealth {
    std::string folder;
    /// The manifest as read, when it could be.
    std::optional<Manifest> manifest;
    /// Each problem that makes the work area unreadable or its samples untrustworthy.
    std::vector<WorkAreaProblem> problems;
    /// What is wrong but mends itself (a damaged histogram or cache is worked out again).
    std::vector<WorkAreaProblem> notes;

    bool healthy() const { return problems.empty(); }
    /// The problem's file relative to the folder (the folder itself as given).
    std::string shownName(const WorkAreaProblem& problem) const;
    /// "damaged: FILE: WHAT; FILE: WHAT", one line, for an error message.
    std::string summary() const;
};

/// Checks `folder` as a work area. Never throws for what it finds; a folder that is not a work
/// area at all is one problem.
WorkAreaHealth checkWorkArea(const std::string& folder);

/// Throws WorkAreaError naming `folder` and every problem unless `health` is healthy; where the
/// manifest could not be read, the manifest's own error.
void requireHealthy(const std::string& folder, const WorkAreaHealth& health);

}  // namespace seisview::workarea
