// Work areas where they lie, as ParaView reads them through vtkXMLImageDataReader: every trace of
// a rotated survey at its CDP X/Y (read from the SEG-Y's own trace headers, with the coordinate
// scalar) within 0.5 m, time pointing down, every sample the SEG-Y's; the same for parts taken
// out by `seis export`; and work areas of format version 1 still opening as they are.

#include <gtest/gtest.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "TestSupport.h"
#include "Version1WorkArea.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/segy/Writer.h"
#include "seisview/volume/Extract.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/SurveyMap.h"
#include "seisview/workarea/VolumePlacement.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// A survey laid out on the map: crosslines along `azimuthDeg` (clockwise from north), inlines
// clockwise from them, or anticlockwise when `mirrored`; CDP X/Y in centimetres (scalar -100).
struct Layout {
    std::int32_t firstInline = 100;
    std::int32_t inlineStep = 1;
    int inlines = 7;
    std::int32_t firstCrossline = 500;
    std::int32_t crosslineStep = 1;
    int crosslines = 9;
    int samples = 24;
    int intervalUs = 2000;
    int delayMs = 0;
    double azimuthDeg = 30.0;
    double inlineBin = 25.0;
    double crosslineBin = 12.5;
    bool mirrored = false;
    double x0 = 612345.67;
    double y0 = 5876543.21;
    std::pair<int, int> missing = {-1, -1};  // (inline index, crossline index) left out
};

float sampleValue(int i, int j, int k) {
    return static_cast<float>(1000 * i + 10 * j) + 0.125f * static_cast<float>(k) + 0.5f;
}

void writeSurvey(const fs::path& path, const Layout& l) {
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;  // the samples exactly as written
    options.samples = l.samples;
    options.intervalUs = l.intervalUs;
    segy::SegyWriter writer(path.string(), options);
    const double a = l.azimuthDeg * kPi / 180.0;
    const double crossline[2] = {std::sin(a), std::cos(a)};
    const double side = l.mirrored ? -1.0 : 1.0;
    const double inl[2] = {side * crossline[1], -side * crossline[0]};
    std::vector<float> trace(static_cast<std::size_t>(l.samples));
    for (int i = 0; i < l.inlines; ++i) {
        for (int j = 0; j < l.crosslines; ++j) {
            if (std::make_pair(i, j) == l.missing) {
                continue;
            }
            for (int k = 0; k < l.samples; ++k) {
                trace[static_cast<std::size_t>(k)] = sampleValue(i, j, k);
            }
            const double x = l.x0 + i * l.inlineBin * inl[0] + j * l.crosslineBin * crossline[0];
            const double y = l.y0 + i * l.inlineBin * inl[1] + j * l.crosslineBin * crossline[1];
            segy::TraceHeaderBytes h = writer.makeTraceHeader();
            h.set(71, 2, -100);
            h.set(109, 2, l.delayMs);
            h.set(181, 4, std::llround(x * 100.0));
            h.set(185, 4, std::llround(y * 100.0));
            h.set(189, 4, l.firstInline + i * l.inlineStep);
            h.set(193, 4, l.firstCrossline + j * l.crosslineStep);
            writer.writeTrace(h, trace.data());
        }
    }
    writer.finish();
}

struct Read {
    vtkSmartPointer<vtkXMLImageDataReader> reader;
    vtkImageData* image = nullptr;
    vtkFloatArray* values = nullptr;
};

Read readWithVtk(const std::string& file, const std::string& array) {
    Read r;
    r.reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
    EXPECT_TRUE(r.reader->CanReadFile(file.c_str())) << file;
    r.reader->SetFileName(file.c_str());
    r.reader->Update();
    r.image = r.reader->GetOutput();
    r.values = vtkFloatArray::SafeDownCast(r.image->GetPointData()->GetArray(array.c_str()));
    EXPECT_NE(r.values, nullptr) << file << " has no float array " << array;
    return r;
}

double scaled(std::int64_t value, std::int64_t scalar) {
    if (scalar < 0) {
        return static_cast<double>(value) / static_cast<double>(-scalar);
    }
    return static_cast<double>(value) * static_cast<double>(scalar > 0 ? scalar : 1);
}

// Which traces and samples of the SEG-Y a .vti holds: its lines (in the .vti's order) and its
// first sample.
struct Part {
    LineAxis inlines;
    LineAxis crosslines;
    std::int64_t firstSample = 0;
    std::int64_t samples = 0;
};

Part partOf(const Manifest& m) {
    return {m.inlines, m.crosslines, 0, m.samples.count};
}

// The index along `axis` of `line`, or -1 where the axis does not hold it.
std::int64_t indexOf(const LineAxis& axis, std::int64_t line) {
    const std::int64_t offset = line - axis.first;
    if (offset % axis.step != 0 || offset / axis.step < 0 || offset / axis.step >= axis.count) {
        return -1;
    }
    return offset / axis.step;
}

// Every trace of `segy` that `part` holds, through VTK's reader: its first sample within 0.5 m
// of its CDP X/Y, sample k at z = -(t0 + k dt), every value the trace's. Returns the traces seen.
int expectTracesInPlace(const std::string& vti, const std::string& array, const fs::path& segy,
                        const Part& part) {
    const Read read = readWithVtk(vti, array);
    if (read.values == nullptr) {
        return 0;
    }
    int dims[3];
    read.image->GetDimensions(dims);
    EXPECT_EQ(dims[0], part.samples);
    EXPECT_EQ(dims[1], part.crosslines.count);
    EXPECT_EQ(dims[2], part.inlines.count);
    // The direction is a rotation or a reflection: the spacings are the true distances.
    vtkMatrix3x3* d = read.image->GetDirectionMatrix();
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            double dot = 0.0;
            for (int r = 0; r < 3; ++r) {
                dot += d->GetElement(r, a) * d->GetElement(r, b);
            }
            EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-12) << "columns " << a << ", " << b;
        }
    }

    const segy::SegyFile file(segy.string());
    const double t0 = file.sampling().firstMs;
    const double dt = file.sampling().intervalUs / 1000.0;
    std::vector<float> trace(static_cast<std::size_t>(file.samplesPerTrace()));
    int seen = 0;
    double worst = 0.0;
    std::size_t wrongValues = 0;
    for (std::int64_t t = 0; t < file.traceCount(); ++t) {
        const std::int64_t i = indexOf(part.inlines, file.traceField(t, 189));
        const std::int64_t j = indexOf(part.crosslines, file.traceField(t, 193));
        if (i < 0 || j < 0) {
            continue;
        }
        ++seen;
        const std::int64_t scalar = file.traceField(t, 71, 2);
        const double x = scaled(file.traceField(t, 181), scalar);
        const double y = scaled(file.traceField(t, 185), scalar);
        file.readTrace(t, trace.data());
        for (std::int64_t k = 0; k < part.samples; ++k) {
            double p[3];
            read.image->TransformIndexToPhysicalPoint(static_cast<int>(k), static_cast<int>(j),
                                                      static_cast<int>(i), p);
            worst = std::max(worst, std::hypot(p[0] - x, p[1] - y));
            const double time = t0 + static_cast<double>(part.firstSample + k) * dt;
            EXPECT_NEAR(p[2], -time, 1e-9) << "trace " << t << ", sample " << k;
            const vtkIdType n = k + part.samples * (j + part.crosslines.count * i);
            const float expected = trace[static_cast<std::size_t>(part.firstSample + k)];
            if (read.values->GetValue(n) != expected && ++wrongValues <= 5) {
                ADD_FAILURE() << "trace " << t << " sample " << k << ": VTK read "
                              << read.values->GetValue(n) << ", the SEG-Y holds " << expected;
            }
        }
    }
    EXPECT_LT(worst, 0.5) << "the trace furthest from its CDP X/Y, in map units";
    EXPECT_EQ(wrongValues, 0u);
    return seen;
}

Manifest convert(const fs::path& segy, const fs::path& workArea) {
    return convertToWorkArea(segy.string(), workArea.string()).manifest;
}

TEST(Georeference, TheSyntheticSurveyLiesAtItsCdpCoordinatesWithTimeDown) {
    test::TempDir dir;
    segy::SyntheticSpec spec;
    spec.inlines = 11;
    spec.crosslines = 8;
    spec.samples = 30;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    const Manifest m = convert(dir / "s.sgy", dir / "wa");
    EXPECT_EQ(m.formatVersion, 2);
    ASSERT_TRUE(m.placement);
    EXPECT_EQ(m.placement->frame, PlacementFrame::Map);
    EXPECT_EQ(m.placement->units[0], "m");  // the writer's measurement system (byte 3255)
    EXPECT_EQ(m.placement->units[2], "ms");
    EXPECT_NEAR(m.placement->spacing[1], 12.5, 1e-3);  // the real bins, not line steps
    EXPECT_NEAR(m.placement->spacing[2], 25.0, 1e-3);
    EXPECT_EQ(expectTracesInPlace((dir / "wa/volume.vti").string(), "amplitude", dir / "s.sgy",
                                  partOf(m)),
              11 * 8);
}

TEST(Georeference, ARotatedSurveyWithAMissingTraceAndDelayLiesAtItsTraces) {
    test::TempDir dir;
    Layout l;
    l.azimuthDeg = 117.0;
    l.inlineBin = 20.0;
    l.crosslineBin = 30.0;
    l.delayMs = 250;
    l.inlineStep = 2;
    l.missing = {3, 4};
    writeSurvey(dir / "s.sgy", l);
    const Manifest m = convert(dir / "s.sgy", dir / "wa");
    ASSERT_TRUE(m.placement);
    EXPECT_DOUBLE_EQ(m.placement->origin[2], -250.0);
    EXPECT_NEAR(m.placement->spacing[2], 20.0, 1e-3);  // the bin, whatever the line step
    EXPECT_EQ(expectTracesInPlace((dir / "wa/volume.vti").string(), "amplitude", dir / "s.sgy",
                                  partOf(m)),
              7 * 9 - 1);
}

// Crosslines numbered downwards and inlines to the left of them: the index frame is a mirror
// image of the map, and the direction matrix a reflection.
TEST(Georeference, AMirroredSurveyWithDecreasingCrosslinesLiesAtItsTraces) {
    test::TempDir dir;
    Layout l;
    l.azimuthDeg = 250.0;
    l.crosslineStep = -2;
    l.firstCrossline = 900;
    l.mirrored = true;
    writeSurvey(dir / "s.sgy", l);
    const Manifest m = convert(dir / "s.sgy", dir / "wa");
    const auto grid = SurveyMap::of(m)->binGrid();
    ASSERT_TRUE(grid);
    EXPECT_TRUE(grid->mirrored());
    EXPECT_EQ(expectTracesInPlace((dir / "wa/volume.vti").string(), "amplitude", dir / "s.sgy",
                                  partOf(m)),
              7 * 9);
    const Read read = readWithVtk((dir / "wa/volume.vti").string(), "amplitude");
    EXPECT_NEAR(read.image->GetDirectionMatrix()->Determinant(), -1.0, 1e-12);
}

// `seis export` of part of the survey, as a .vti file and as a work area: placed at its own
// traces (its origin the part's first trace), not at the survey's first.
TEST(Georeference, ExportedPartsLieAtTheirOwnTraces) {
    test::TempDir dir;
    Layout l;
    l.azimuthDeg = 300.0;
    l.delayMs = 100;
    l.inlineStep = -1;
    l.firstInline = 220;
    writeSurvey(dir / "s.sgy", l);
    convert(dir / "s.sgy", dir / "wa");
    const volume::OpenWorkArea source = volume::openWorkArea((dir / "wa").string());
    volume::ExtractRanges ranges;
    ranges.inlines = volume::Range{215, 218};     // indices 2 to 5
    ranges.crosslines = volume::Range{503, 507};  // 3 to 7
    ranges.times = volume::Range{110, 140};       // samples 5 to 20
    const volume::ExtractBox box = volume::extractBox(source.manifest, ranges);
    Part part;
    part.inlines = {218, 215, -1, 4};
    part.crosslines = {503, 507, 1, 5};
    part.firstSample = 5;
    part.samples = 16;

    const std::string vti = (dir / "part.vti").string();
    volume::extractToVti(source, box, vti);
    EXPECT_EQ(expectTracesInPlace(vti, "amplitude", dir / "s.sgy", part), 4 * 5);

    volume::extractToWorkArea(source, box, (dir / "part").string());
    const Manifest p = readManifest((dir / "part").string());
    EXPECT_EQ(p.formatVersion, 2);
    ASSERT_TRUE(p.placement);
    EXPECT_DOUBLE_EQ(p.placement->origin[2], -110.0);
    EXPECT_EQ(
        expectTracesInPlace((dir / "part/volume.vti").string(), "amplitude", dir / "s.sgy", part),
        4 * 5);
}

// Without CDP X/Y the line numbers are the map: x the inline, y the crossline, each spacing the
// line step's size, its sign in the direction.
TEST(Georeference, ASurveyWithoutCoordinatesIsPlacedInLineNumbers) {
    test::TempDir dir;
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;
    options.samples = 5;
    {
        segy::SegyWriter writer((dir / "s.sgy").string(), options);
        std::vector<float> trace(5, 1.0f);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 4; ++j) {
                segy::TraceHeaderBytes h = writer.makeTraceHeader();
                h.set(189, 4, 50 - 2 * i);
                h.set(193, 4, 10 + 3 * j);
                writer.writeTrace(h, trace.data());
            }
        }
        writer.finish();
    }
    const Manifest m = convert(dir / "s.sgy", dir / "wa");
    ASSERT_TRUE(m.placement);
    EXPECT_EQ(m.placement->frame, PlacementFrame::LineNumbers);
    const Read read = readWithVtk((dir / "wa/volume.vti").string(), "amplitude");
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j) {
            double p[3];
            read.image->TransformIndexToPhysicalPoint(2, j, i, p);
            EXPECT_DOUBLE_EQ(p[0], 50.0 - 2.0 * i);
            EXPECT_DOUBLE_EQ(p[1], 10.0 + 3.0 * j);
            EXPECT_DOUBLE_EQ(p[2], -8.0);  // 4 ms sampling, time down
        }
    }
    double spacing[3];
    read.image->GetSpacing(spacing);
    EXPECT_DOUBLE_EQ(spacing[1], 3.0);
    EXPECT_DOUBLE_EQ(spacing[2], 2.0);
}

// A work area of format 1 (its header in ms and line numbers) opens as it is: VTK reads the old
// placement, seisview maps the same samples, and `seis export` writes format 2 from it.
TEST(Georeference, AVersion1WorkAreaOpensAsItIsAndExportsPlaced) {
    test::TempDir dir;
    Layout l;
    l.delayMs = 40;
    l.crosslineStep = -1;
    l.firstCrossline = 510;
    writeSurvey(dir / "s.sgy", l);
    convert(dir / "s.sgy", dir / "wa");
    const volume::OpenWorkArea now = volume::openWorkArea((dir / "wa").string());
    // Copied out: the map would show the file as it is rewritten.
    const std::vector<float> samples(now.volume.data(),
                                     now.volume.data() + now.volume.dims().count());
    test::downgradeToVersion1(dir / "wa");

    const volume::OpenWorkArea old = volume::openWorkArea((dir / "wa").string());
    EXPECT_EQ(old.manifest.formatVersion, 1);
    EXPECT_FALSE(old.manifest.placement);
    EXPECT_EQ(headerPlacement(old.manifest).frame, PlacementFrame::Survey);
    EXPECT_NE(old.manifest.volume.offset, now.manifest.volume.offset)
        << "version 1's header is shorter";
    ASSERT_EQ(old.volume.dims().count(), samples.size());
    EXPECT_EQ(std::memcmp(old.volume.data(), samples.data(), samples.size() * 4), 0);

    const Read read = readWithVtk((dir / "wa/volume.vti").string(), "amplitude");
    double origin[3];
    double spacing[3];
    read.image->GetOrigin(origin);
    read.image->GetSpacing(spacing);
    EXPECT_DOUBLE_EQ(origin[0], 40.0);
    EXPECT_DOUBLE_EQ(origin[1], 510.0);
    EXPECT_DOUBLE_EQ(origin[2], 100.0);
    EXPECT_DOUBLE_EQ(spacing[0], 2.0);
    EXPECT_DOUBLE_EQ(spacing[1], -1.0);
    EXPECT_TRUE(read.image->GetDirectionMatrix()->IsIdentity());
    EXPECT_EQ(std::memcmp(read.values->GetPointer(0), samples.data(), samples.size() * 4), 0);

    const std::string vti = (dir / "whole.vti").string();
    volume::extractToVti(old, volume::ExtractBox::whole(old.volume.dims()), vti);
    EXPECT_EQ(expectTracesInPlace(vti, "amplitude", dir / "s.sgy", partOf(old.manifest)), 7 * 9);
    volume::extractToWorkArea(old, volume::ExtractBox::whole(old.volume.dims()),
                              (dir / "again").string());
    EXPECT_EQ(readManifest((dir / "again").string()).formatVersion, 2);
}

}  // namespace
}  // namespace seisview::workarea
