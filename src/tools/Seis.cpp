#include "seisview/tools/Seis.h"

#include <exception>

#include "Commands.h"
#include "seisview/segy/Error.h"

namespace seisview::tools {

int runSeis(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            bool errIsTerminal) {
    CLI::App app{"seis: seismic survey tools of seisview", "seis"};
    app.require_subcommand(1);
    Action action;
    addSynthCommand(app, action);
    addScanCommand(app, action);
    addHeadersCommand(app, action);
    const Console console{errIsTerminal};
    addConvertCommand(app, action, console);
    addWorkAreaCommands(app, action);
    addPrepareCommand(app, action, console);
    addKrigeCommand(app, action, console);
    addExportCommand(app, action, console);
    addWellsCommand(app, action);
#ifdef SEISVIEW_WITH_RENDER_COMMAND
    addRenderCommand(app, action);
#endif

    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        out << app.help();
        return kSuccess;
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {
            out << app.help();
            return kSuccess;
        }
        const auto parsed = app.get_subcommands();
        if (parsed.empty() && !args.empty() && !args.front().empty() && args.front()[0] != '-') {
            err << "seis: unknown subcommand '" << args.front() << "'\n";
        } else {
            err << "seis: " << e.what() << "\n";
        }
        if (parsed.empty()) {
            err << "usage: seis "
                   "<synth|scan|headers|convert|prepare|krige|export|wells|info|list|delete|"
                   "render> ...; see seis --help\n";
        }
        for (const CLI::App* command : parsed) {
            err << "usage: see seis " << command->get_name() << " --help\n";
        }
        return kUsage;
    }
    try {
        return action(out, err);
    } catch (const std::exception& e) {
        err << "seis " << app.get_subcommands().front()->get_name() << ": " << e.what() << "\n";
        return kFailure;
    }
}

}  // namespace seisview::tools
