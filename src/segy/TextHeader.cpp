#include "seisview/segy/TextHeader.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace seisview::segy {
namespace {

// EBCDIC (code page 037) to ASCII for the characters that have an ASCII form; 0 elsewhere.
constexpr std::array<char, 256> makeEbcdicTable() {
    std::array<char, 256> t{};
    t[0x40] = ' ';
    t[0x4B] = '.';
    t[0x4C] = '<';
    t[0x4D] = '(';
    t[0x4E] = '+';
    t[0x4F] = '|';
    t[0x50] = '&';
    t[0x5A] = '!';
    t[0x5B] = '$';
    t[0x5C] = '*';
    t[0x5D] = ')';
    t[0x5E] = ';';
    t[0x60] = '-';
    t[0x61] = '/';
    t[0x6B] = ',';
    t[0x6C] = '%';
    t[0x6D] = '_';
    t[0x6E] = '>';
    t[0x6F] = '?';
    t[0x79] = '`';
    t[0x7A] = ':';
    t[0x7B] = '#';
    t[0x7C] = '@';
    t[0x7D] = '\'';
    t[0x7E] = '=';
    t[0x7F] = '"';
    t[0xA1] = '~';
    t[0xB0] = '^';
    t[0xBA] = '[';
    t[0xBB] = ']';
    t[0xC0] = '{';
    t[0xD0] = '}';
    t[0xE0] = '\\';
    const char* lower1 = "abcdefghi";
    const char* lower2 = "jklmnopqr";
    const char* lower3 = "stuvwxyz";
    const char* upper1 = "ABCDEFGHI";
    const char* upper2 = "JKLMNOPQR";
    const char* upper3 = "STUVWXYZ";
    for (int i = 0; i < 9; ++i) {
        t[0x81 + i] = lower1[i];
        t[0x91 + i] = lower2[i];
        t[0xC1 + i] = upper1[i];
        t[0xD1 + i] = upper2[i];
    }
    for (int i = 0; i < 8; ++i) {
        t[0xA2 + i] = lower3[i];
        t[0xE2 + i] = upper3[i];
    }
    for (int i = 0; i < 10; ++i) {
        t[0xF0 + i] = static_cast<char>('0' + i);
    }
    return t;
}

constexpr std::array<char, 256> kEbcdicToAscii = makeEbcdicTable();

bool isWordCharacter(char c) {
    return c == ' ' || std::isalnum(static_cast<unsigned char>(c)) != 0;
}

}  // namespace

TextEncoding detectTextEncoding(const std::uint8_t* bytes, std::size_t count) {
    std::size_t asciiScore = 0;
    std::size_t ebcdicScore = 0;
    for (std::size_t i = 0; i < count; ++i) {
        asciiScore += bytes[i] < 0x80 && isWordCharacter(static_cast<char>(bytes[i]));
        ebcdicScore += isWordCharacter(kEbcdicToAscii[bytes[i]]) && kEbcdicToAscii[bytes[i]] != 0;
    }
    return ebcdicScore > asciiScore ? TextEncoding::Ebcdic : TextEncoding::Ascii;
}

std::string decodeText(const std::uint8_t* bytes, std::size_t count, TextEncoding encoding) {
    std::string text(count, ' ');
    for (std::size_t i = 0; i < count; ++i) {
        const char c = encoding == TextEncoding::Ebcdic ? kEbcdicToAscii[bytes[i]]
                                                        : static_cast<char>(bytes[i]);
        const auto u = static_cast<unsigned char>(c);
        text[i] = (u >= 0x20 && u < 0x7f) ? c : ' ';
    }
    return text;
}

std::vector<std::uint8_t> encodeText(const std::string& text, std::size_t count,
                                     TextEncoding encoding) {
    std::vector<std::uint8_t> bytes(count, encoding == TextEncoding::Ebcdic ? 0x40 : 0x20);
    for (std::size_t i = 0; i < std::min(count, text.size()); ++i) {
        const char c = text[i];
        if (encoding == TextEncoding::Ascii) {
            bytes[i] = static_cast<std::uint8_t>(c);
            continue;
        }
        for (int code = 0; code < 256; ++code) {
            if (kEbcdicToAscii[code] == c && c != 0) {
                bytes[i] = static_cast<std::uint8_t>(code);
                break;
            }
        }
    }
    return bytes;
}

std::vector<std::string> textHeaderLines(const std::string& decoded) {
    std::vector<std::string> lines;
    for (std::size_t start = 0; start < decoded.size(); start += 80) {
        lines.push_back(decoded.substr(start, 80));
    }
    return lines;
}

bool isEndTextStanza(const std::string& decoded) {
    std::string compact;
    for (char c : decoded) {
        if (c != ' ') {
            compact.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
        }
    }
    return compact.find("((seg:endtext))") != std::string::npos;
}

}  // namespace seisview::segy
