#pragma once
// Textual file headers: 3200 bytes of EBCDIC or ASCII, shown as 40 lines of 80 characters.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace seisview::segy {

enum class TextEncoding { Ebcdic, Ascii };

inline const char* textEncodingName(TextEncoding e) {
    return e == TextEncoding::Ebcdic ? "ebcdic" : "ascii";
}

constexpr std::size_t kTextHeaderBytes = 3200;

/// The encoding that makes more of the bytes read as letters, digits and spaces.
TextEncoding detectTextEncoding(const std::uint8_t* bytes, std::size_t count);

/// Decodes to printable ASCII: characters with no printable ASCII form (NUL, controls, accented
/// letters) become spaces, so the result is always `count` characters long.
std::string decodeText(const std::uint8_t* bytes, std::size_t count, TextEncoding encoding);

/// Encodes ASCII text (padded with spaces or cut to `count`) for writing a header.
std::vector<std::uint8_t> encodeText(const std::string& text, std::size_t count,
                                     TextEncoding encoding);

/// Splits a 3200-character header into its 40 lines of 80 characters.
std::vector<std::string> textHeaderLines(const std::string& decoded);

/// Whether a decoded extended header holds the rev 2 end stanza "((SEG: EndText))".
bool isEndTextStanza(const std::string& decoded);

}  // namespace seisview::segy
