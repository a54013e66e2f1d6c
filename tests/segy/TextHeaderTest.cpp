#include "seisview/segy/TextHeader.h"

#include <gtest/gtest.h>

#include "TestSupport.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::segy {
namespace {

TEST(TextHeader, EbcdicAndAsciiAreDetectedAndDecoded) {
    const std::string text = "C 1 CLIENT: NORTH SEA, LINE 111-133 (F3) dt=4ms; X/Y @181/185";
    for (TextEncoding encoding : {TextEncoding::Ebcdic, TextEncoding::Ascii}) {
        const auto bytes = encodeText(text, kTextHeaderBytes, encoding);
        EXPECT_EQ(detectTextEncoding(bytes.data(), bytes.size()), encoding);
        const std::string decoded = decodeText(bytes.data(), bytes.size(), encoding);
        EXPECT_EQ(decoded.size(), kTextHeaderBytes);
        EXPECT_EQ(decoded.substr(0, text.size()), text);
        EXPECT_EQ(decoded.find_first_not_of(' ', text.size()), std::string::npos);
    }
    // "C 1" in EBCDIC.
    const std::uint8_t ebcdic[] = {0xC3, 0x40, 0xF1};
    EXPECT_EQ(decodeText(ebcdic, 3, TextEncoding::Ebcdic), "C 1");
}

TEST(TextHeader, NulAndControlBytesBecomeSpaces) {
    std::vector<std::uint8_t> bytes = encodeText("C 1 AB", 80, TextEncoding::Ascii);
    bytes[4] = 0x00;
    bytes[5] = 0x0A;
    EXPECT_EQ(decodeText(bytes.data(), 80, TextEncoding::Ascii).substr(0, 6), "C 1   ");
}

TEST(TextHeader, EbcdicIsCodePage037) {
    // As segyio reads it: brackets at 0xBA/0xBB; 0x4A is the cent sign, which has no ASCII form.
    const auto bytes = encodeText("[A]", 3, TextEncoding::Ebcdic);
    EXPECT_EQ(bytes[0], 0xBA);
    EXPECT_EQ(bytes[2], 0xBB);
    const std::uint8_t cent[] = {0x4A, 0x5A, 0x4F};
    EXPECT_EQ(decodeText(cent, 3, TextEncoding::Ebcdic), " !|");
}

TEST(TextHeader, FortyLinesOfEighty) {
    std::string text;
    for (int i = 1; i <= 40; ++i) {
        std::string line = "C" + std::to_string(i);
        line.resize(80, '.');
        text += line;
    }
    const auto lines = textHeaderLines(text);
    ASSERT_EQ(lines.size(), 40u);
    EXPECT_EQ(lines[39].substr(0, 3), "C40");
    for (const auto& line : lines) {
        EXPECT_EQ(line.size(), 80u);
    }
}

TEST(TextHeader, EndStanzaIsFoundWhateverTheSpacingAndCase) {
    EXPECT_TRUE(isEndTextStanza("((SEG: EndText))" + std::string(3184, ' ')));
    EXPECT_TRUE(isEndTextStanza(std::string(100, ' ') + "(( seg:endtext ))"));
    EXPECT_FALSE(isEndTextStanza("((SEG: Location Data))"));
}

TEST(TextHeader, RealHeadersOfBothEncodings) {
    const auto f3 = test::sharedData() / "segy/segyio/f3.sgy";
    const auto ascii = test::sharedData() / "segy/segyio/delay-scalar.sgy";
    const auto nul = test::sharedData() / "segy/segyio/text-embed-null.sgy";
    SEISVIEW_REQUIRE_SHARED(f3);
    SEISVIEW_REQUIRE_SHARED(ascii);
    SEISVIEW_REQUIRE_SHARED(nul);
    const SegyFile f3File(f3.string());
    EXPECT_EQ(f3File.textEncoding(), TextEncoding::Ebcdic);
    EXPECT_EQ(f3File.textHeader().substr(0, 2), "C ");
    EXPECT_EQ(SegyFile(ascii.string()).textEncoding(), TextEncoding::Ascii);
    const std::string withNul = SegyFile(nul.string()).textHeader();
    EXPECT_EQ(withNul.size(), kTextHeaderBytes);
    EXPECT_EQ(withNul.find('\0'), std::string::npos);
}

}  // namespace
}  // namespace seisview::segy
