#include <memory>

#include "Commands.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/tools/Seis.h"

namespace seisview::tools {
namespace {

struct SynthCommand {
    std::string path;
    segy::SyntheticSpec spec;
    std::string format = "ibm";
    std::string endian = "big";
};

}  // namespace

void addSynthCommand(CLI::App& app, Action& action) {
    auto options = std::make_shared<SynthCommand>();
    segy::SyntheticSpec& spec = options->spec;
    CLI::App* command = app.add_subcommand(
        "synth",
        "write a deterministic synthetic survey (thin beds, Ricker wavelet, faults, channel)");
    command->add_option("out", options->path, "the SEG-Y file to write")->required();
    command->add_option("--inlines", spec.inlines, "number of inlines")
        ->capture_default_str()
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
    command->add_option("--crosslines", spec.crosslines, "number of crosslines")
        ->capture_default_str()
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
    command->add_option("--samples", spec.samples, "samples per trace")
        ->capture_default_str()
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
    command->add_option("--format", options->format, "sample format name or code")
        ->capture_default_str()
        ->check([](const std::string& value) -> std::string {
            const auto format = segy::sampleFormatFromName(value);
            const auto coded = segy::sampleFormatFromCode(std::atoi(value.c_str()));
            const auto chosen = format ? format : coded;
            if (!chosen || !segy::isDecodable(*chosen)) {
                return "cannot write sample format '" + value + "'";
            }
            return {};
        });
    command->add_option("--endian", options->endian, "byte order")
        ->capture_default_str()
        ->check(CLI::IsMember({"big", "little"}));
    command->add_option("--seed", spec.seed, "random seed")->capture_default_str();
    command->add_option("--first-inline", spec.firstInline, "first inline number")
        ->capture_default_str();
    command->add_option("--first-crossline", spec.firstCrossline, "first crossline number")
        ->capture_default_str();
    const CLI::Validator nonZero(
        [](const std::string& value) {
            return std::atoll(value.c_str()) == 0 ? "a line step must not be 0" : std::string();
        },
        "NONZERO");
    command->add_option("--inline-step", spec.inlineStep, "inline number step (may be negative)")
        ->capture_default_str()
        ->check(nonZero);
    command->add_option("--crossline-step", spec.crosslineStep, "crossline number step")
        ->capture_default_str()
        ->check(nonZero);
    command->add_option("--interval-us", spec.intervalUs, "sample interval in microseconds")
        ->capture_default_str()
        ->check(CLI::Range(1, 32767));
    command->callback([options, &action] {
        action = [options](std::ostream& out, std::ostream&) {
            segy::SyntheticSpec s = options->spec;
            const auto named = segy::sampleFormatFromName(options->format);
            s.format =
                named ? *named : *segy::sampleFormatFromCode(std::atoi(options->format.c_str()));
            s.endian = options->endian == "little" ? segy::Endian::Little : segy::Endian::Big;
            segy::writeSyntheticSurvey(options->path, s);
            out << options->path << ": " << s.inlines << " inlines x " << s.crosslines
                << " crosslines x " << s.samples << " samples, format "
                << static_cast<int>(s.format) << " (" << segy::sampleFormatName(s.format) << "), "
                << segy::endianName(s.endian) << "-endian, seed " << s.seed << "\n";
            return kSuccess;
        };
    });
}

}  // namespace seisview::tools
