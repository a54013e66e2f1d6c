#include "seisview/segy/SegyFile.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cfloat>
#include <cmath>
#include <cstring>

#include "SegyioReference.h"
#include "TestSupport.h"
#include "TestSurveys.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/Geometry.h"

namespace seisview::segy {
namespace {

using test::gridKeys;
using test::readFile;
using test::TempDir;
using test::writeFile;
using test::writeSurvey;

void expectTracesMatch(const SegyFile& file, const std::vector<test::TraceKey>& keys,
                       float tolerance) {
    ASSERT_EQ(file.traceCount(), static_cast<std::int64_t>(keys.size()));
    std::vector<float> trace(static_cast<std::size_t>(file.samplesPerTrace()));
    for (std::size_t t = 0; t < keys.size(); ++t) {
        file.readTrace(static_cast<std::int64_t>(t), trace.data());
        for (std::int64_t s = 0; s < file.samplesPerTrace(); s += 7) {
            ASSERT_NEAR(trace[s], test::expectedSample(keys[t], s), tolerance)
                << "trace " << t << " sample " << s;
        }
    }
}

// Expects opening `path` to fail with a message that names the file and, when given, a byte.
void expectOpenError(const std::filesystem::path& path, const std::string& words,
                     std::optional<std::uint64_t> byte = {}) {
    try {
        const SegyFile file(path.string());
        ADD_FAILURE() << "opened " << path;
    } catch (const SegyError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path.string()), std::string::npos) << message;
        EXPECT_NE(message.find(words), std::string::npos) << message;
        if (byte) {
            EXPECT_EQ(e.byteOffset(), byte) << message;
        }
    }
}

TEST(SegyFile, ReadsWhatTheWriterWroteInBothByteOrders) {
    TempDir dir;
    const auto keys = gridKeys(10, 1, 3, 20, 2, 4);
    for (Endian endian : {Endian::Big, Endian::Little}) {
        for (bool marker : {true, false}) {
            SCOPED_TRACE(std::string(endianName(endian)) + (marker ? " with marker" : ""));
            WriterOptions options;
            options.samples = 30;
            options.endian = endian;
            options.byteOrderMarkerForLittleEndian = marker;
            const auto path = dir / "survey.sgy";
            writeSurvey(path, keys, options);
            const SegyFile file(path.string());
            EXPECT_EQ(file.endian(), endian);
            const EndianSource expectedSource =
                endian == Endian::Big ? EndianSource::Default
                                      : (marker ? EndianSource::Marker : EndianSource::Detected);
            EXPECT_EQ(file.endianSource(), expectedSource);
            EXPECT_EQ(file.samplesPerTrace(), 30);
            EXPECT_DOUBLE_EQ(file.sampling().intervalUs, 4000.0);
            expectTracesMatch(file, keys, 1e-4f);
        }
    }
}

TEST(SegyFile, ByteOrderOverrideIsObeyed) {
    TempDir dir;
    const auto path = dir / "little.sgy";
    WriterOptions options;
    options.samples = 8;
    options.endian = Endian::Little;
    options.byteOrderMarkerForLittleEndian = false;
    writeSurvey(path, gridKeys(1, 1, 2, 1, 1, 2), options);
    OpenOptions little;
    little.endian = Endian::Little;
    EXPECT_EQ(SegyFile(path.string(), little).endianSource(), EndianSource::Override);
    OpenOptions big;
    big.endian = Endian::Big;
    EXPECT_THROW(SegyFile(path.string(), big), SegyError);  // format code 256: unknown
}

TEST(SegyFile, OneSamplePerTraceAnd60000SamplesPerTrace) {
    TempDir dir;
    for (std::int64_t samples : {1, 60000}) {
        SCOPED_TRACE(samples);
        const auto keys = gridKeys(1, 1, 2, 1, 1, 3);
        writeSurvey(dir / "s.sgy", keys, samples);
        const SegyFile file((dir / "s.sgy").string());
        EXPECT_EQ(file.samplesPerTrace(), samples);
        EXPECT_EQ(file.revisionMajor(), 1);
        expectTracesMatch(file, keys, 1e-3f);
    }
}

TEST(SegyFile, Rev2ExtendedSampleCountIsHonoured) {
    TempDir dir;
    const auto keys = gridKeys(1, 1, 1, 1, 1, 2);
    writeSurvey(dir / "long.sgy", keys, 70000);  // more than 3221's 16 bits: rev 2, byte 3269
    const SegyFile file((dir / "long.sgy").string());
    EXPECT_EQ(file.revisionMajor(), 2);
    EXPECT_EQ(file.samplesPerTrace(), 70000);
    expectTracesMatch(file, keys, 1e-2f);
}

TEST(SegyFile, Rev2FirstTraceOffsetIsHonoured) {
    TempDir dir;
    const auto keys = gridKeys(1, 1, 2, 1, 1, 2);
    WriterOptions options;
    options.samples = 5;
    writeSurvey(dir / "plain.sgy", keys, options);
    // Insert 512 bytes between the headers and the first trace, and say so in byte 3521.
    std::vector<std::uint8_t> bytes = readFile(dir / "plain.sgy");
    bytes.insert(bytes.begin() + 3600, 512, 0xAB);
    bytes[3500] = 2;  // revision 2.0
    storeU64(bytes.data() + 3520, 3600 + 512, Endian::Big);
    writeFile(dir / "padded.sgy", bytes);
    const SegyFile file((dir / "padded.sgy").string());
    EXPECT_EQ(file.firstTraceOffset(), 4112u);
    expectTracesMatch(file, keys, 1e-5f);
}

TEST(SegyFile, ExtendedTextualHeadersAreReadAndSkipped) {
    TempDir dir;
    WriterOptions options;
    options.samples = 3;
    options.textEncoding = TextEncoding::Ascii;
    options.textHeader = "C 1 MAIN HEADER";
    options.extendedTextHeaders = {"((SEG: Location Data ver 1.0))", "((SEG: EndText))"};
    const auto keys = gridKeys(1, 1, 2, 1, 1, 2);
    writeSurvey(dir / "ext.sgy", keys, options);
    const SegyFile file((dir / "ext.sgy").string());
    EXPECT_EQ(file.declaredExtendedTextHeaders(), 2);
    ASSERT_EQ(file.extendedTextHeaders().size(), 2u);
    EXPECT_EQ(file.extendedTextHeaders()[0].substr(0, 19), "((SEG: Location Dat");
    EXPECT_EQ(file.firstTraceOffset(), 3600u + 6400u);
    EXPECT_EQ(file.textHeader().substr(0, 15), "C 1 MAIN HEADER");
    expectTracesMatch(file, keys, 1e-5f);

    // Declared -1: read up to the end stanza.
    std::vector<std::uint8_t> bytes = readFile(dir / "ext.sgy");
    storeU16(bytes.data() + 3504, static_cast<std::uint16_t>(-1), Endian::Big);
    writeFile(dir / "variable.sgy", bytes);
    const SegyFile variable((dir / "variable.sgy").string());
    EXPECT_EQ(variable.declaredExtendedTextHeaders(), -1);
    EXPECT_EQ(variable.extendedTextHeaders().size(), 2u);
    expectTracesMatch(variable, keys, 1e-5f);
}

TEST(SegyFile, SampleIntervalFallbacks) {
    struct Case {
        int binary;
        int trace;
        double expected;
        IntervalSource source;
    };
    TempDir dir;
    for (const Case& c : {Case{2000, 4000, 2000, IntervalSource::BinaryHeader},
                          Case{0, 4000, 4000, IntervalSource::TraceHeader},
                          Case{-2, 3000, 3000, IntervalSource::TraceHeader},
                          Case{2000, -25000, 2000, IntervalSource::BinaryHeader},
                          Case{-2000, -25000, 4000, IntervalSource::Default}}) {
        SCOPED_TRACE(std::to_string(c.binary) + " / " + std::to_string(c.trace));
        WriterOptions options;
        options.samples = 2;
        options.intervalUs = c.trace;
        options.binaryFields = {{3217, 2, c.binary}};
        writeSurvey(dir / "dt.sgy", gridKeys(1, 1, 1, 1, 1, 1), options);
        const SegyFile file((dir / "dt.sgy").string());
        EXPECT_DOUBLE_EQ(file.sampling().intervalUs, c.expected);
        EXPECT_EQ(file.sampling().intervalSource, c.source);
        if (c.source == IntervalSource::Default) {
            EXPECT_FALSE(file.warnings().empty());
        }
    }
    for (const char* name : {"interval-neg-bin-neg-trace.sgy", "interval-neg-bin-pos-trace.sgy",
                             "interval-pos-bin-neg-trace.sgy"}) {
        const auto path = test::sharedData() / "segy/segyio" / name;
        SEISVIEW_REQUIRE_SHARED(path);
        const SegyFile file(path.string());
        EXPECT_GT(file.sampling().intervalUs, 0.0) << name;
    }
}

TEST(SegyFile, SampleCountFallsBackToTheTraceHeader) {
    TempDir dir;
    WriterOptions options;
    options.samples = 12;
    options.binaryFields = {{3221, 2, 0}};
    const auto keys = gridKeys(1, 1, 2, 1, 1, 2);
    writeSurvey(dir / "ns.sgy", keys, options);
    const SegyFile file((dir / "ns.sgy").string());
    EXPECT_EQ(file.samplesPerTrace(), 12);
    EXPECT_FALSE(file.warnings().empty());
    expectTracesMatch(file, keys, 1e-5f);
}

TEST(SegyFile, DelayWithTimeScalar) {
    TempDir dir;
    segy::WriterOptions options;
    options.samples = 2;
    SegyWriter writer((dir / "delay.sgy").string(), options);
    TraceHeaderBytes header = writer.makeTraceHeader();
    header.set(109, 2, 2500);
    header.set(215, 2, -100);
    const float samples[2] = {0, 0};
    writer.writeTrace(header, samples);
    writer.finish();
    EXPECT_DOUBLE_EQ(SegyFile((dir / "delay.sgy").string()).sampling().firstMs, 25.0);
}

TEST(SegyFile, IbmOverflowIsCountedWhenReading) {
    TempDir dir;
    WriterOptions options;
    options.samples = 4;
    SegyWriter writer((dir / "ibm.sgy").string(), options);
    std::uint8_t raw[16];
    storeU32(raw, 0x7FFFFFFFu, Endian::Big);      // beyond float
    storeU32(raw + 4, 0x80000000u, Endian::Big);  // negative zero
    storeU32(raw + 8, 0x00100000u, Endian::Big);  // below float
    storeU32(raw + 12, 0xC276A000u, Endian::Big);
    writer.writeRawTrace(writer.makeTraceHeader(), raw);
    writer.finish();
    const SegyFile file((dir / "ibm.sgy").string());
    float trace[4];
    const DecodeStats stats = file.readTrace(0, trace);
    EXPECT_EQ(trace[0], FLT_MAX);
    EXPECT_TRUE(std::signbit(trace[1]) && trace[1] == 0.0f);
    EXPECT_EQ(trace[2], 0.0f);
    EXPECT_EQ(trace[3], -118.625f);
    EXPECT_EQ(stats.overflowed, 1u);
    EXPECT_EQ(stats.underflowed, 1u);
}

TEST(SegyFile, VariableTextHeaderCountWithoutEndStanzaStopsAtTheTraces) {
    TempDir dir;
    writeSurvey(dir / "s.sgy", gridKeys(1, 1, 4, 1, 1, 4), 800);  // traces of 3440 bytes
    std::vector<std::uint8_t> bytes = readFile(dir / "s.sgy");
    storeU16(bytes.data() + 3504, static_cast<std::uint16_t>(-1), Endian::Big);
    writeFile(dir / "nostanza.sgy", bytes);
    expectOpenError(dir / "nostanza.sgy", "is not text", 3600);
}

TEST(SegyFile, HeadersOnlyOpensAFileWhoseLayoutIsBroken) {
    TempDir dir;
    writeSurvey(dir / "s.sgy", gridKeys(1, 1, 2, 1, 1, 2), 10);
    std::vector<std::uint8_t> bytes = readFile(dir / "s.sgy");
    storeU16(bytes.data() + 3224, 0, Endian::Big);  // no format
    writeFile(dir / "noformat.sgy", bytes);
    EXPECT_THROW(SegyFile((dir / "noformat.sgy").string()), SegyError);
    OpenOptions headers;
    headers.headersOnly = true;
    const SegyFile file((dir / "noformat.sgy").string(), headers);
    EXPECT_EQ(file.declaredFormatCode(), 0);
    EXPECT_EQ(file.traceCount(), 0);
    EXPECT_EQ(file.binaryField({"samples", 3221, FieldType::UInt16, ""}).u, 10u);
}

TEST(SegyFile, WriterRefusesFieldsOutsideTheBinaryHeaderAndLeavesNothing) {
    TempDir dir;
    WriterOptions options;
    options.samples = 4;
    options.binaryFields = {{3599, 4, 1}};
    EXPECT_THROW(SegyWriter((dir / "w.sgy").string(), options), std::out_of_range);
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SegyFile, BrokenFilesGiveClearErrorsBeforeAllocating) {
    TempDir dir;
    const auto keys = gridKeys(1, 1, 3, 1, 1, 3);
    WriterOptions options;
    options.samples = 10;
    writeSurvey(dir / "good.sgy", keys, options);
    const std::vector<std::uint8_t> good = readFile(dir / "good.sgy");
    const std::uint64_t stride = 240 + 40;

    std::vector<std::uint8_t> truncated(good.begin(), good.end() - 17);
    writeFile(dir / "truncated.sgy", truncated);
    expectOpenError(dir / "truncated.sgy", "cut short", 3600 + 8 * stride);

    std::vector<std::uint8_t> absurd = good;
    storeU16(absurd.data() + 3220, 65000, Endian::Big);
    writeFile(dir / "absurd.sgy", absurd);
    expectOpenError(dir / "absurd.sgy", "65000 samples", 3600);

    std::vector<std::uint8_t> unknown = good;
    storeU16(unknown.data() + 3224, 99, Endian::Big);
    writeFile(dir / "format99.sgy", unknown);
    expectOpenError(dir / "format99.sgy", "unknown sample format code 99", 3224);

    std::vector<std::uint8_t> tooManyText = good;
    storeU16(tooManyText.data() + 3504, 30000, Endian::Big);
    writeFile(dir / "text.sgy", tooManyText);
    expectOpenError(dir / "text.sgy", "extended textual header");

    writeFile(dir / "empty.sgy", {});
    expectOpenError(dir / "empty.sgy", "empty");
    writeFile(dir / "short.sgy", std::vector<std::uint8_t>(100, 0x40));
    expectOpenError(dir / "short.sgy", "shorter than the 3600 bytes", 100);
    std::vector<std::uint8_t> prose;
    for (int i = 0; i < 400; ++i) {
        for (char c : std::string("Not a seismic file at all. ")) {
            prose.push_back(static_cast<std::uint8_t>(c));
        }
    }
    writeFile(dir / "prose.txt", prose);
    expectOpenError(dir / "prose.txt", "unknown sample format code");
    std::filesystem::create_directory(dir / "folder.sgy");
    expectOpenError(dir / "folder.sgy", "is a directory");
    expectOpenError(dir / "missing.sgy", "cannot open");

    // The source is left as it was.
    EXPECT_EQ(readFile(dir / "good.sgy"), good);
}

TEST(SegyFile, FormatFourIsRefusedWithAHintAndReadWithAnOverride) {
    const auto path = test::sharedData() / "segy/segyio/multiformats/Format4msb.sgy";
    SEISVIEW_REQUIRE_SHARED(path);
    try {
        const SegyFile file(path.string());
        ADD_FAILURE() << "format 4 was decoded";
    } catch (const SegyError& e) {
        EXPECT_NE(std::string(e.what()).find("--format 5"), std::string::npos) << e.what();
    }
}

TEST(SegyFile, TraceAccessIsChecked) {
    TempDir dir;
    writeSurvey(dir / "s.sgy", gridKeys(1, 1, 1, 1, 1, 2), 3);
    const SegyFile file((dir / "s.sgy").string());
    float trace[3];
    EXPECT_THROW(file.readTrace(2, trace), SegyError);
    EXPECT_THROW(file.readTrace(-1, trace), SegyError);
    EXPECT_THROW(file.traceField(0, 239, 4), SegyError);
    EXPECT_EQ(file.traceField(1, 193, 4), 2);
}

// The 28 encodings of the F3 crop hold the same cube. Signed and float formats decode to the
// same values; the unsigned and 8-bit files hold the int16 values modulo 2^bits, so they decode
// to those. segyio 1.8 cannot check them: it decodes several of them as IBM floats.
TEST(Multiformats, EveryEncodingDecodesToTheF3Cube) {
    const auto folder = test::sharedData() / "segy/segyio/multiformats";
    const auto f3 = test::sharedData() / "segy/segyio/f3.sgy";
    SEISVIEW_REQUIRE_SHARED(f3);
    const std::vector<float> expected = test::decodeAll(SegyFile(f3.string()));
    int checked = 0;
    for (int code : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 16}) {
        for (const char* order : {"lsb", "msb"}) {
            const auto path = folder / ("Format" + std::to_string(code) + order + ".sgy");
            SEISVIEW_REQUIRE_SHARED(path);
            SCOPED_TRACE(path.filename().string());
            OpenOptions options;
            if (code == 4) {
                options.format = SampleFormat::Ieee32;  // what these two files really hold
            }
            const SegyFile file(path.string(), options);
            EXPECT_EQ(file.endian(), order == std::string("lsb") ? Endian::Little : Endian::Big);
            EXPECT_EQ(file.declaredFormatCode(), code);
            const std::vector<float> decoded = test::decodeAll(file);
            ASSERT_EQ(decoded.size(), expected.size());
            const SampleFormat format = file.format();
            const int bits = 8 * bytesPerSample(format);
            const bool isUnsigned = code >= 10;
            const bool wraps = isUnsigned || bits == 8;
            for (std::size_t i = 0; i < decoded.size(); ++i) {
                double want = expected[i];
                if (wraps) {
                    const double modulus = std::ldexp(1.0, bits);
                    want = std::fmod(want, modulus);
                    if (want < 0) {
                        want += modulus;
                    }
                    if (!isUnsigned && want >= modulus / 2) {
                        want -= modulus;
                    }
                }
                ASSERT_EQ(decoded[i], static_cast<float>(want)) << "sample " << i;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 28);
}

}  // namespace
}  // namespace seisview::segy
