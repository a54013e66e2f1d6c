#include "seisview/segy/SampleFormat.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace seisview::segy {
namespace {

std::uint32_t bitsOf(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    return b;
}

TEST(Ibm, KnownValues) {
    EXPECT_EQ(ibmToFloat(0x41100000u), 1.0f);
    EXPECT_EQ(ibmToFloat(0x42640000u), 100.0f);
    EXPECT_EQ(ibmToFloat(0xC276A000u), -118.625f);  // the textbook example
    EXPECT_EQ(ibmToFloat(0x40800000u), 0.5f);
    EXPECT_EQ(ibmToFloat(0x40100000u), 1.0f / 16.0f);
    EXPECT_EQ(ibmToFloat(0x3F100000u), 1.0f / 256.0f);
}

TEST(Ibm, LargestValueSaturatesAndIsCounted) {
    DecodeStats stats;
    EXPECT_EQ(ibmToFloat(0x7FFFFFFFu, &stats), FLT_MAX);
    EXPECT_EQ(ibmToFloat(0xFFFFFFFFu, &stats), -FLT_MAX);
    EXPECT_EQ(stats.overflowed, 2u);
    // 16^32 * (1 - 2^-24) = 2^128 - 2^104 is exactly FLT_MAX: the largest IBM value float holds.
    EXPECT_EQ(ibmToFloat(0x60FFFFFFu), FLT_MAX);
    DecodeStats none;
    ibmToFloat(0x60FFFFFFu, &none);
    EXPECT_EQ(none.overflowed, 0u);
    // One hex digit more overflows.
    EXPECT_EQ(ibmToFloat(0x61100000u), FLT_MAX);
}

TEST(Ibm, SmallestValueUnderflowsToSignedZeroAndIsCounted) {
    DecodeStats stats;
    const float tiny = ibmToFloat(0x00100000u, &stats);  // 16^-65, about 5.4e-79
    EXPECT_EQ(tiny, 0.0f);
    EXPECT_FALSE(std::signbit(tiny));
    const float negativeTiny = ibmToFloat(0x80100000u, &stats);
    EXPECT_TRUE(std::signbit(negativeTiny));
    EXPECT_EQ(stats.underflowed, 2u);
}

TEST(Ibm, NegativeZeroKeepsItsSign) {
    EXPECT_EQ(bitsOf(ibmToFloat(0x80000000u)), 0x80000000u);
    EXPECT_EQ(bitsOf(ibmToFloat(0x00000000u)), 0u);
    // An unnormalised zero fraction with any exponent is zero too.
    EXPECT_EQ(ibmToFloat(0x45000000u), 0.0f);
}

TEST(Ibm, SubnormalResultsAreRoundedToNearest) {
    // 16^-32 * 1/4 = 2^-130: a float subnormal, exact.
    EXPECT_EQ(ibmToFloat(0x20400000u), std::ldexp(1.0f, -130));
    // A full 24-bit fraction near float's smallest subnormal rounds like double->float does.
    for (std::uint32_t word : {0x1BFFFFFFu, 0x1C800001u, 0x1D123457u, 0x9E7FFFFFu}) {
        const double exact = std::ldexp(static_cast<double>(word & 0xFFFFFFu),
                                        4 * (static_cast<int>((word >> 24) & 0x7F) - 64) - 24);
        const float expected = static_cast<float>((word & 0x80000000u) ? -exact : exact);
        EXPECT_EQ(bitsOf(ibmToFloat(word)), bitsOf(expected)) << std::hex << word;
    }
}

TEST(Ibm, UnnormalisedFractionsDecode) {
    // Fraction 0x000001 with exponent 70: 16^6 * 2^-24 = 1.
    EXPECT_EQ(ibmToFloat(0x46000001u), 1.0f);
}

TEST(Ibm, BlockDecoderMatchesScalarDecoderBitForBit) {
    // The vectorised path and its exact fallback against the scalar reference, on random words
    // (every exponent, so blocks with overflow and underflow are included) in both byte orders.
    std::mt19937 random(7);
    std::vector<std::uint32_t> words(100000);
    for (auto& w : words) {
        w = random();
    }
    // One block with only in-range exponents, to exercise the pure fast path.
    for (std::size_t i = 0; i < 512; ++i) {
        words[i] = (words[i] & 0x80FFFFFFu) | ((0x38u + (i % 16)) << 24);
    }
    for (Endian endian : {Endian::Big, Endian::Little}) {
        std::vector<std::uint8_t> bytes(words.size() * 4);
        for (std::size_t i = 0; i < words.size(); ++i) {
            storeU32(bytes.data() + i * 4, words[i], endian);
        }
        std::vector<float> decoded(words.size());
        const DecodeStats stats =
            decodeSamples(bytes.data(), words.size(), SampleFormat::Ibm32, endian, decoded.data());
        DecodeStats expectedStats;
        for (std::size_t i = 0; i < words.size(); ++i) {
            ASSERT_EQ(bitsOf(decoded[i]), bitsOf(ibmToFloat(words[i], &expectedStats)))
                << "word " << std::hex << words[i];
        }
        EXPECT_EQ(stats.overflowed, expectedStats.overflowed);
        EXPECT_EQ(stats.underflowed, expectedStats.underflowed);
        EXPECT_GT(stats.overflowed, 0u);
    }
}

TEST(Ibm, FloatRoundTripKeepsTwentyOneBits) {
    std::mt19937 random(11);
    std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-120, 120);
    for (int i = 0; i < 20000; ++i) {
        const float x = std::ldexp(mantissa(random), exponent(random));
        const float back = ibmToFloat(floatToIbm(x));
        EXPECT_LE(std::fabs(back - x), std::fabs(x) * std::ldexp(1.0f, -21)) << x;
    }
    EXPECT_EQ(ibmToFloat(floatToIbm(FLT_MAX)), FLT_MAX);
    EXPECT_EQ(ibmToFloat(floatToIbm(1.0f)), 1.0f);
    EXPECT_EQ(floatToIbm(-118.625f), 0xC276A000u);
    EXPECT_EQ(ibmToFloat(floatToIbm(std::ldexp(1.0f, -149))), std::ldexp(1.0f, -149));
}

TEST(SampleFormats, EveryFormatRoundTripsItsRange) {
    for (int code = 1; code <= 16; ++code) {
        const auto format = sampleFormatFromCode(code);
        if (!format || !isDecodable(*format)) {
            continue;
        }
        SCOPED_TRACE(sampleFormatName(*format));
        const bool isUnsigned = code >= 10;
        const bool isEightBit = bytesPerSample(*format) == 1;
        std::vector<float> values = {0.0f, 1.0f, 2.0f, 7.0f, 100.0f, 127.0f};
        if (!isUnsigned) {
            values.insert(values.end(), {-1.0f, -2.0f, -128.0f, -100.0f});
        }
        if (!isEightBit) {
            values.insert(values.end(), {255.0f, 1000.0f, 32767.0f});
        }
        for (Endian endian : {Endian::Big, Endian::Little}) {
            std::vector<std::uint8_t> bytes(values.size() * bytesPerSample(*format));
            encodeSamples(values.data(), values.size(), *format, endian, bytes.data());
            std::vector<float> decoded(values.size());
            decodeSamples(bytes.data(), values.size(), *format, endian, decoded.data());
            for (std::size_t i = 0; i < values.size(); ++i) {
                EXPECT_EQ(decoded[i], values[i]) << endianName(endian);
            }
        }
    }
}

TEST(SampleFormats, IntegersSaturateWhenEncoded) {
    const float values[] = {1e10f, -1e10f, 3.4f, -3.6f};
    std::uint8_t bytes[4 * 2];
    encodeSamples(values, 4, SampleFormat::Int16, Endian::Big, bytes);
    float decoded[4];
    decodeSamples(bytes, 4, SampleFormat::Int16, Endian::Big, decoded);
    EXPECT_EQ(decoded[0], 32767.0f);
    EXPECT_EQ(decoded[1], -32768.0f);
    EXPECT_EQ(decoded[2], 3.0f);
    EXPECT_EQ(decoded[3], -4.0f);
}

TEST(SampleFormats, TwentyFourBitIntegersExtendTheirSign) {
    const std::uint8_t bytes[] = {0x80, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0xFF};
    float decoded[3];
    decodeSamples(bytes, 3, SampleFormat::Int24, Endian::Big, decoded);
    EXPECT_EQ(decoded[0], -8388608.0f);
    EXPECT_EQ(decoded[1], -1.0f);
    EXPECT_EQ(decoded[2], 8388607.0f);
    decodeSamples(bytes, 3, SampleFormat::UInt24, Endian::Big, decoded);
    EXPECT_EQ(decoded[0], 8388608.0f);
    EXPECT_EQ(decoded[1], 16777215.0f);
    decodeSamples(bytes, 1, SampleFormat::Int24, Endian::Little, decoded);
    EXPECT_EQ(decoded[0], 128.0f);  // 00 00 80 read little-endian
}

TEST(SampleFormats, DoublesBeyondFloatSaturateAndSpecialValuesPass) {
    const double values[] = {1e300,
                             -1e300,
                             1e-300,
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(),
                             2.5};
    std::uint8_t bytes[6 * 8];
    for (int i = 0; i < 6; ++i) {
        std::uint64_t bits;
        std::memcpy(&bits, &values[i], 8);
        storeU64(bytes + i * 8, bits, Endian::Big);
    }
    float decoded[6];
    const DecodeStats stats = decodeSamples(bytes, 6, SampleFormat::Ieee64, Endian::Big, decoded);
    EXPECT_EQ(decoded[0], FLT_MAX);
    EXPECT_EQ(decoded[1], -FLT_MAX);
    EXPECT_EQ(decoded[2], 0.0f);
    EXPECT_TRUE(std::isinf(decoded[3]));
    EXPECT_TRUE(std::isnan(decoded[4]));
    EXPECT_EQ(decoded[5], 2.5f);
    EXPECT_EQ(stats.overflowed, 2u);
    EXPECT_EQ(stats.underflowed, 1u);
}

TEST(SampleFormats, IeeeSpecialValuesAreKept) {
    const float values[] = {std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(), -0.0f};
    std::uint8_t bytes[16];
    encodeSamples(values, 4, SampleFormat::Ieee32, Endian::Big, bytes);
    float decoded[4];
    decodeSamples(bytes, 4, SampleFormat::Ieee32, Endian::Big, decoded);
    EXPECT_EQ(decoded[0], values[0]);
    EXPECT_EQ(decoded[1], values[1]);
    EXPECT_TRUE(std::isnan(decoded[2]));
    EXPECT_TRUE(std::signbit(decoded[3]));
}

TEST(SampleFormats, CodesAndNames) {
    for (int code : {0, 13, 14, 17, -1, 256}) {
        EXPECT_FALSE(sampleFormatFromCode(code).has_value()) << code;
    }
    EXPECT_EQ(sampleFormatFromName("ibm"), SampleFormat::Ibm32);
    EXPECT_EQ(sampleFormatFromName("ieee"), SampleFormat::Ieee32);
    EXPECT_EQ(sampleFormatFromName("int8"), SampleFormat::Int8);
    EXPECT_FALSE(sampleFormatFromName("float16").has_value());
    EXPECT_EQ(bytesPerSample(SampleFormat::UInt24), 3);
    EXPECT_EQ(bytesPerSample(SampleFormat::Ieee64), 8);
    EXPECT_FALSE(isDecodable(SampleFormat::FixedPointWithGain));
}

}  // namespace
}  // namespace seisview::segy
