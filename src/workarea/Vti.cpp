#include "seisview/workarea/Vti.h"

#include <sstream>

namespace seisview::workarea {

VtiLayout vtiLayout(const std::array<std::int64_t, 3>& dims, const std::array<double, 3>& origin,
                    const std::array<double, 3>& spacing, const std::string& array) {
    std::ostringstream extent;
    extent << "0 " << dims[0] - 1 << " 0 " << dims[1] - 1 << " 0 " << dims[2] - 1;
    std::ostringstream xml;
    xml.precision(17);
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
        << "  <ImageData WholeExtent=\"" << extent.str() << "\" Origin=\"" << origin[0] << " "
        << origin[1] << " " << origin[2] << "\" Spacing=\"" << spacing[0] << " " << spacing[1]
        << " " << spacing[2] << "\">\n"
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
    const std::uint64_t unpadded = head.size() + open.size() + 8;
    const std::uint64_t padding =
        (kVolumeAlignment - unpadded % kVolumeAlignment) % kVolumeAlignment;
    head += std::string(padding, ' ');
    head += open;
    const std::uint64_t bytes = 4ull * static_cast<std::uint64_t>(dims[0]) *
                                static_cast<std::uint64_t>(dims[1]) *
                                static_cast<std::uint64_t>(dims[2]);
    for (int i = 0; i < 8; ++i) {  // UInt64 byte count, little-endian
        head.push_back(static_cast<char>((bytes >> (8 * i)) & 0xff));
    }
    VtiLayout layout;
    layout.header = head;
    layout.dataOffset = head.size();
    layout.dataBytes = bytes;
    layout.trailer = "\n  </AppendedData>\n</VTKFile>\n";
    return layout;
}

}  // namespace seisview::workarea
