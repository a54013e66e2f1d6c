#include <cctype>
#include <stdexcept>

#include "Commands.h"

namespace seisview::tools {

void ScanArguments::addTo(CLI::App& command) {
    command.add_option("--iline-byte", inlineByte, "trace-header byte of the inline number")
        ->capture_default_str()
        ->check(CLI::Range(1, 237));
    command.add_option("--xline-byte", crosslineByte, "trace-header byte of the crossline number")
        ->capture_default_str()
        ->check(CLI::Range(1, 237));
    command.add_option("--offset-byte", offsetByte, "trace-header byte of the offset")
        ->capture_default_str()
        ->check(CLI::Range(1, 237));
    command.add_option("--endian", endian, "byte order: auto, big or little")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "big", "little"}));
    command
        .add_option("--format", format,
                    "sample format: auto (the binary header's), a code 1-16 or a name (ibm, ieee, "
                    "int16, ...)")
        ->capture_default_str()
        ->check([](const std::string& value) -> std::string {
            if (value == "auto" || segy::sampleFormatFromName(value)) {
                return {};
            }
            const bool numeric =
                !value.empty() && std::isdigit(static_cast<unsigned char>(value[0]));
            if (numeric && segy::sampleFormatFromCode(std::atoi(value.c_str()))) {
                return {};
            }
            return "unknown sample format '" + value + "' (codes 1-12, 15, 16, or a name)";
        });
}

segy::OpenOptions ScanArguments::openOptions() const {
    segy::OpenOptions options;
    if (endian != "auto") {
        options.endian = endian == "big" ? segy::Endian::Big : segy::Endian::Little;
    }
    if (format != "auto") {
        options.format = segy::sampleFormatFromName(format);
        if (!options.format) {
            options.format = segy::sampleFormatFromCode(std::atoi(format.c_str()));
        }
    }
    return options;
}

}  // namespace seisview::tools
