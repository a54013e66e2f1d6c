// seisview's section sampler (include/seisview/volume/Section.h) against vtkImageReslice, the
// reslicer behind vtkImagePlaneWidget and vtkImageResliceMapper, on the sections a slice shows in
// the window: an inline, a crossline and a time slice (axisSection), an oblique plane through the
// middle (planeSection) and a random line of 3 nodes (randomLineSection), each then sampled by
// sampleSection, as the scene does whenever a slice moves.
//
// The volume is a synthetic float cube in memory, SEISVIEW_BENCH_SIZE samples on each axis
// (default 256), index space isotropic (metric 1, 1, 1; VTK's spacing 1). With
// SEISVIEW_BENCH_WORKAREA=FOLDER the same sections are also taken from that work area's
// memory-mapped volume (names prefixed "mapped/"; bench/run_section_bench.sh makes one).
//
// vtkImageReslice samples exactly the same points: its reslice axes are the section's row and
// column directions (output x down a column, as the section's rows are stored; output y across
// the columns), its output origin the first column's first row, its spacing the section's steps,
// its output extent the section's rows and columns, SetOutputDimensionality(2). The random line
// is one reslice per segment (each a vertical plane), its columns those of randomLineSection.
// Each configuration runs once before timing and its samples are compared with seisview's:
// every sample seisview finds inside the volume must agree (exactly for axis slices, to 1e-5
// otherwise), or the bench exits with status 2.
//
// Peers, per section (all single-threaded unless "default" says otherwise):
//   vtk_nearest_1t   nearest-neighbour (axis slices only: for the others it is other work)
//   vtk_linear_1t    linear interpolation
//   vtk_linear_dflt  linear interpolation, VTK's default threading (as VTK leaves it: see the
//                    context lines vtk_enable_smp and vtk_threads)
// "1t" is SetEnableSMP(false) and SetNumberOfThreads(1): vtkImageReslice is a
// vtkThreadedImageAlgorithm, which with SMP off splits the output over NumberOfThreads
// vtkMultiThreader threads (the caller's being one of them), with SMP on over vtkSMPTools' pool.
// Each timed iteration is what a move costs: seisview builds the section and samples it;
// VTK's filter is marked modified and updated (the pipeline, allocation and the resampling).

#include <benchmark/benchmark.h>

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkThreadedImageAlgorithm.h>
#include <vtkVersion.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/volume/Section.h"
#include "seisview/volume/Volume.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace {

namespace volume = seisview::volume;
using Vec = std::array<double, 3>;

const volume::IndexMetric kMetric{1.0, 1.0, 1.0};

// One vtkImageReslice's set-up: the plane through `origin` with output x along `xAxis`
// (spacing xStep) and output y along `yAxis` (spacing yStep), output indices `extent`.
struct ReslicePiece {
    Vec origin{};
    Vec xAxis{};
    Vec yAxis{};
    double xStep = 1.0;
    double yStep = 1.0;
    std::array<int, 4> extent{};  // x0, x1, y0, y1
};

struct SectionCase {
    std::string name;
    bool axisAligned = false;
    std::function<volume::Section(const volume::Dims&)> make;
    std::vector<ReslicePiece> pieces;  // filled from the section
};

Vec cross(const Vec& a, const Vec& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec& a) {
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}
Vec unit(const Vec& a) {
    const double l = norm(a);
    return {a[0] / l, a[1] / l, a[2] / l};
}

volume::Volume syntheticVolume(std::int64_t n) {
    const volume::Dims dims{n, n, n};
    std::vector<float> samples(dims.count());
    std::uint32_t state = 12345u;
    std::size_t at = 0;
    for (std::int64_t il = 0; il < n; ++il) {
        for (std::int64_t xl = 0; xl < n; ++xl) {
            const double dip = 6.0 * std::sin(0.031 * static_cast<double>(xl)) +
                               4.0 * std::cos(0.023 * static_cast<double>(il));
            for (std::int64_t s = 0; s < n; ++s) {
                state = state * 1664525u + 1013904223u;
                const double noise = static_cast<double>(state >> 8) / 16777216.0 - 0.5;
                samples[at++] = static_cast<float>(std::sin(0.21 * (static_cast<double>(s) + dip)) *
                                                       (1.0 + 0.002 * static_cast<double>(il)) +
                                                   0.05 * noise);
            }
        }
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

vtkSmartPointer<vtkImageData> imageOf(const volume::Volume& v) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    const volume::Dims& d = v.dims();
    // Samples fastest, then crosslines, then inlines: VTK's x, y, z. Index space as physical
    // space (spacing 1, origin 0). No copy (save = 1): the volume outlives the image.
    image->SetDimensions(static_cast<int>(d.samples), static_cast<int>(d.crosslines),
                         static_cast<int>(d.inlines));
    image->SetSpacing(1.0, 1.0, 1.0);
    image->SetOrigin(0.0, 0.0, 0.0);
    vtkNew<vtkFloatArray> scalars;
    scalars->SetNumberOfComponents(1);
    scalars->SetArray(const_cast<float*>(v.data()), static_cast<vtkIdType>(d.count()), 1);
    scalars->SetName("amplitude");
    image->GetPointData()->SetScalars(scalars);
    return image;
}

// A plane section (axis or oblique) as one reslice: rows along x, columns along y.
std::vector<ReslicePiece> planePieces(const volume::Section& s) {
    ReslicePiece p;
    p.origin = s.columns.front();
    p.xStep = norm(s.down);
    p.xAxis = unit(s.down);
    if (s.columnCount() > 1) {
        const Vec a = s.columns[1];
        const Vec b = s.columns[0];
        const Vec across{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
        p.yStep = norm(across);
        p.yAxis = unit(across);
    } else {
        p.yAxis = unit(cross(p.xAxis, Vec{0.3, 0.5, 0.7}));
    }
    p.extent = {0, static_cast<int>(s.rows - 1), 0, static_cast<int>(s.columnCount() - 1)};
    return {p};
}

// A random line as one vertical reslice per segment, columns where randomLineSection puts them
// (steps = ceil(largest index step), the first segment from its node, the others after it).
std::vector<ReslicePiece> randomLinePieces(const volume::Section& s,
                                           const std::vector<volume::IndexPoint>& nodes) {
    std::vector<ReslicePiece> pieces;
    for (std::size_t k = 1; k < nodes.size(); ++k) {
        Vec from = nodes[k - 1];
        Vec to = nodes[k];
        from[0] = 0.0;
        to[0] = 0.0;
        const Vec d{0.0, to[1] - from[1], to[2] - from[2]};
        const auto steps =
            static_cast<int>(std::ceil(std::max(std::abs(d[1]), std::abs(d[2])) - 1e-9));
        ReslicePiece p;
        p.origin = from;
        p.xAxis = {1.0, 0.0, 0.0};
        p.xStep = 1.0;
        p.yAxis = unit(d);
        p.yStep = norm(d) / static_cast<double>(steps);
        p.extent = {0, static_cast<int>(s.rows - 1), k == 1 ? 0 : 1, steps};
        pieces.push_back(p);
    }
    return pieces;
}

std::vector<SectionCase> makeCases(const volume::Dims& dims) {
    const auto crosslines = static_cast<double>(dims.crosslines);
    const auto inlines = static_cast<double>(dims.inlines);
    std::vector<SectionCase> cases;
    // As SurveyFrame::axisSection takes them for a usual survey (time down, inlines along x,
    // crosslines along y): an inline's columns along the crosslines, rows down the samples; a
    // crossline's along the inlines; a time slice's columns along the inlines, rows from the
    // highest crossline down (downReversed).
    cases.push_back({"inline",
                     true,
                     [](const volume::Dims& d) {
                         return volume::axisSection(d, kMetric, 2, d.inlines / 2, 1, 0, false);
                     },
                     {}});
    cases.push_back({"crossline",
                     true,
                     [](const volume::Dims& d) {
                         return volume::axisSection(d, kMetric, 1, d.crosslines / 2, 2, 0, false);
                     },
                     {}});
    cases.push_back({"time_slice",
                     true,
                     [](const volume::Dims& d) {
                         return volume::axisSection(d, kMetric, 0, d.samples / 2, 2, 1, true);
                     },
                     {}});
    // Through the middle, the normal 25 degrees out of the horizontal and, on the map, 30 degrees
    // from the inline axis; rows down the time axis where they can be (SurveyFrame's hints).
    cases.push_back(
        {"oblique",
         false,
         [](const volume::Dims& d) {
             const volume::PlaneAxes axes = volume::planeAxes({0.42, 0.45, 0.79}, {1.0, 0.0, 0.0},
                                                              {0.0, -1.0, 0.0}, {0.0, 1.0, 0.0});
             const volume::IndexPoint middle{0.5 * static_cast<double>(d.samples - 1),
                                             0.5 * static_cast<double>(d.crosslines - 1),
                                             0.5 * static_cast<double>(d.inlines - 1)};
             return volume::planeSection(d, kMetric, middle, axes);
         },
         {}});
    // Three nodes across the survey, off the traces (as clicked on a map): (sample, crossline,
    // inline) index points, the sample ignored.
    const std::vector<volume::IndexPoint> nodes{{0.0, 0.08 * crosslines, 0.05 * inlines + 0.3},
                                                {0.0, 0.55 * crosslines + 0.4, 0.78 * inlines},
                                                {0.0, 0.94 * crosslines, 0.12 * inlines}};
    cases.push_back(
        {"random_line",
         false,
         [nodes](const volume::Dims& d) { return volume::randomLineSection(d, kMetric, 0, nodes); },
         {}});
    for (SectionCase& c : cases) {
        const volume::Section s = c.make(dims);
        c.pieces = c.name == "random_line" ? randomLinePieces(s, nodes) : planePieces(s);
    }
    return cases;
}

enum class Interp { Nearest, Linear };
enum class Threads { One, Default };

vtkSmartPointer<vtkImageReslice> makeReslice(vtkImageData* image, const ReslicePiece& p,
                                             Interp interp, Threads threads) {
    auto reslice = vtkSmartPointer<vtkImageReslice>::New();
    reslice->SetInputData(image);
    vtkNew<vtkMatrix4x4> axes;
    const Vec z = cross(p.xAxis, p.yAxis);
    for (int r = 0; r < 3; ++r) {
        const auto i = static_cast<std::size_t>(r);
        axes->SetElement(r, 0, p.xAxis[i]);
        axes->SetElement(r, 1, p.yAxis[i]);
        axes->SetElement(r, 2, z[i]);
        axes->SetElement(r, 3, p.origin[i]);
    }
    reslice->SetResliceAxes(axes);
    reslice->SetOutputDimensionality(2);
    reslice->SetOutputSpacing(p.xStep, p.yStep, 1.0);
    reslice->SetOutputOrigin(0.0, 0.0, 0.0);
    reslice->SetOutputExtent(p.extent[0], p.extent[1], p.extent[2], p.extent[3], 0, 0);
    reslice->SetBackgroundLevel(std::numeric_limits<double>::quiet_NaN());
    if (interp == Interp::Nearest) {
        reslice->SetInterpolationModeToNearestNeighbor();
    } else {
        reslice->SetInterpolationModeToLinear();
    }
    if (threads == Threads::One) {
        reslice->SetEnableSMP(false);
        reslice->SetNumberOfThreads(1);
    }
    return reslice;
}

struct Peer {
    std::string name;
    Interp interp;
    Threads threads;
};

// Samples of all the pieces, in the section's order (column after column).
std::vector<float> resliced(const std::vector<vtkSmartPointer<vtkImageReslice>>& filters) {
    std::vector<float> out;
    for (const auto& f : filters) {
        f->Modified();
        f->Update();
        auto* a = vtkFloatArray::SafeDownCast(f->GetOutput()->GetPointData()->GetScalars());
        if (a == nullptr) {
            throw std::runtime_error("vtkImageReslice gave no float scalars");
        }
        out.insert(out.end(), a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfTuples());
    }
    return out;
}

// Aborts unless VTK's samples are seisview's wherever seisview finds the point inside the volume:
// equal, or for interpolated sections within 1e-5 of the volume's largest magnitude (`scale`;
// VTK interpolates floats in single precision, seisview in double).
void checkAgreement(const std::string& label, const volume::Section& s,
                    const std::vector<float>& ours, const std::vector<float>& theirs, bool exact,
                    double scale) {
    if (ours.size() != theirs.size()) {
        std::fprintf(stderr, "section_bench: %s: %zu samples from seisview, %zu from VTK\n",
                     label.c_str(), ours.size(), theirs.size());
        std::exit(2);
    }
    std::size_t compared = 0;
    std::size_t edge = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < ours.size(); ++i) {
        if (!std::isfinite(ours[i])) {
            ++edge;  // outside: NaN here, VTK's background or its half-voxel border there
            continue;
        }
        ++compared;
        const double diff = std::isfinite(theirs[i])
                                ? std::abs(static_cast<double>(ours[i]) - theirs[i])
                                : std::numeric_limits<double>::infinity();
        worst = std::max(worst, diff);
        const double allowed = exact ? 0.0 : 1e-5 * scale;
        if (!(diff <= allowed)) {
            const auto column = static_cast<std::int64_t>(i) / s.rows;
            const auto row = static_cast<std::int64_t>(i) % s.rows;
            const volume::IndexPoint p = s.pointAt(column, static_cast<double>(row));
            std::fprintf(stderr,
                         "section_bench: %s: sample %zu (column %lld, row %lld, index point "
                         "%.6f %.6f %.6f): seisview %.9g, VTK %.9g\n",
                         label.c_str(), i, static_cast<long long>(column),
                         static_cast<long long>(row), p[0], p[1], p[2],
                         static_cast<double>(ours[i]), static_cast<double>(theirs[i]));
            std::exit(2);
        }
    }
    if (compared < ours.size() / 4) {
        std::fprintf(stderr, "section_bench: %s: only %zu of %zu samples inside\n", label.c_str(),
                     compared, ours.size());
        std::exit(2);
    }
    std::fprintf(stderr,
                 "section_bench: %-28s agrees: %zu samples, %zu compared, %zu outside, largest "
                 "difference %.3g (%.2g of the largest sample)\n",
                 label.c_str(), ours.size(), compared, edge, worst,
                 worst / std::max(scale, 1e-300));
}

struct Source {
    std::string prefix;
    volume::Volume volume;
    vtkSmartPointer<vtkImageData> image;
    double largest = 0.0;  // the largest finite magnitude of a sample
};

double largestMagnitude(const volume::Volume& v) {
    double largest = 0.0;
    const float* data = v.data();
    for (std::uint64_t i = 0; i < v.dims().count(); ++i) {
        if (std::isfinite(data[i])) {
            largest = std::max(largest, std::abs(static_cast<double>(data[i])));
        }
    }
    return largest;
}

void setCounters(benchmark::State& state, std::size_t samples) {
    state.counters["samples"] = static_cast<double>(samples);
    state.counters["samples_per_second"] = benchmark::Counter(
        static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}

void registerSource(const std::shared_ptr<Source>& src) {
    const std::vector<SectionCase> cases = makeCases(src->volume.dims());
    for (const SectionCase& c : cases) {
        const volume::Section section = c.make(src->volume.dims());
        const std::vector<float> ours = volume::sampleSection(src->volume, section);
        const std::size_t samples = ours.size();
        std::vector<Peer> peers;
        if (c.axisAligned) {
            peers.push_back({"vtk_nearest_1t", Interp::Nearest, Threads::One});
        }
        peers.push_back({"vtk_linear_1t", Interp::Linear, Threads::One});
        peers.push_back({"vtk_linear_dflt", Interp::Linear, Threads::Default});

        benchmark::RegisterBenchmark((src->prefix + "seisview/" + c.name).c_str(),
                                     [src, make = c.make, samples](benchmark::State& state) {
                                         for (auto _ : state) {
                                             const volume::Section s = make(src->volume.dims());
                                             std::vector<float> v =
                                                 volume::sampleSection(src->volume, s);
                                             benchmark::DoNotOptimize(v.data());
                                             benchmark::ClobberMemory();
                                         }
                                         setCounters(state, samples);
                                     })
            ->Unit(benchmark::kMicrosecond);

        for (const Peer& peer : peers) {
            auto filters = std::make_shared<std::vector<vtkSmartPointer<vtkImageReslice>>>();
            for (const ReslicePiece& p : c.pieces) {
                filters->push_back(makeReslice(src->image, p, peer.interp, peer.threads));
            }
            const std::string label = src->prefix + peer.name + "/" + c.name;
            checkAgreement(label, section, ours, resliced(*filters), c.axisAligned, src->largest);
            benchmark::RegisterBenchmark(label.c_str(), [filters,
                                                         samples](benchmark::State& state) {
                for (auto _ : state) {
                    for (const auto& f : *filters) {
                        f->Modified();
                        f->Update();
                        benchmark::DoNotOptimize(f->GetOutput()->GetScalarPointer());
                    }
                    benchmark::ClobberMemory();
                }
                setCounters(state, samples);
            })->Unit(benchmark::kMicrosecond);
        }
        benchmark::AddCustomContext(src->prefix + "samples/" + c.name,
                                    std::to_string(samples) + " (" +
                                        std::to_string(section.columnCount()) + " columns x " +
                                        std::to_string(section.rows) + " rows)");
    }
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const char* sizeEnv = std::getenv("SEISVIEW_BENCH_SIZE");
        const std::int64_t n = sizeEnv != nullptr && *sizeEnv ? std::atoll(sizeEnv) : 256;
        if (n < 8 || n > 1024) {
            std::fprintf(stderr, "section_bench: SEISVIEW_BENCH_SIZE must be 8..1024\n");
            return 1;
        }
        {
            vtkNew<vtkImageReslice> probe;
            benchmark::AddCustomContext("vtk_version", vtkVersion::GetVTKVersion());
            benchmark::AddCustomContext("vtk_enable_smp",
                                        probe->GetEnableSMP() ? "on (default)" : "off (default)");
            benchmark::AddCustomContext("vtk_threads", std::to_string(probe->GetNumberOfThreads()) +
                                                           " (default NumberOfThreads)");
        }
        auto memory = std::make_shared<Source>();
        memory->volume = syntheticVolume(n);
        memory->image = imageOf(memory->volume);
        memory->largest = largestMagnitude(memory->volume);
        benchmark::AddCustomContext("volume", std::to_string(n) + "^3 float32 in memory");
        registerSource(memory);

        if (const char* wa = std::getenv("SEISVIEW_BENCH_WORKAREA"); wa != nullptr && *wa) {
            auto mapped = std::make_shared<Source>();
            mapped->prefix = "mapped/";
            mapped->volume = volume::openWorkArea(wa).volume;
            mapped->image = imageOf(mapped->volume);
            mapped->largest = largestMagnitude(mapped->volume);
            const volume::Dims& d = mapped->volume.dims();
            benchmark::AddCustomContext("mapped_volume",
                                        std::string(wa) + ": " + std::to_string(d.samples) + " x " +
                                            std::to_string(d.crosslines) + " x " +
                                            std::to_string(d.inlines) + " float32, memory-mapped");
            registerSource(mapped);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "section_bench: %s\n", e.what());
        return 1;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
