#pragma once
// The subcommands of `seis`, each registered on the CLI11 application. Internal to src/tools.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "seisview/segy/Geometry.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::tools {

/// What a subcommand does once the command line is parsed; it returns the exit status.
using Action = std::function<int(std::ostream& out, std::ostream& err)>;

/// Scan options shared by `scan`, `headers` and (later) `convert`.
struct ScanArguments {
    int inlineByte = segy::tracebyte::kInline;
    int crosslineByte = segy::tracebyte::kCrossline;
    int offsetByte = segy::tracebyte::kOffset;
    std::string endian = "auto";
    std::string format = "auto";

    void addTo(CLI::App& command);
    segy::OpenOptions openOptions() const;
    segy::KeyBytes keyBytes() const { return {inlineByte, crosslineByte, offsetByte}; }
};

/// What the subcommands know of where their output goes.
struct Console {
    bool errIsTerminal = false;  // progress bars only on a terminal
};

void addSynthCommand(CLI::App& app, Action& action);
void addConvertCommand(CLI::App& app, Action& action, const Console& console);
void addWorkAreaCommands(CLI::App& app, Action& action);
/// `seis prepare` (PrepareCommand.cpp): a work area's whole derived cache built now.
void addPrepareCommand(CLI::App& app, Action& action, const Console& console);
/// `seis krige` (KrigeCommand.cpp): borehole samples onto a grid, into a kriged work area.
void addKrigeCommand(CLI::App& app, Action& action, const Console& console);
/// `seis export` (ExportCommand.cpp): a sub-volume or a random line out as SEG-Y, .vti or a work
/// area.
void addExportCommand(CLI::App& app, Action& action, const Console& console);
/// `seis wells` (WellsCommand.cpp): import, list, show, export and remove in a well store.
void addWellsCommand(CLI::App& app, Action& action);
void addScanCommand(CLI::App& app, Action& action);
void addHeadersCommand(CLI::App& app, Action& action);
/// `seis render` (RenderCommand.cpp): only where the scene layer and offscreen rendering are built.
void addRenderCommand(CLI::App& app, Action& action);

}  // namespace seisview::tools
