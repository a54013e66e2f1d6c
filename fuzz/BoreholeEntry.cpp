#include <stdexcept>
#include <string>

#include "FuzzEntries.h"
#include "seisview/borehole/Samples.h"
#include "seisview/borehole/Tops.h"
#include "seisview/wells/WellStore.h"

namespace seisview::fuzz {

std::string boreholeEntry(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return {};
    }
    // The importers tell files apart by their header, but a name may matter too: a few
    // extensions, picked by the first byte with the bad-row policy.
    static const char* const kNames[] = {"input.csv", "input.tops", "input.txt", "input"};
    const std::uint8_t options = data[0];
    const std::string path = writeScratchFile(kNames[(options >> 1) & 3], data + 1, size - 1);
    borehole::ReadOptions read;
    read.skipBadRows = (options & 1) != 0;
    volatile double sink = 0.0;
    std::string errors;
    try {
        const borehole::SampleSet set = borehole::readSamples(path, read);
        sink = sink + static_cast<double>(set.samples.size());
    } catch (const std::runtime_error& e) {  // BoreholeError: by design
        errors += std::string(e.what()) + "\n";
    }
    try {
        wells::SourceOptions source;
        source.read = read;
        const wells::ImportData imported = wells::readImportSource(path, source);
        sink = sink + static_cast<double>(imported.wells.size());
    } catch (const std::runtime_error& e) {
        errors += std::string(e.what()) + "\n";
    }
    return errors;
}

}  // namespace seisview::fuzz
