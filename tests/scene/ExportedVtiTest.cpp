// Extraction read back by others: a sub-volume exported as .vti (volume::extractToVti) read through
// VTK's own vtkXMLImageDataReader, as ParaView reads it, with the placement Extract.h documents
// and every sample the source's; and an extracted work area opened and shown by the scene, whose
// slices sample the source's values at the same line numbers (grid coordinates when kriged).

#include <gtest/gtest.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "Version1WorkArea.h"
#include "seisview/scene/Scene.h"
#include "seisview/segy/Writer.h"
#include "seisview/volume/Extract.h"
#include "seisview/volume/Section.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::scene {
namespace {

namespace fs = std::filesystem;
using volume::ExtractBox;
using volume::ExtractRanges;
using volume::OpenWorkArea;
using volume::Range;

// The seismic source: inlines 400 down to 386 (step -2), crosslines 1000 to 1027 (step 3), 30
// samples every 2 ms from 100 ms; the trace at inline 394, crossline 1012 missing. Decreasing
// inlines and a crossline step other than 1 show any mix-up of first, step and sign.
constexpr std::int64_t kInlines = 8, kCrosslines = 10, kSamples = 30;
constexpr std::int64_t kFirstInline = 400, kInlineStep = -2;
constexpr std::int64_t kFirstCrossline = 1000, kCrosslineStep = 3;
constexpr int kIntervalUs = 2000;
constexpr int kFirstMs = 100;

bool missingTrace(std::int64_t inlineIndex, std::int64_t crosslineIndex) {
    return inlineIndex == 3 && crosslineIndex == 4;
}

// Distinct at every sample (never 0, the fill of a missing trace), linear so that interpolated
// sections are exact up to rounding.
float seismicValue(std::int64_t s, std::int64_t j, std::int64_t k) {
    return static_cast<float>(1.0 + 100.0 * static_cast<double>(k) + 7.0 * static_cast<double>(j) +
                              0.25 * static_cast<double>(s));
}

void writeSeismicSource(const fs::path& segy, const fs::path& workArea) {
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;  // the samples exactly as written
    options.samples = kSamples;
    options.intervalUs = kIntervalUs;
    {
        segy::SegyWriter writer(segy.string(), options);
        std::vector<float> trace(kSamples);
        for (std::int64_t k = 0; k < kInlines; ++k) {
            for (std::int64_t j = 0; j < kCrosslines; ++j) {
                if (missingTrace(k, j)) {
                    continue;
                }
                for (std::int64_t s = 0; s < kSamples; ++s) {
                    trace[static_cast<std::size_t>(s)] = seismicValue(s, j, k);
                }
                segy::TraceHeaderBytes h = writer.makeTraceHeader();
                h.set(109, 2, kFirstMs);
                h.set(189, 4, kFirstInline + k * kInlineStep);
                h.set(193, 4, kFirstCrossline + j * kCrosslineStep);
                writer.writeTrace(h, trace.data());
            }
        }
        writer.finish();
    }
    workarea::convertToWorkArea(segy.string(), workArea.string());
}

// The kriged source: 9 x 7 x 6 nodes, x from 1000 every 100, y from 5000 every 50, z from -900
// every 30; no estimate (NaN) for x index < 2; a variance beside the estimate.
constexpr std::int64_t kNx = 9, kNy = 7, kNz = 6;
constexpr std::array<double, 3> kGridFirst = {1000.0, 5000.0, -900.0};
constexpr std::array<double, 3> kGridStep = {100.0, 50.0, 30.0};

float estimateAt(std::int64_t i, std::int64_t j, std::int64_t k) {
    return i < 2 ? std::numeric_limits<float>::quiet_NaN()
                 : static_cast<float>(2.0 + 0.5 * i + 0.125 * j + 10.0 * k);
}
float varianceAt(std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<float>(0.01 * (i + 3 * j + 5 * k));
}

void writeKrigedSource(const fs::path& folder) {
    const auto samplesOf = [](float (*f)(std::int64_t, std::int64_t, std::int64_t)) {
        std::vector<float> v;
        for (std::int64_t k = 0; k < kNz; ++k) {
            for (std::int64_t j = 0; j < kNy; ++j) {
                for (std::int64_t i = 0; i < kNx; ++i) {
                    v.push_back(f(i, j, k));
                }
            }
        }
        return v;
    };
    const std::array<std::int64_t, 3> dims = {kNx, kNy, kNz};
    workarea::WorkAreaWriter writer(folder.string(), false, 0);
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/wells.csv";
    m.volume.array = "estimate";
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", kGridFirst[0], kGridStep[0], kNx, "m"},
              workarea::GridAxis{"y", kGridFirst[1], kGridStep[1], kNy, "m"},
              workarea::GridAxis{"z", kGridFirst[2], kGridStep[2], kNz, "m"}};
    m.krigingJson = R"({"method":"ordinary"})";
    const std::vector<float> estimate = samplesOf(estimateAt);
    const workarea::VtiLayout layout = workarea::vtiLayout(dims, kGridFirst, kGridStep, "estimate");
    writer.addVolume(workarea::kVolumeName, layout).write(0, estimate.data(), estimate.size());
    m.volume.offset = layout.dataOffset;
    workarea::AmplitudeTally tally;
    tally.add(estimate.data(), estimate.size());
    m.statistics = tally.statistics();
    const std::vector<float> variance = samplesOf(varianceAt);
    const workarea::VtiLayout v = workarea::vtiLayout(dims, kGridFirst, kGridStep, "variance");
    writer.addVolume("variance.vti", v).write(0, variance.data(), variance.size());
    m.arrays.push_back({"variance", "variance.vti", v.dataOffset, "variance"});
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
}

// Equal, or both NaN (a kriged node without an estimate).
bool sameSample(float a, float b) {
    return (std::isnan(a) && std::isnan(b)) || a == b;
}

struct ReadVti {
    std::array<int, 3> dims{};
    std::array<double, 3> origin{};
    std::array<double, 3> spacing{};
    std::array<double, 9> direction{};  // row-major
    std::string scalars;                // the point data's active scalars
    std::vector<float> values;
};

// The file as VTK reads it.
ReadVti readWithVtk(const std::string& file, const std::string& array) {
    ReadVti r;
    vtkNew<vtkXMLImageDataReader> reader;
    EXPECT_TRUE(reader->CanReadFile(file.c_str())) << file;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    image->GetDimensions(r.dims.data());
    image->GetOrigin(r.origin.data());
    image->GetSpacing(r.spacing.data());
    for (int i = 0; i < 9; ++i) {
        r.direction[static_cast<std::size_t>(i)] = image->GetDirectionMatrix()->GetData()[i];
    }
    if (image->GetPointData()->GetScalars() != nullptr &&
        image->GetPointData()->GetScalars()->GetName() != nullptr) {
        r.scalars = image->GetPointData()->GetScalars()->GetName();
    }
    auto* values = vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray(array.c_str()));
    EXPECT_NE(values, nullptr) << file << " has no float array " << array;
    if (values != nullptr && values->GetNumberOfComponents() == 1) {
        r.values.assign(values->GetPointer(0), values->GetPointer(0) + values->GetNumberOfTuples());
    }
    return r;
}

// Every point of the .vti against the source's sample at the box's corresponding index, VTK's
// point order (fastest first) being the work area's.
void expectSamplesOfTheBox(const ReadVti& read, const OpenWorkArea& source, const ExtractBox& box) {
    const volume::Dims d = box.dims();
    ASSERT_EQ(read.values.size(), d.count());
    std::size_t n = 0;
    std::size_t wrong = 0;
    for (std::int64_t k = 0; k < d.inlines; ++k) {
        for (std::int64_t j = 0; j < d.crosslines; ++j) {
            for (std::int64_t i = 0; i < d.samples; ++i, ++n) {
                const float expected = source.volume.at(
                    box.axes[0].first + i, box.axes[1].first + j, box.axes[2].first + k);
                if (!sameSample(read.values[n], expected) && ++wrong <= 5) {
                    ADD_FAILURE() << "point (" << i << ", " << j << ", " << k << "): VTK read "
                                  << read.values[n] << ", the source holds " << expected;
                }
            }
        }
    }
    EXPECT_EQ(wrong, 0u);
}

TEST(ExportedVti, ASeismicSubVolumeReadsBackThroughVtkInLineNumbersWithTimeDown) {
    test::TempDir dir;
    writeSeismicSource(dir / "s.sgy", dir / "wa");
    const OpenWorkArea source = volume::openWorkArea((dir / "wa").string());
    ASSERT_EQ(source.manifest.inlines.step, kInlineStep);
    ASSERT_EQ(source.manifest.crosslines.step, kCrosslineStep);
    ASSERT_DOUBLE_EQ(source.manifest.samples.firstMs, kFirstMs);

    // Inlines 396 to 390 (indices 2 to 5), crosslines 1006 to 1021 (2 to 7), 110 to 150 ms (5 to
    // 25): the missing trace (394, 1012) inside, ranges given in the other order too.
    ExtractRanges ranges;
    ranges.inlines = Range{390, 396};
    ranges.crosslines = Range{1021, 1006};
    ranges.times = Range{150, 110};
    const ExtractBox box = volume::extractBox(source.manifest, ranges);
    ASSERT_EQ(box.axes[2].first, 2);
    ASSERT_EQ(box.axes[2].last, 5);
    ASSERT_EQ(box.axes[1].first, 2);
    ASSERT_EQ(box.axes[1].last, 7);
    ASSERT_EQ(box.axes[0].first, 5);
    ASSERT_EQ(box.axes[0].last, 25);
    const std::string file = (dir / "part.vti").string();
    const volume::ExtractResult result = volume::extractToVti(source, box, file);
    EXPECT_EQ(result.traces, 4 * 6);
    EXPECT_EQ(result.deadTraces, 1);
    EXPECT_EQ(result.samples, 21);

    const ReadVti read = readWithVtk(file, source.manifest.volume.array);
    EXPECT_EQ(read.dims, (std::array<int, 3>{21, 6, 4}));
    // Extract.h: placed as the work area places its volume; its traces carry no CDP X/Y, so in
    // line numbers (x the inline, y the crossline) with time down: the box's first inline,
    // crossline and time, the line steps' sizes (the decreasing inlines' sign in the direction)
    // and the interval. GeoreferenceTest has surveys on the map.
    EXPECT_DOUBLE_EQ(read.origin[0], 396.0);
    EXPECT_DOUBLE_EQ(read.origin[1], 1006.0);
    EXPECT_DOUBLE_EQ(read.origin[2], -110.0);
    EXPECT_DOUBLE_EQ(read.spacing[0], 2.0);
    EXPECT_DOUBLE_EQ(read.spacing[1], 3.0);
    EXPECT_DOUBLE_EQ(read.spacing[2], 2.0);
    EXPECT_EQ(read.direction, (std::array<double, 9>{0, 0, -1, 0, 1, 0, -1, 0, 0}));
    EXPECT_EQ(read.scalars, source.manifest.volume.array);
    ASSERT_NO_FATAL_FAILURE(expectSamplesOfTheBox(read, source, box));

    // And against the SEG-Y's own samples: the missing trace is 0, as in the work area.
    const std::size_t dead = (static_cast<std::size_t>(3 - 2) * 6 + (4 - 2)) * 21;
    for (std::int64_t s = 0; s < 21; ++s) {
        EXPECT_EQ(read.values[dead + static_cast<std::size_t>(s)], 0.0f) << "sample " << s;
    }
    EXPECT_EQ(read.values[0], seismicValue(5, 2, 2));
    EXPECT_EQ(read.values.back(), seismicValue(25, 7, 5));

    // The whole survey by default: the work area's own volume file, value for value.
    const std::string whole = (dir / "whole.vti").string();
    const ExtractBox all = volume::extractBox(source.manifest, {});
    volume::extractToVti(source, all, whole);
    const ReadVti readWhole = readWithVtk(whole, source.manifest.volume.array);
    EXPECT_EQ(readWhole.dims, (std::array<int, 3>{kSamples, kCrosslines, kInlines}));
    EXPECT_DOUBLE_EQ(readWhole.origin[0], kFirstInline);
    EXPECT_DOUBLE_EQ(readWhole.origin[1], kFirstCrossline);
    EXPECT_DOUBLE_EQ(readWhole.origin[2], -kFirstMs);
    ASSERT_NO_FATAL_FAILURE(expectSamplesOfTheBox(readWhole, source, all));
}

TEST(ExportedVti, AKrigedSubVolumeReadsBackThroughVtkInGridCoordinates) {
    test::TempDir dir;
    writeKrigedSource(dir / "kriged");
    const OpenWorkArea source = volume::openWorkArea((dir / "kriged").string());

    // x 1100 to 1500 (indices 1 to 5: the NaN nodes at index 1 inside), y 5100 to 5250 (2 to 5),
    // z -870 to -780 (1 to 4).
    ExtractRanges ranges;
    ranges.x = Range{1500, 1100};
    ranges.y = Range{5100, 5250};
    ranges.z = Range{-780, -870};
    const ExtractBox box = volume::extractBox(source.manifest, ranges);
    ASSERT_EQ(box.axes[0].first, 1);
    ASSERT_EQ(box.axes[0].last, 5);
    ASSERT_EQ(box.axes[1].first, 2);
    ASSERT_EQ(box.axes[1].last, 5);
    ASSERT_EQ(box.axes[2].first, 1);
    ASSERT_EQ(box.axes[2].last, 4);
    const std::string file = (dir / "part.vti").string();
    volume::extractToVti(source, box, file);

    const ReadVti read = readWithVtk(file, "estimate");
    EXPECT_EQ(read.dims, (std::array<int, 3>{5, 4, 4}));
    EXPECT_DOUBLE_EQ(read.origin[0], 1100.0);
    EXPECT_DOUBLE_EQ(read.origin[1], 5100.0);
    EXPECT_DOUBLE_EQ(read.origin[2], -870.0);
    EXPECT_DOUBLE_EQ(read.spacing[0], 100.0);
    EXPECT_DOUBLE_EQ(read.spacing[1], 50.0);
    EXPECT_DOUBLE_EQ(read.spacing[2], 30.0);
    EXPECT_EQ(read.direction, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
    EXPECT_EQ(read.scalars, "estimate");
    ASSERT_NO_FATAL_FAILURE(expectSamplesOfTheBox(read, source, box));
    EXPECT_TRUE(std::isnan(read.values[0])) << "x 1100 has no estimate";
    EXPECT_EQ(read.values[1], estimateAt(2, 2, 1));
    EXPECT_EQ(read.values.back(), estimateAt(5, 5, 4));
}

// An index point of `to`'s volume for an index point of `from`'s at the same line numbers and
// time (kriged: grid coordinates), rounded to the voxel: the scene's frames do the converting.
std::array<std::int64_t, 3> sameNodeIn(const SurveyFrame& from, const SurveyFrame& to,
                                       const volume::IndexPoint& p) {
    std::array<std::int64_t, 3> index{};
    for (const SliceAxis axis : {SliceAxis::InLine, SliceAxis::CrossLine, SliceAxis::TimeSlice}) {
        const auto a = static_cast<std::size_t>(from.dataAxis(axis));
        const double value = from.surveyValueOf(axis, p[a]);
        const double there = to.indexOf(axis, value);
        EXPECT_NEAR(there, std::round(there), 1e-9) << "not on a node of the source";
        index[static_cast<std::size_t>(to.dataAxis(axis))] = std::llround(there);
    }
    return index;
}

// Each axis slice of `part`'s scene samples, point for point, the source's voxel at the same
// survey position.
void expectAxisSlicesSampleTheSource(const Scene& part, const OpenWorkArea& source,
                                     const std::vector<SliceId>& slices) {
    const SurveyFrame sourceFrame = SurveyFrame::fromManifest(source.manifest);
    for (const SliceId id : slices) {
        SCOPED_TRACE(std::string(part.frame().axisName(part.sliceAxis(id))) + " " +
                     std::to_string(part.slicePosition(id)));
        const volume::Section& section = part.sliceSection(id);
        ASSERT_FALSE(section.empty());
        const std::vector<float> values = volume::sampleSection(part.shownVolume(), section);
        std::size_t wrong = 0;
        for (std::int64_t c = 0; c < section.columnCount(); ++c) {
            for (std::int64_t r = 0; r < section.rows; ++r) {
                const auto at = sameNodeIn(part.frame(), sourceFrame,
                                           section.pointAt(c, static_cast<double>(r)));
                const float expected = source.volume.at(at[0], at[1], at[2]);
                const float got = values[static_cast<std::size_t>(c * section.rows + r)];
                if (!sameSample(got, expected) && ++wrong <= 5) {
                    ADD_FAILURE() << "column " << c << ", row " << r << ": " << got
                                  << ", the source " << expected;
                }
            }
        }
        EXPECT_EQ(wrong, 0u);
    }
}

// The same random line (survey positions) in both scenes: the same columns, distances and
// values, up to the rounding of the interpolation weights.
void expectSameRandomLine(Scene& part, Scene& whole, const std::vector<MapNode>& nodes) {
    const SliceId a = part.addRandomLine(nodes);
    const SliceId b = whole.addRandomLine(nodes);
    const volume::Section& sa = part.sliceSection(a);
    const volume::Section& sb = whole.sliceSection(b);
    ASSERT_EQ(sa.columnCount(), sb.columnCount());
    EXPECT_EQ(sa.nodeColumns, sb.nodeColumns);
    ASSERT_EQ(sa.distance.size(), sb.distance.size());
    for (std::size_t c = 0; c < sa.distance.size(); ++c) {
        EXPECT_NEAR(sa.distance[c], sb.distance[c], 1e-9);
    }
    // The whole volume's line runs over every vertical sample, the part's over those of the box.
    const std::vector<float> va = volume::sampleSection(part.shownVolume(), sa);
    const std::vector<float> vb = volume::sampleSection(whole.shownVolume(), sb);
    const SurveyFrame& pf = part.frame();
    const SurveyFrame& wf = whole.frame();
    const int vertical = pf.verticalDataAxis();
    const double firstRow =
        wf.indexOf(SliceAxis::TimeSlice, pf.surveyValueOf(SliceAxis::TimeSlice, 0.0));
    std::size_t compared = 0;
    for (std::int64_t c = 0; c < sa.columnCount(); ++c) {
        for (std::int64_t r = 0; r < sa.rows; ++r) {
            // The rows of a random line follow the index axis: row r of the part is the whole's
            // row firstRow + r.
            const std::int64_t rw = r + std::llround(firstRow);
            ASSERT_EQ(sb.pointAt(c, static_cast<double>(rw))[static_cast<std::size_t>(vertical)],
                      static_cast<double>(rw));
            const float x = va[static_cast<std::size_t>(c * sa.rows + r)];
            const float y = vb[static_cast<std::size_t>(c * sb.rows + rw)];
            if (std::isnan(y)) {
                EXPECT_TRUE(std::isnan(x)) << "column " << c << ", row " << r;
            } else {
                EXPECT_NEAR(x, y, 1e-5 * (1.0 + std::abs(y))) << "column " << c << ", row " << r;
            }
            ++compared;
        }
    }
    EXPECT_GT(compared, 0u);
}

Scene::Options sceneOptions() {
    Scene::Options o;
    o.threeSlices = true;  // through the middle of the part
    o.threads = 2;
    return o;
}

TEST(ExtractedWorkArea, ASeismicPartShowsTheSourcesSamplesAtTheSameLineNumbers) {
    test::TempDir dir;
    writeSeismicSource(dir / "s.sgy", dir / "wa");
    OpenWorkArea source = volume::openWorkArea((dir / "wa").string());
    ExtractRanges ranges;
    ranges.inlines = Range{396, 390};
    ranges.crosslines = Range{1006, 1021};
    ranges.times = Range{110, 150};
    const ExtractBox box = volume::extractBox(source.manifest, ranges);
    volume::extractToWorkArea(source, box, (dir / "part").string());

    OpenWorkArea part = volume::openWorkArea((dir / "part").string());
    EXPECT_EQ(part.manifest.inlines.first, 396);
    EXPECT_EQ(part.manifest.inlines.step, kInlineStep);
    EXPECT_EQ(part.manifest.crosslines.first, 1006);
    EXPECT_DOUBLE_EQ(part.manifest.samples.firstMs, 110.0);
    // The missing trace (394, 1012) is missing in the part too.
    EXPECT_EQ(part.traceMask[static_cast<std::size_t>(1 * 6 + 2)], 0);

    Scene shown(std::move(part), sceneOptions());
    std::vector<SliceId> slices = shown.slices();
    ASSERT_EQ(slices.size(), 3u);
    slices.push_back(shown.addSliceAt(SliceAxis::InLine, 394));  // through the missing trace
    slices.push_back(shown.addSliceAt(SliceAxis::CrossLine, 1021));
    slices.push_back(shown.addSliceAt(SliceAxis::TimeSlice, 110));
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[3]), 394.0);
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[4]), 1021.0);
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[5]), 110.0);
    ASSERT_NO_FATAL_FAILURE(expectAxisSlicesSampleTheSource(shown, source, slices));

    // A random line in line numbers, nodes between lines, across the missing trace.
    Scene whole(std::move(source), sceneOptions());
    ASSERT_NO_FATAL_FAILURE(
        expectSameRandomLine(shown, whole, {{395.0, 1007.5}, {391.0, 1013.0}, {393.0, 1020.0}}));
}

TEST(ExtractedWorkArea, AKrigedPartShowsTheSourcesEstimateAndArraysAtTheSameCoordinates) {
    test::TempDir dir;
    writeKrigedSource(dir / "kriged");
    OpenWorkArea source = volume::openWorkArea((dir / "kriged").string());
    ExtractRanges ranges;
    ranges.x = Range{1100, 1500};
    ranges.y = Range{5100, 5250};
    ranges.z = Range{-870, -780};
    const ExtractBox box = volume::extractBox(source.manifest, ranges);
    volume::extractToWorkArea(source, box, (dir / "part").string());

    OpenWorkArea part = volume::openWorkArea((dir / "part").string());
    EXPECT_DOUBLE_EQ(part.manifest.grid[0].first, 1100.0);
    EXPECT_DOUBLE_EQ(part.manifest.grid[1].first, 5100.0);
    EXPECT_DOUBLE_EQ(part.manifest.grid[2].first, -870.0);
    Scene shown(std::move(part), sceneOptions());
    ASSERT_TRUE(shown.frame().kriged);
    std::vector<SliceId> slices = shown.slices();
    slices.push_back(shown.addSliceAt(SliceAxis::InLine, 1100));  // x: the nodes without estimate
    slices.push_back(shown.addSliceAt(SliceAxis::CrossLine, 5250));
    slices.push_back(shown.addSliceAt(SliceAxis::TimeSlice, -780));
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[3]), 1100.0);
    ASSERT_NO_FATAL_FAILURE(expectAxisSlicesSampleTheSource(shown, source, slices));

    // The variance came along: shown, its slices sample the source's variance.
    ASSERT_EQ(shown.arrayNames(), (std::vector<std::string>{"estimate", "variance"}));
    shown.showArray("variance");
    OpenWorkArea sourceVariance = source;  // the source's variance as its volume
    sourceVariance.volume = source.arrays.at(0).second;
    ASSERT_NO_FATAL_FAILURE(expectAxisSlicesSampleTheSource(shown, sourceVariance, slices));
    shown.showArray("estimate");

    Scene whole(std::move(source), sceneOptions());
    ASSERT_NO_FATAL_FAILURE(
        expectSameRandomLine(shown, whole, {{1150.0, 5125.0}, {1480.0, 5240.0}}));
}

// A work area of format 1, its .vti header in ms and line numbers, shows as it is: the scene
// places the samples from the manifest's axes, not from the header.
TEST(OldWorkArea, AVersion1WorkAreaShowsTheSameSlicesAsItsSource) {
    test::TempDir dir;
    writeSeismicSource(dir / "s.sgy", dir / "wa");
    fs::copy(dir / "wa", dir / "old", fs::copy_options::recursive);
    test::downgradeToVersion1(dir / "old");
    const OpenWorkArea source = volume::openWorkArea((dir / "wa").string());
    OpenWorkArea old = volume::openWorkArea((dir / "old").string());
    ASSERT_EQ(old.manifest.formatVersion, 1);
    Scene shown(std::move(old), sceneOptions());
    std::vector<SliceId> slices = shown.slices();
    ASSERT_EQ(slices.size(), 3u);
    slices.push_back(shown.addSliceAt(SliceAxis::InLine, 394));  // through the missing trace
    slices.push_back(shown.addSliceAt(SliceAxis::CrossLine, 1021));
    slices.push_back(shown.addSliceAt(SliceAxis::TimeSlice, 130));
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[3]), 394.0);
    EXPECT_DOUBLE_EQ(shown.slicePosition(slices[5]), 130.0);
    ASSERT_NO_FATAL_FAILURE(expectAxisSlicesSampleTheSource(shown, source, slices));
}

}  // namespace
}  // namespace seisview::scene
