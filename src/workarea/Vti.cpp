#include "seisview/workarea/Vti.h"

#include <sstream>

namespace seisview::workarea {
namespace {

// The longest a double takes at 17 significant digits: "-1.2345678901234567e-308".
constexpr std::size_t kLongestNumber = 24;

std::string numbers(const double* values, std::size_t count) {
    std::ostringstream text;
    text.precision(17);
    for (std::size_t i = 0; i < count; ++i) {
        text << (i == 0 ? "" : " ") << (values[i] == 0.0 ? 0.0 : values[i]);  // no "-0"
    }
    return text.str();
}

// `attributes` are the ImageData element's placement attributes; `reserve` more spaces go into
// the padding, so that attributes up to that much longer give the same data offset.
VtiLayout layout(const std::array<std::int64_t, 3>& dims, const std::string& attributes,
                 std::size_t reserve, const std::string& array) {
    std::ostringstream extent;
    extent << "0 " << dims[0] - 1 << " 0 " << dims[1] - 1 << " 0 " << dims[2] - 1;
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
        << "  <ImageData WholeExtent=\"" << extent.str() << "\" " << attributes << ">\n"
        << "    <Piece Extent=\"" << extent.str() << "\">\n"
        << "      <PointData Scalars=\"" << array << "\">\n"
        << "        <DataArray type=\"Float32\" Name=\"" << array
        << "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"/>\n"
        << "      </PointData>\n"
        << "      <CellData>\n"
        << "      </CellData>\n"
        << "    </Piece>\n"
        << "  </ImageData>\n";
    std::string head = xml.str();
    const std::string open = "  <AppendedData encoding=\"raw\">\n   _";
    // Pad with spaces between the elements so that the samples, 8 bytes after '_', are aligned.
    const std::uint64_t unpadded = head.size() + reserve + open.size() + 8;
    const std::uint64_t padding =
        reserve + (kVolumeAlignment - unpadded % kVolumeAlignment) % kVolumeAlignment;
    head += std::string(padding, ' ');
    head += open;
    const std::uint64_t bytes = 4ull * static_cast<std::uint64_t>(dims[0]) *
                                static_cast<std::uint64_t>(dims[1]) *
                                static_cast<std::uint64_t>(dims[2]);
    for (int i = 0; i < 8; ++i) {  // UInt64 byte count, little-endian
        head.push_back(static_cast<char>((bytes >> (8 * i)) & 0xff));
    }
    VtiLayout result;
    result.header = head;
    result.dataOffset = head.size();
    result.dataBytes = bytes;
    result.trailer = "\n  </AppendedData>\n</VTKFile>\n";
    return result;
}

}  // namespace

VtiLayout vtiLayout(const std::array<std::int64_t, 3>& dims, const VolumePlacement& placement,
                    const std::string& array) {
    const std::string origin = numbers(placement.origin.data(), 3);
    const std::string spacing = numbers(placement.spacing.data(), 3);
    const std::string direction = numbers(placement.direction.data(), 9);
    const std::size_t longest = 15 * kLongestNumber + 12;  // and the spaces between them
    const std::size_t length = origin.size() + spacing.size() + direction.size();
    return layout(
        dims,
        "Origin=\"" + origin + "\" Spacing=\"" + spacing + "\" Direction=\"" + direction + "\"",
        longest - length, array);
}

VtiLayout vtiLayout(const std::array<std::int64_t, 3>& dims, const std::array<double, 3>& origin,
                    const std::array<double, 3>& spacing, const std::string& array) {
    return layout(dims,
                  "Origin=\"" + numbers(origin.data(), 3) + "\" Spacing=\"" +
                      numbers(spacing.data(), 3) + "\"",
                  0, array);
}

}  // namespace seisview::workarea
