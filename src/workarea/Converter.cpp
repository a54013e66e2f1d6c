#include "seisview/workarea/Converter.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <thread>
#include <utility>

#include "seisview/segy/Error.h"
#include "seisview/segy/HeaderFields.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"
#include "seisview/workarea/Workers.h"

namespace seisview::workarea {
namespace fs = std::filesystem;
namespace {

LineAxis toAxis(const segy::LineAxis& a) {
    return {a.first, a.last, a.step, a.count};
}

// Per-thread sums, merged at the end.
struct Tally {
    AmplitudeTally amplitudes;
    segy::DecodeStats decode;
    // Least squares of CDP X and Y against (1, inline index, crossline index).
    double normal[3][3] = {};
    double rightX[3] = {};
    double rightY[3] = {};
    double sumXX = 0.0;
    double sumYY = 0.0;
    std::uint64_t located = 0;

    void add(const Tally& o) {
        amplitudes.merge(o.amplitudes);
        decode += o.decode;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                normal[r][c] += o.normal[r][c];
            }
            rightX[r] += o.rightX[r];
            rightY[r] += o.rightY[r];
        }
        sumXX += o.sumXX;
        sumYY += o.sumYY;
        located += o.located;
    }
};

double applyScalar(std::int64_t value, std::int64_t scalar) {
    if (scalar > 0) {
        return static_cast<double>(value) * static_cast<double>(scalar);
    }
    if (scalar < 0) {
        return static_cast<double>(value) / static_cast<double>(-scalar);
    }
    return static_cast<double>(value);
}

// Solves the 3x3 normal equations; an axis with a single line has no slope, so its row and column
// drop out (the coefficient stays 0).
std::array<double, 3> solveNormal(const double a[3][3], const double b[3]) {
    std::array<bool, 3> use = {true,
                               a[1][1] * a[0][0] - a[0][1] * a[0][1] > 1e-9 * a[0][0] * a[0][0],
                               a[2][2] * a[0][0] - a[0][2] * a[0][2] > 1e-9 * a[0][0] * a[0][0]};
    double m[3][4] = {};
    int index[3];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
        if (use[i]) {
            index[n++] = i;
        }
    }
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) {
            m[r][c] = a[index[r]][index[c]];
        }
        m[r][n] = b[index[r]];
    }
    for (int col = 0; col < n; ++col) {  // Gauss-Jordan with partial pivoting
        int pivot = col;
        for (int r = col + 1; r < n; ++r) {
            if (std::fabs(m[r][col]) > std::fabs(m[pivot][col])) {
                pivot = r;
            }
        }
        std::swap(m[col], m[pivot]);
        for (int r = 0; r < n; ++r) {
            if (r != col && m[col][col] != 0.0) {
                const double f = m[r][col] / m[col][col];
                for (int c = col; c <= n; ++c) {
                    m[r][c] -= f * m[col][c];
                }
            }
        }
    }
    std::array<double, 3> x = {0.0, 0.0, 0.0};
    for (int r = 0; r < n; ++r) {
        x[index[r]] = m[r][r] != 0.0 ? m[r][n] / m[r][r] : 0.0;
    }
    return x;
}

struct TraceCoordinates {
    double x;
    double y;
};

// CDP X/Y of a trace with the coordinate scalar applied, relative to `origin` (so that the
// least-squares sums keep their precision).
TraceCoordinates traceCoordinates(const segy::SegyFile& file, std::int64_t trace,
                                  const TraceCoordinates& origin) {
    const std::int64_t scalar = file.traceField(trace, segy::tracebyte::kCoordinateScalar, 2);
    return {applyScalar(file.traceField(trace, segy::tracebyte::kCdpX, 4), scalar) - origin.x,
            applyScalar(file.traceField(trace, segy::tracebyte::kCdpY, 4), scalar) - origin.y};
}

std::optional<Coordinates> fitCoordinates(const Tally& t, const segy::Geometry& g,
                                          const TraceCoordinates& origin) {
    if (t.located == 0) {
        return std::nullopt;
    }
    const auto cx = solveNormal(t.normal, t.rightX);
    const auto cy = solveNormal(t.normal, t.rightY);
    Coordinates c;
    const std::int64_t lastI = g.inlines->count - 1;
    const std::int64_t lastJ = g.crosslines->count - 1;
    const std::array<std::pair<std::int64_t, std::int64_t>, 4> corners = {
        std::pair{std::int64_t{0}, std::int64_t{0}}, {0, lastJ}, {lastI, lastJ}, {lastI, 0}};
    const auto fitted = [&](double i, double j) {
        return TraceCoordinates{cx[0] + cx[1] * i + cx[2] * j, cy[0] + cy[1] * i + cy[2] * j};
    };
    for (std::size_t k = 0; k < 4; ++k) {
        const auto [i, j] = corners[k];
        const TraceCoordinates p = fitted(static_cast<double>(i), static_cast<double>(j));
        c.corners[k] = {g.inlines->lineAt(i), g.crosslines->lineAt(j), p.x + origin.x,
                        p.y + origin.y};
    }
    c.inlineSpacing = std::hypot(cx[1], cy[1]);
    c.crosslineSpacing = std::hypot(cx[2], cy[2]);
    const double rotation = std::atan2(cx[2], cy[2]) * 180.0 / 3.14159265358979323846;
    c.rotationDeg = rotation < 0.0 ? rotation + 360.0 : rotation;
    // How far the traces lie from the fitted grid: sum |r|^2 = sum x^2 - 2 c.b + c.N.c (the sums
    // are of coordinates relative to the first trace, so nothing cancels catastrophically).
    const auto residual = [&](const std::array<double, 3>& coef, const double* right,
                              double sumSq) {
        double fit = 0.0;
        for (int r = 0; r < 3; ++r) {
            fit -= 2.0 * coef[r] * right[r];
            for (int col = 0; col < 3; ++col) {
                fit += coef[r] * t.normal[r][col] * coef[col];
            }
        }
        return sumSq + fit;
    };
    const double squares =
        std::max(0.0, residual(cx, t.rightX, t.sumXX) + residual(cy, t.rightY, t.sumYY));
    c.fitResidual = std::sqrt(squares / static_cast<double>(t.located));
    return c;
}

// The workers decode while this thread reports progress every 100 ms; false when cancelled.
template <typename Work>
bool runParallel(unsigned threads, Work work, const std::atomic<std::int64_t>& done,
                 std::int64_t total, std::atomic<bool>& stop, const ConvertCallback& progress,
                 std::uint64_t bytesPerUnit, std::chrono::steady_clock::time_point start) {
    const auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    if (progress && !progress({0.0, 0, seconds()})) {
        return false;  // cancelled before any work
    }
    std::function<bool()> poll;
    if (progress) {
        poll = [&] {
            const std::int64_t finished = done.load();
            ConvertProgress report;
            report.fraction = total > 0 ? static_cast<double>(finished) / total : 1.0;
            report.bytesRead = static_cast<std::uint64_t>(finished) * bytesPerUnit;
            report.seconds = seconds();
            return progress(report);
        };
    }
    return runWorkers(threads, work, stop, poll);
}

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Reads every trace header, reported (and cancellable) every 100 ms at most.
segy::Geometry scanGeometry(const segy::SegyFile& file, const std::string& target,
                            const ConvertOptions& options, const ConvertCallback& progress,
                            Clock::time_point start) {
    auto lastReport = start - std::chrono::seconds(1);
    const auto scanProgress = [&](double) {
        const auto now = Clock::now();
        if (!progress || now - lastReport < std::chrono::milliseconds(100)) {
            return true;
        }
        lastReport = now;
        return progress({0.0, 0, std::chrono::duration<double>(now - start).count(), true});
    };
    try {
        return segy::inferGeometry(file, options.keys, scanProgress);
    } catch (const segy::ScanCancelled&) {
        throw ConversionCancelled(fs::absolute(target).string(), "conversion cancelled");
    }
}

// A work area holds a 3-D post-stack survey, nothing else.
void refuseUnsuitable(const segy::Geometry& geometry, const std::string& source,
                      const ConvertOptions& options) {
    if (!geometry.structured()) {
        throw WorkAreaError(source, "is unstructured: " + geometry.unstructuredReason +
                                        ". A work area holds a 3-D post-stack survey");
    }
    if (geometry.prestack()) {
        throw WorkAreaError(source, "is pre-stack: " + std::to_string(geometry.offsets) +
                                        " offsets per inline/crossline (offset at byte " +
                                        std::to_string(options.keys.offsetByte) +
                                        "). A work area holds a post-stack volume");
    }
}

// Samples fastest, then crosslines, then inlines. Where the traces lie is known only once they
// are read: the header is written placed at the origin, and replaced (it keeps its size) then.
VtiLayout volumeLayout(const segy::SegyFile& file, const segy::Geometry& geometry,
                       const VolumePlacement& placement = {}) {
    return vtiLayout({file.samplesPerTrace(), geometry.crosslines->count, geometry.inlines->count},
                     placement, "amplitude");
}

// CDP X/Y's unit from the binary header's measurement system (byte 3255).
std::string mapUnit(const segy::SegyFile& file) {
    const std::int64_t system =
        file.binaryField({"measurement_system", 3255, segy::FieldType::Int16, ""}).i;
    return system == 1 ? "m" : system == 2 ? "ft" : "";
}

// What the pass over the traces found besides the samples.
struct Decoded {
    Tally total;
    std::vector<std::uint8_t> mask;  // per position, crossline fastest: 1 where a trace was
    std::optional<Coordinates> coordinates;
};

// Workers take chunks of traces in file order (the source is read front to back, whatever its
// sorting), decode them into their own buffer and write each run of traces that are neighbours
// in the volume at once. Missing positions stay zero (the file is reserved zeroed). Returns
// false when the callback cancelled.
bool decodeTraces(const segy::SegyFile& file, const segy::Geometry& geometry,
                  const ConvertOptions& options, const ConvertCallback& progress,
                  Clock::time_point start, WorkAreaWriter::VolumeFile& volume, Decoded& decoded) {
    const std::int64_t ns = file.samplesPerTrace();
    const std::int64_t nxl = geometry.crosslines->count;
    const std::int64_t cells = nxl * geometry.inlines->count;
    std::vector<std::int64_t> cellOfTrace(static_cast<std::size_t>(file.traceCount()), -1);
    for (std::int64_t cell = 0; cell < cells; ++cell) {
        if (geometry.traceIndexGrid[cell] >= 0) {
            cellOfTrace[geometry.traceIndexGrid[cell]] = cell;  // duplicates stay -1: dropped
        }
    }
    const std::int64_t traces = file.traceCount();
    const std::int64_t tracesPerChunk =
        std::clamp<std::int64_t>((std::int64_t{4} << 20) / (ns * 4), 1, 64);
    const std::int64_t chunks = (traces + tracesPerChunk - 1) / tracesPerChunk;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned threads = static_cast<unsigned>(
        std::clamp<std::int64_t>(options.threads != 0 ? options.threads : cores, 1,
                                 std::min<std::int64_t>(4 * cores, chunks)));
    decoded.mask.assign(static_cast<std::size_t>(cells), 0);
    std::vector<Tally> tallies(threads);
    std::atomic<std::int64_t> nextTrace{0};
    std::atomic<std::int64_t> doneTraces{0};
    std::atomic<bool> stop{false};
    file.map().adviseSequential();
    const TraceCoordinates origin = traceCoordinates(file, 0, {0.0, 0.0});
    const auto decodeWork = [&](unsigned worker) {
        Tally& t = tallies[worker];
        std::vector<float> chunk(static_cast<std::size_t>(tracesPerChunk * ns));
        const auto writeRun = [&](std::int64_t firstSlot, std::int64_t slots, std::int64_t cell) {
            volume.write(static_cast<std::uint64_t>(cell * ns), chunk.data() + firstSlot * ns,
                         static_cast<std::size_t>(slots * ns));
        };
        while (!stop.load(std::memory_order_relaxed)) {
            const std::int64_t first = nextTrace.fetch_add(tracesPerChunk);
            if (first >= traces) {
                break;
            }
            const std::int64_t last = std::min(traces, first + tracesPerChunk);
            std::int64_t runStart = -1;  // slot where the current run of neighbours starts
            for (std::int64_t trace = first; trace < last; ++trace) {
                const std::int64_t slot = trace - first;
                const std::int64_t cell = cellOfTrace[trace];
                if (runStart >= 0 && (cell < 0 || cell != cellOfTrace[first + slot - 1] + 1)) {
                    writeRun(runStart, slot - runStart, cellOfTrace[first + runStart]);
                    runStart = -1;
                }
                if (cell < 0) {
                    continue;
                }
                if (runStart < 0) {
                    runStart = slot;
                }
                float* out = chunk.data() + slot * ns;
                decoded.mask[cell] = 1;
                t.decode += file.readTrace(trace, out);
                t.amplitudes.add(out, static_cast<std::size_t>(ns));
                const auto [x, y] = traceCoordinates(file, trace, origin);
                if (x != -origin.x || y != -origin.y) {  // both 0: the trace has none
                    const double basis[3] = {1.0, static_cast<double>(cell / nxl),
                                             static_cast<double>(cell % nxl)};
                    for (int r = 0; r < 3; ++r) {
                        for (int c = 0; c < 3; ++c) {
                            t.normal[r][c] += basis[r] * basis[c];
                        }
                        t.rightX[r] += basis[r] * x;
                        t.rightY[r] += basis[r] * y;
                    }
                    t.sumXX += x * x;
                    t.sumYY += y * y;
                    ++t.located;
                }
            }
            if (runStart >= 0) {
                writeRun(runStart, last - first - runStart, cellOfTrace[first + runStart]);
            }
            doneTraces.fetch_add(last - first);
        }
    };
    if (!runParallel(threads, decodeWork, doneTraces, traces, stop, progress, file.traceStride(),
                     start)) {
        return false;
    }
    for (const Tally& t : tallies) {
        decoded.total.add(t);
    }
    decoded.coordinates = fitCoordinates(decoded.total, geometry, origin);
    return true;
}

Manifest makeManifest(const std::string& source, const segy::SegyFile& file,
                      const segy::Geometry& geometry, const ConvertOptions& options,
                      const VtiLayout& layout, const Decoded& decoded) {
    Manifest manifest;
    manifest.created = utcNow();
    std::error_code ignored;
    manifest.source.path = fs::absolute(source, ignored).lexically_normal().string();
    manifest.source.size = file.fileSize();
    manifest.source.modificationTimeNs = file.map().modificationTimeNs();
    manifest.source.inlineByte = options.keys.inlineByte;
    manifest.source.crosslineByte = options.keys.crosslineByte;
    manifest.source.offsetByte = options.keys.offsetByte;
    manifest.source.endian = segy::endianName(file.endian());
    manifest.source.format = static_cast<int>(file.format());
    manifest.source.endianOption = options.endianOption;
    manifest.source.formatOption = options.formatOption;
    manifest.volume.offset = layout.dataOffset;
    manifest.inlines = toAxis(*geometry.inlines);
    manifest.crosslines = toAxis(*geometry.crosslines);
    manifest.samples = {file.samplesPerTrace(), file.sampling().intervalUs, file.sampling().firstMs,
                        options.verticalUnit};
    manifest.coordinates = decoded.coordinates;
    if (manifest.coordinates) {
        manifest.coordinates->unit = mapUnit(file);
    }
    manifest.missingTraces = geometry.missing.size();
    manifest.duplicateTraces = geometry.duplicates.size();
    manifest.statistics = decoded.total.amplitudes.statistics();
    manifest.statistics.overflowed = decoded.total.decode.overflowed;
    return manifest;
}

// What the user should know about the survey as converted.
std::vector<std::string> conversionWarnings(const segy::Geometry& geometry,
                                            const Decoded& decoded) {
    std::vector<std::string> warnings;
    if (!geometry.duplicates.empty()) {
        const segy::DuplicateTrace& d = geometry.duplicates.front();
        warnings.push_back(std::to_string(geometry.duplicates.size()) +
                           " duplicate traces were left out, the first trace at each "
                           "position kept (the first duplicate: trace " +
                           std::to_string(d.trace) + ", inline " + std::to_string(d.inlineNumber) +
                           ", crossline " + std::to_string(d.crosslineNumber) + ")");
    }
    if (decoded.total.decode.overflowed > 0) {
        warnings.push_back(std::to_string(decoded.total.decode.overflowed) +
                           " samples were beyond float's range and are stored as +-3.4e38");
    }
    return warnings;
}

}  // namespace

static ConvertResult convert(const std::string& source, const std::string& target,
                             const ConvertOptions& options, const ConvertCallback& progress) {
    const auto start = Clock::now();
    if (options.verticalUnit != "ms" && options.verticalUnit != "m" &&
        options.verticalUnit != "ft") {
        throw WorkAreaError(
            source, "the vertical unit must be ms, m or ft, not \"" + options.verticalUnit + "\"");
    }
    const segy::SegyFile file(source, options.open);
    if (file.traceCount() == 0) {
        throw segy::SegyError(file.path(), "holds no traces after its headers",
                              file.firstTraceOffset());
    }
    const segy::Geometry geometry = scanGeometry(file, target, options, progress, start);
    refuseUnsuitable(geometry, source, options);

    const VtiLayout layout = volumeLayout(file, geometry);
    const auto cells = static_cast<std::uint64_t>(geometry.crosslines->count) *
                       static_cast<std::uint64_t>(geometry.inlines->count);
    WorkAreaWriter writer(target, options.overwrite, layout.fileSize() + cells + (1u << 20));
    WorkAreaWriter::VolumeFile& volume = writer.addVolume(kVolumeName, layout);
    Decoded decoded;
    if (!decodeTraces(file, geometry, options, progress, start, volume, decoded)) {
        throw ConversionCancelled(writer.targetPath(), "conversion cancelled");
    }
    // After the decoding, the remaining steps (statistics, flushing, the manifest) still take
    // seconds on a large survey: a cancel is honoured until the work area is renamed into place.
    const auto cancelIfAsked = [&] {
        if (progress && !progress({1.0, file.fileSize(), secondsSince(start)})) {
            throw ConversionCancelled(writer.targetPath(), "conversion cancelled");
        }
    };
    cancelIfAsked();
    Manifest manifest = makeManifest(source, file, geometry, options, layout, decoded);
    manifest.placement = volumePlacement(manifest);
    volume.replaceHeader(volumeLayout(file, geometry, *manifest.placement));
    cancelIfAsked();
    volume.flush();
    addAmplitudeHistogram(writer, decoded.total.amplitudes.histogram(), manifest.statistics);
    writer.addFile(kTraceMaskName, std::string(reinterpret_cast<const char*>(decoded.mask.data()),
                                               decoded.mask.size()));
    writer.addFile(kManifestName, toJson(manifest));
    cancelIfAsked();
    const std::vector<std::string> lateWarnings = writer.commit();

    ConvertResult result;
    result.path = writer.targetPath();
    result.manifest = manifest;
    result.warnings = file.warnings();
    result.warnings.insert(result.warnings.end(), lateWarnings.begin(), lateWarnings.end());
    const std::vector<std::string> warnings = conversionWarnings(geometry, decoded);
    result.warnings.insert(result.warnings.end(), warnings.begin(), warnings.end());
    result.seconds = secondsSince(start);
    if (progress) {
        progress({1.0, file.fileSize(), result.seconds});
    }
    return result;
}

ConvertResult convertToWorkArea(const std::string& source, const std::string& target,
                                const ConvertOptions& options, const ConvertCallback& progress) {
    try {
        return convert(source, target, options, progress);
    } catch (const std::bad_alloc&) {
        throw WorkAreaError(source, "not enough memory to convert this survey");
    }
}

}  // namespace seisview::workarea
