// The work area's volume file as ParaView reads it, through vtkXMLImageDataReader: the same
// dimensions and samples as seisview's own map, placed as the manifest says.

#include <gtest/gtest.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "TestSupport.h"
#include "TestSurveys.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Converter.h"

namespace seisview::workarea {
namespace {

void expectVtkReadsWhatSeisviewMaps(const std::string& workArea) {
    const volume::OpenWorkArea area = volume::openWorkArea(workArea);
    const Manifest& m = area.manifest;
    vtkNew<vtkXMLImageDataReader> reader;
    const std::string file = workArea + "/" + m.volume.path;
    ASSERT_TRUE(reader->CanReadFile(file.c_str()));
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    int dims[3];
    image->GetDimensions(dims);
    EXPECT_EQ(dims[0], m.samples.count);
    EXPECT_EQ(dims[1], m.crosslines.count);
    EXPECT_EQ(dims[2], m.inlines.count);
    // Placed as the manifest records (GeoreferenceTest: where the traces lie), exactly: the
    // header's numbers read back as the same doubles.
    ASSERT_TRUE(m.placement);
    const VolumePlacement& p = *m.placement;
    EXPECT_EQ(p.origin, volumePlacement(m).origin);
    double origin[3];
    double spacing[3];
    image->GetOrigin(origin);
    image->GetSpacing(spacing);
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(origin[a], p.origin[static_cast<std::size_t>(a)]) << a;
        EXPECT_EQ(spacing[a], p.spacing[static_cast<std::size_t>(a)]) << a;
        for (int b = 0; b < 3; ++b) {
            EXPECT_EQ(image->GetDirectionMatrix()->GetElement(a, b),
                      p.direction[static_cast<std::size_t>(3 * a + b)])
                << a << ", " << b;
        }
    }
    auto* values =
        vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray(m.volume.array.c_str()));
    ASSERT_NE(values, nullptr);
    ASSERT_EQ(static_cast<std::uint64_t>(values->GetNumberOfTuples()), area.volume.dims().count());
    EXPECT_EQ(
        std::memcmp(values->GetPointer(0), area.volume.data(), area.volume.dims().count() * 4), 0);
}

TEST(VtkReader, ReadsASyntheticWorkAreaWithHolesAndDecreasingLines) {
    test::TempDir dir;
    auto keys = test::gridKeys(50, -1, 6, 10, 2, 5);
    keys.erase(keys.begin() + 12);
    test::writeSurvey(dir / "s.sgy", keys, 33);
    convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string());
    expectVtkReadsWhatSeisviewMaps((dir / "wa").string());
}

TEST(VtkReader, ReadsTheF3WorkArea) {
    const auto f3 = test::sharedData() / "segy/segyio/f3.sgy";
    SEISVIEW_REQUIRE_SHARED(f3);
    test::TempDir dir;
    convertToWorkArea(f3.string(), (dir / "f3").string());
    expectVtkReadsWhatSeisviewMaps((dir / "f3").string());
}

// Every shared file that converts (structured, post-stack) reads back the same through VTK.
// ConverterTest shows the map holds segyio's cube, so VTK reads segyio's cube too.
TEST(VtkReader, ReadsEveryConvertibleSharedFile) {
    const auto data = test::sharedData() / "segy";
    SEISVIEW_REQUIRE_SHARED(data);
    test::TempDir dir;
    int converted = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
        if (!entry.is_regular_file()) {
            continue;
        }
        const auto target = dir / ("wa" + std::to_string(converted));
        try {
            convertToWorkArea(entry.path().string(), target.string());
        } catch (const std::runtime_error&) {
            continue;  // not SEG-Y, broken, unstructured or pre-stack: SegyioReferenceTest
        }
        SCOPED_TRACE(entry.path().string());
        expectVtkReadsWhatSeisviewMaps(target.string());
        ++converted;
    }
    EXPECT_GT(converted, 80);
}

}  // namespace
}  // namespace seisview::workarea
