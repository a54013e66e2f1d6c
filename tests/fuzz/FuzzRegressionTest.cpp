// The fuzz targets' saved inputs, run through their entries in the ordinary build: a crash the
// fuzzers once found (tests/fuzz/regressions/TARGET/) stays fixed, and the seeds
// (fuzz/seeds/TARGET/) still go through. Under the sanitizer build this catches memory errors
// too; an exception the parser should have turned into its own error fails here, and so does a
// fixed input that no longer meets the error its fix gives (X.expect beside input X).

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "FuzzEntries.h"

namespace seisview::fuzz {

// gtest's name for a parameter: the target's (found by argument-dependent lookup).
void PrintTo(const Entry& entry, std::ostream* out) {
    *out << entry.name;
}

namespace {

std::vector<std::filesystem::path> filesIn(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
        if (entry.is_regular_file()) {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::vector<std::uint8_t> contents(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs each file through the entry; returns how many there were. Beside an input X, X.expect
// holds lines that the errors the entry caught must contain: the error its fix gives.
std::size_t runAll(const Entry& entry, const std::filesystem::path& folder) {
    std::size_t inputs = 0;
    for (const auto& file : filesIn(folder)) {
        if (file.extension() == ".expect") {
            continue;
        }
        ++inputs;
        SCOPED_TRACE(file.string());
        const std::vector<std::uint8_t> data = contents(file);
        try {
            const std::string errors = entry.run(data.data(), data.size());
            std::ifstream expect(file.string() + ".expect");
            for (std::string line; std::getline(expect, line);) {
                if (!line.empty()) {
                    EXPECT_NE(errors.find(line), std::string::npos)
                        << file.string() << ": no error says \"" << line << "\"; the errors:\n"
                        << errors;
                }
            }
        } catch (const std::exception& e) {
            ADD_FAILURE() << file.string() << ": escaped the parser: " << e.what();
        } catch (...) {
            ADD_FAILURE() << file.string() << ": escaped the parser: not a std::exception";
        }
    }
    return inputs;
}

class FuzzEntryTest : public ::testing::TestWithParam<Entry> {};

TEST_P(FuzzEntryTest, RegressionsAreFixed) {
    runAll(GetParam(), std::filesystem::path(SEISVIEW_FUZZ_REGRESSIONS) / GetParam().name);
}

TEST_P(FuzzEntryTest, SeedsGoThrough) {
    EXPECT_GT(runAll(GetParam(), std::filesystem::path(SEISVIEW_FUZZ_SEEDS) / GetParam().name), 0u)
        << "no seeds for " << GetParam().name;
}

TEST_P(FuzzEntryTest, EmptyAndTinyInputs) {
    const std::uint8_t bytes[] = {0, 0xff, '{', '"', '\n', ','};
    for (std::size_t size = 0; size <= sizeof bytes; ++size) {
        GetParam().run(bytes, size);
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzEntryTest, ::testing::ValuesIn(entries()),
                         [](const ::testing::TestParamInfo<Entry>& param) {
                             return std::string(param.param.name);
                         });

}  // namespace
}  // namespace seisview::fuzz
