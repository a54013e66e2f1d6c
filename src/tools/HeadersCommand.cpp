#include <iomanip>
#include <memory>

#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "seisview/segy/Error.h"
#include "seisview/tools/Seis.h"

namespace seisview::tools {
namespace {

struct HeadersCommand {
    std::string path;
    ScanArguments scan;
    bool text = false;
    bool binary = false;
    std::optional<std::int64_t> trace;
    bool json = false;
};

nlohmann::ordered_json fieldJson(const segy::FieldValue& value) {
    if (value.isFloat()) {
        return value.d;
    }
    return value.isSigned() ? nlohmann::ordered_json(value.i) : nlohmann::ordered_json(value.u);
}

std::string fieldText(const segy::FieldValue& value) {
    if (value.isFloat()) {
        std::ostringstream s;
        s << value.d;
        return s.str();
    }
    return value.isSigned() ? std::to_string(value.i) : std::to_string(value.u);
}

nlohmann::ordered_json textJson(const segy::SegyFile& file) {
    nlohmann::ordered_json extended = nlohmann::ordered_json::array();
    for (const std::string& block : file.extendedTextHeaders()) {
        extended.push_back(segy::textHeaderLines(block));
    }
    return {{"encoding", segy::textEncodingName(file.textEncoding())},
            {"lines", segy::textHeaderLines(file.textHeader())},
            {"extended", extended}};
}

template <typename Read>
void printFields(const std::vector<segy::HeaderField>& fields, int bytePrinted, Read read,
                 std::ostream& out) {
    for (const segy::HeaderField& field : fields) {
        out << std::setw(6) << field.byte + bytePrinted << "  " << std::left << std::setw(30)
            << field.name << std::right << std::setw(22) << fieldText(read(field)) << "  "
            << field.description << "\n";
    }
}

}  // namespace

void addHeadersCommand(CLI::App& app, Action& action) {
    auto options = std::make_shared<HeadersCommand>();
    CLI::App* command =
        app.add_subcommand("headers", "the textual header, binary header fields or a trace header");
    command->add_option("file", options->path, "the SEG-Y file")->required();
    auto* text = command->add_flag("--text", options->text,
                                   "the textual header as 40 lines of 80 characters (default)");
    auto* binary = command->add_flag("--binary", options->binary, "every binary header field");
    auto* trace = command->add_option("--trace", options->trace,
                                      "every field of one trace header (0-based trace index)");
    text->excludes(binary)->excludes(trace);
    binary->excludes(trace);
    command->add_flag("--json", options->json, "print one JSON object");
    options->scan.addTo(*command);
    command->callback([options, &action] {
        action = [options](std::ostream& out, std::ostream&) {
            segy::OpenOptions open = options->scan.openOptions();
            open.headersOnly = !options->trace.has_value();  // a broken layout hides no header
            const segy::SegyFile file(options->path, open);
            if (options->binary) {
                const auto read = [&file](const segy::HeaderField& f) {
                    return file.binaryField(f);
                };
                if (options->json) {
                    nlohmann::ordered_json fields;
                    for (const auto& field : segy::binaryHeaderFields()) {
                        fields[field.name] = fieldJson(read(field));
                    }
                    out << nlohmann::ordered_json{{"endian", segy::endianName(file.endian())},
                                                  {"fields", fields}}
                               .dump()
                        << "\n";
                } else {
                    printFields(segy::binaryHeaderFields(), 0, read, out);
                }
            } else if (options->trace) {
                const std::int64_t t = *options->trace;
                if (t < 0 || t >= file.traceCount()) {
                    throw segy::SegyError(file.path(),
                                          "has no trace " + std::to_string(t) + "; it holds " +
                                              std::to_string(file.traceCount()) + " (0-based)");
                }
                const auto read = [&](const segy::HeaderField& f) { return file.traceField(t, f); };
                if (options->json) {
                    nlohmann::ordered_json fields;
                    for (const auto& field : segy::traceHeaderFields()) {
                        fields[field.name] = fieldJson(read(field));
                    }
                    out << nlohmann::ordered_json{{"trace", t},
                                                  {"byte_offset", file.traceOffset(t)},
                                                  {"fields", fields}}
                               .dump()
                        << "\n";
                } else {
                    out << "trace " << t << " at byte " << file.traceOffset(t) << "\n";
                    printFields(segy::traceHeaderFields(), 0, read, out);
                }
            } else if (options->json) {
                out << textJson(file).dump() << "\n";
            } else {
                for (const std::string& line : segy::textHeaderLines(file.textHeader())) {
                    out << line << "\n";
                }
                for (const std::string& block : file.extendedTextHeaders()) {
                    out << "\n";
                    for (const std::string& line : segy::textHeaderLines(block)) {
                        out << line << "\n";
                    }
                }
            }
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
