#include "seisview/volume/Extract.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/Writer.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/AtomicFile.h"
#include "seisview/workarea/SurveyMap.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::volume {
namespace fs = std::filesystem;
namespace {

using workarea::Manifest;
using workarea::WorkAreaKind;

bool isKriged(const Manifest& m) {
    return m.kind == WorkAreaKind::Kriged;
}

// A number as a user would write it: 1000, 0.5, 396.
std::string number(double value) {
    std::ostringstream text;
    text.precision(12);
    text << value;
    return text.str();
}

std::string absolute(const std::string& path) {
    std::error_code ignored;
    return fs::absolute(path, ignored).lexically_normal().string();
}

fs::path resolved(const std::string& path) {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(path, error), error);
    return error ? fs::path(absolute(path)) : canonical;
}

// Whether `path` is `folder` or lies under it.
bool isWithin(const fs::path& path, const fs::path& folder) {
    auto p = path.begin();
    for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
        if (f->empty()) {
            continue;  // a trailing separator
        }
        if (p == path.end() || *p != *f) {
            return false;
        }
    }
    return true;
}

// The source is never written: no output in the source work area, nor over its SEG-Y.
void refuseSourceAsTarget(const OpenWorkArea& source, const std::string& target) {
    const fs::path t = resolved(target);
    const fs::path folder = resolved(source.path);
    if (isWithin(t, folder)) {
        throw ExtractError(absolute(target) + ": is in the source work area " + folder.string() +
                           ", which an export never writes: choose another name");
    }
    if (!source.manifest.source.path.empty() && t == resolved(source.manifest.source.path)) {
        throw ExtractError(absolute(target) +
                           ": is the source the work area was made from: choose another name");
    }
}

// A file output: refused where something is in the way that the user did not say to replace.
void checkFileTarget(const OpenWorkArea& source, const std::string& target,
                     const ExtractOptions& options) {
    refuseSourceAsTarget(source, target);
    std::error_code error;
    const fs::file_status status = fs::status(target, error);
    if (fs::is_directory(status)) {
        throw ExtractError(absolute(target) + ": is a folder: choose a file name");
    }
    if (fs::exists(status) && !options.overwrite) {
        throw ExtractError(absolute(target) + ": exists: give --force to replace it");
    }
}

void checkBox(const OpenWorkArea& source, const ExtractBox& box) {
    const Dims& dims = source.volume.dims();
    if (!box.within(dims)) {
        std::ostringstream text;
        text << "the box";
        for (const IndexRange& r : box.axes) {
            text << " " << r.first << ".." << r.last;
        }
        text << " is not inside the volume of " << dims.samples << " x " << dims.crosslines << " x "
             << dims.inlines;
        throw ExtractError(source.path + ": " + text.str());
    }
}

void requireSeismic(const OpenWorkArea& source, const std::string& what) {
    if (isKriged(source.manifest)) {
        throw ExtractError(source.path +
                           ": is a kriged work area, a grid in map coordinates with "
                           "z up (elevation); " +
                           what +
                           " holds seismic traces in time. Export it as .vti or as a work area");
    }
}

// Calls the progress callback at most every 50 ms (and at the end); a false answer cancels.
class ProgressGate {
  public:
    ProgressGate(const ExtractProgress& progress, std::string target)
        : progress_(progress), target_(std::move(target)) {}
    void report(double fraction, bool force = false) {
        if (!progress_) {
            return;
        }
        const auto now = std::chrono::steady_clock::now();
        if (!force && started_ && now - last_ < std::chrono::milliseconds(50)) {
            return;
        }
        started_ = true;
        last_ = now;
        if (!progress_(std::clamp(fraction, 0.0, 1.0))) {
            throw ExtractCancelled(target_ + ": export cancelled");
        }
    }

  private:
    const ExtractProgress& progress_;
    std::string target_;
    bool started_ = false;
    std::chrono::steady_clock::time_point last_;
};

// ---------------------------------------------------------------------------------------------
// Ranges

struct AxisSpec {
    const char* option;  // "--inlines"
    const char* name;    // "inlines"
    double first;
    double step;
    std::int64_t count;
    std::string unit;   // appended to values in messages ("ms"); empty for lines
    bool whole;         // line numbers: whole numbers, matched exactly
    const char* owner;  // "survey" or "grid", in messages
};

std::string rangeText(const Range& r, const std::string& unit) {
    return number(r.from) + ":" + number(r.to) + (unit.empty() ? "" : " " + unit);
}

std::string axisText(const AxisSpec& a) {
    const double last = a.first + static_cast<double>(a.count - 1) * a.step;
    std::string text = number(std::min(a.first, last)) + " to " + number(std::max(a.first, last));
    if (a.count > 1) {
        text += " every " + number(std::abs(a.step));
    }
    return text + (a.unit.empty() ? "" : " " + a.unit);
}

IndexRange axisRange(const AxisSpec& a, const std::optional<Range>& range) {
    if (!range) {
        return {0, a.count - 1};
    }
    const double low = std::min(range->from, range->to);
    const double high = std::max(range->from, range->to);
    const std::string given = std::string(a.option) + " " + rangeText(*range, a.unit);
    if (!std::isfinite(low) || !std::isfinite(high)) {
        throw ExtractError(given + ": the ends must be finite numbers");
    }
    if (a.whole && (std::floor(low) != low || std::floor(high) != high)) {
        throw ExtractError(given + ": " + a.name + " are whole numbers");
    }
    const double last = a.first + static_cast<double>(a.count - 1) * a.step;
    const double tolerance = a.whole ? 0.0 : 1e-6 * std::abs(a.step);
    if (low < std::min(a.first, last) - tolerance || high > std::max(a.first, last) + tolerance) {
        throw ExtractError(given + " is outside the " + a.owner + "'s " + a.name + ", " +
                           axisText(a));
    }
    // The nodes first + i * step inside [low, high].
    double from = (low - tolerance - a.first) / a.step;
    double to = (high + tolerance - a.first) / a.step;
    if (a.step < 0.0) {
        std::swap(from, to);
    }
    const auto lastIndex = static_cast<double>(a.count - 1);
    const auto first = static_cast<std::int64_t>(std::clamp(std::ceil(from), 0.0, lastIndex));
    const auto lastInRange = static_cast<std::int64_t>(std::clamp(std::floor(to), 0.0, lastIndex));
    if (std::ceil(from) > lastIndex || std::floor(to) < 0.0 || first > lastInRange) {
        throw ExtractError(given + " holds none of the " + a.owner + "'s " + a.name + ", " +
                           axisText(a));
    }
    return {first, lastInRange};
}

double parseNumber(const std::string& option, const std::string& whole, std::string text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
        text.erase(text.begin());
    }
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
        text.pop_back();
    }
    char* end = nullptr;
    const double value = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
        throw std::invalid_argument(option + " " + whole + ": \"" + text + "\" is not a number");
    }
    return value;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::string::size_type start = 0;
    for (;;) {
        const auto at = text.find(separator, start);
        parts.push_back(text.substr(start, at == std::string::npos ? at : at - start));
        if (at == std::string::npos) {
            return parts;
        }
        start = at + 1;
    }
}

std::string lineNodeText(const LineNode& n) {
    return "(" + number(n.inlineNumber) + "," + number(n.crosslineNumber) + ")";
}

// ---------------------------------------------------------------------------------------------
// SEG-Y headers

// The sampling as SEG-Y's integer fields hold it.
struct SegySampling {
    int intervalUs = 0;
    std::int64_t delay = 0;       // trace byte 109: ms once the time scalar is applied
    std::int64_t timeScalar = 1;  // trace byte 215
    double firstMs = 0.0;
    std::vector<std::string> warnings;
};

// The first sample's time in microseconds, summed where whole numbers stay exact.
double firstTimeUs(const workarea::SampleAxis& s, std::int64_t firstSample) {
    return s.firstMs * 1000.0 + static_cast<double>(firstSample) * s.intervalUs;
}

SegySampling segySampling(const workarea::SampleAxis& s, std::int64_t firstSample,
                          const std::string& target) {
    SegySampling out;
    const double interval = std::nearbyint(s.intervalUs);
    if (std::abs(s.intervalUs - interval) > 1e-6 || interval < 1.0 || interval > 32767.0) {
        throw ExtractError(target + ": the sample interval " + number(s.intervalUs) +
                           " us is not a whole number of microseconds from 1 to 32767, which "
                           "SEG-Y's interval fields (bytes 3217 and 117) hold");
    }
    out.intervalUs = static_cast<int>(interval);
    const double us = firstTimeUs(s, firstSample);
    out.firstMs = us / 1000.0;
    const double whole = std::nearbyint(us);
    if (std::abs(us - whole) <= 1e-6 && std::abs(whole) <= 32767000.0) {
        // Whole milliseconds as they are (what segyio reads); a fraction of a millisecond with
        // the smallest time scalar that holds it exactly (SEG-Y's byte 215, which seisview
        // reads and segyio 1.8 ignores).
        const auto t = static_cast<std::int64_t>(whole);
        for (const std::int64_t scale : {1, 10, 100, 1000}) {
            if ((t * scale) % 1000 == 0 && std::abs(t * scale / 1000) <= 32767) {
                out.delay = t * scale / 1000;
                out.timeScalar = scale == 1 ? 1 : -scale;
                return out;
            }
        }
    }
    const double ms = std::nearbyint(us / 1000.0);
    if (std::abs(ms) > 32767.0) {
        throw ExtractError(target + ": the first sample time " + number(out.firstMs) +
                           " ms is beyond what the delay (trace byte 109) holds");
    }
    out.delay = static_cast<std::int64_t>(ms);
    out.warnings.push_back("the first sample time " + number(out.firstMs) +
                           " ms cannot be held exactly by the delay (trace byte 109 with the "
                           "time scalar at 215): written as " +
                           number(ms) + " ms");
    return out;
}

// 40 lines of 80 characters: "C 1 " and the text, long text carried on to the next lines.
class TextHeaderBuilder {
  public:
    void add(const std::string& text) {
        std::string clean;
        for (const char c : text) {
            const auto u = static_cast<unsigned char>(c);
            clean.push_back(u >= 0x20 && u < 0x7f ? c : '?');  // the header is ASCII (EBCDIC)
        }
        do {
            std::size_t take = std::min<std::size_t>(clean.size(), 76);
            if (take < clean.size()) {  // break at a space where there is one
                const auto space = clean.rfind(' ', take);
                if (space != std::string::npos && space > 40) {
                    take = space + 1;
                }
            }
            lines_.push_back(clean.substr(0, take));
            clean.erase(0, take);
        } while (!clean.empty());
    }
    std::string text() const {
        std::string header;
        for (int n = 1; n <= 40; ++n) {
            std::string body;
            if (n == 39) {
                body = "SEG Y REV1";
            } else if (n == 40) {
                body = "END TEXTUAL HEADER";
            } else if (static_cast<std::size_t>(n) <= lines_.size()) {
                body = lines_[static_cast<std::size_t>(n - 1)];
                if (n == 38 && lines_.size() > 38) {
                    body = "(MORE THAN FITS HERE)";
                }
            }
            std::string line =
                "C" + std::string(n < 10 ? " " : "") + std::to_string(n) + " " + body;
            line.resize(80, ' ');
            header += line;
        }
        return header;
    }

  private:
    std::vector<std::string> lines_;
};

std::string lineAxisText(const char* name, const workarea::LineAxis& axis, const IndexRange& r) {
    const std::int64_t first = axis.first + r.first * axis.step;
    const std::int64_t last = axis.first + r.last * axis.step;
    return std::string(name) + " " + std::to_string(first) + " TO " + std::to_string(last) +
           " STEP " + std::to_string(axis.step) + " (" + std::to_string(r.count()) + ")";
}

// What was extracted from what: the first lines of the textual header.
void describeSource(TextHeaderBuilder& h, const char* what, const OpenWorkArea& source) {
    h.add(std::string("SEISVIEW EXPORT: ") + what);
    h.add("FROM THE WORK AREA " + absolute(source.path));
    h.add("MADE FROM " + source.manifest.source.path);
    h.add("WRITTEN " + workarea::utcNow() + " BY SEISVIEW (SEIS EXPORT)");
}

// Where everything is: the lines after the ranges.
void describeLayout(TextHeaderBuilder& h, const OpenWorkArea& source, const SegySampling& s,
                    std::int64_t samples, const std::optional<workarea::SurveyMap>& map) {
    const Manifest& m = source.manifest;
    const double lastMs = s.firstMs + static_cast<double>(samples - 1) * s.intervalUs / 1000.0;
    h.add("TIMES " + number(s.firstMs) + " TO " + number(lastMs) + " " + m.samples.unit + ", " +
          std::to_string(samples) + " SAMPLES EVERY " + std::to_string(s.intervalUs) + " US");
    h.add("IEEE FLOATS (FORMAT 5), BIG-ENDIAN, SEG-Y REV 1, FIXED-LENGTH TRACES");
    h.add("TRACE HEADERS: INLINE 189, CROSSLINE 193 (4-BYTE INTEGERS)");
    h.add("CDP X 181, CDP Y 185 (4-BYTE INTEGERS), COORDINATE SCALAR 71 = -100");
    h.add("DELAY 109 (MS, TIME SCALAR AT 215), SAMPLES 115, INTERVAL 117 (US)");
    h.add("TRACE ID 29: 1 LIVE, 2 DEAD (ZERO SAMPLES WHERE THE SURVEY HAD NO TRACE)");
    h.add("TRACE SEQUENCE 1 AND 5, CDP 21: 1, 2, 3, ... IN FILE ORDER");
    if (map) {
        std::ostringstream residual;
        residual << std::fixed << std::setprecision(3) << m.coordinates->fitResidual;
        h.add("CDP X/Y FROM THE SURVEY'S AFFINE FIT OF ITS TRACES' COORDINATES");
        h.add("(RMS RESIDUAL " + residual.str() + ")");
    } else {
        h.add("THE SURVEY'S TRACES CARRIED NO MAP COORDINATES: CDP X/Y ARE 0");
    }
}

segy::WriterOptions writerOptions(std::int64_t samples, const SegySampling& s,
                                  const std::string& text) {
    segy::WriterOptions w;
    w.format = segy::SampleFormat::Ieee32;
    w.endian = segy::Endian::Big;
    w.samples = samples;
    w.intervalUs = s.intervalUs;
    w.textEncoding = segy::TextEncoding::Ebcdic;
    w.textHeader = text;
    w.binaryFields.push_back({3219, 2, s.intervalUs});  // the original recording's interval
    if (samples <= 65535) {
        w.binaryFields.push_back({3223, 2, samples});
    }
    return w;
}

std::int64_t int32Field(double value, const std::string& what, const std::string& target) {
    if (!(std::abs(value) <= 2147483647.0)) {
        throw ExtractError(target + ": " + what + " " + number(value) +
                           " does not fit the trace header's 4-byte field");
    }
    return static_cast<std::int64_t>(value);
}

// The fields every exported trace carries.
struct TraceFields {
    std::int64_t sequence = 0;  // 1-based
    bool live = true;
    std::int64_t inlineNumber = 0;
    std::int64_t crosslineNumber = 0;
    std::optional<workarea::MapPoint> position;
};

void fillTraceHeader(segy::TraceHeaderBytes& h, const TraceFields& f, const SegySampling& s,
                     const std::string& target) {
    namespace tb = segy::tracebyte;
    const std::int64_t sequence = int32Field(static_cast<double>(f.sequence), "trace", target);
    h.set(tb::kTraceSequenceLine, 4, sequence);
    h.set(5, 4, sequence);  // within the file
    h.set(tb::kCdp, 4, sequence);
    h.set(25, 4, 1);  // trace number within the CDP ensemble
    h.set(tb::kTraceId, 2, f.live ? 1 : 2);
    h.set(35, 2, 1);  // production data
    h.set(tb::kCoordinateScalar, 2, -100);
    if (f.position) {
        h.set(tb::kCdpX, 4,
              int32Field(std::nearbyint(f.position->x * 100.0), "CDP X x 100", target));
        h.set(tb::kCdpY, 4,
              int32Field(std::nearbyint(f.position->y * 100.0), "CDP Y x 100", target));
        h.set(89, 2, 1);  // coordinate units: length
    }
    h.set(tb::kDelay, 2, s.delay);
    h.set(tb::kTimeScalar, 2, s.timeScalar);
    h.set(tb::kInline, 4, int32Field(static_cast<double>(f.inlineNumber), "inline", target));
    h.set(tb::kCrossline, 4,
          int32Field(static_cast<double>(f.crosslineNumber), "crossline", target));
}

// ---------------------------------------------------------------------------------------------
// The box, trace by trace

// Calls visit(slow index, middle index, samples of the run along the fastest axis, present) for
// every run of the box in the volume's order, with the progress reported and a cancel honoured.
template <typename Visit>
void forEachRun(const OpenWorkArea& source, const ExtractBox& box, ProgressGate& gate,
                Visit visit) {
    const Volume& volume = source.volume;
    const Dims& dims = volume.dims();
    // One time slice or one crossline is taken whole from the volume's slice copy, if it has
    // one: its own bytes, not a page of every trace (the same floats).
    std::vector<float> slice;
    const bool oneTime = volume.hasSliceCopy() && box.axes[0].count() == 1;
    const bool oneCrossline = volume.hasSliceCopy() && !oneTime && box.axes[1].count() == 1;
    if (oneTime) {
        slice = volume.timeSlice(box.axes[0].first);
    } else if (oneCrossline) {
        slice = volume.crosslineSlice(box.axes[1].first);
    }
    const auto runAt = [&](std::int64_t k, std::int64_t j) -> const float* {
        if (oneTime) {
            return slice.data() + k * dims.crosslines + j;
        }
        if (oneCrossline) {
            return slice.data() + k * dims.samples + box.axes[0].first;
        }
        return volume.data() + volume.index(box.axes[0].first, j, k);
    };
    const std::optional<Volume::SequentialPass> pass =
        slice.empty() ? std::optional<Volume::SequentialPass>(std::in_place, volume) : std::nullopt;
    const std::int64_t runs = box.axes[1].count() * box.axes[2].count();
    std::int64_t done = 0;
    gate.report(0.0, true);
    for (std::int64_t k = box.axes[2].first; k <= box.axes[2].last; ++k) {
        for (std::int64_t j = box.axes[1].first; j <= box.axes[1].last; ++j) {
            const bool present =
                source.traceMask[static_cast<std::size_t>(k * dims.crosslines + j)] != 0;
            visit(k, j, runAt(k, j), present);
            gate.report(static_cast<double>(++done) / static_cast<double>(runs));
        }
    }
}

std::int64_t deadTracesIn(const OpenWorkArea& source, const ExtractBox& box) {
    std::int64_t dead = 0;
    const std::int64_t crosslines = source.volume.dims().crosslines;
    for (std::int64_t k = box.axes[2].first; k <= box.axes[2].last; ++k) {
        for (std::int64_t j = box.axes[1].first; j <= box.axes[1].last; ++j) {
            dead += source.traceMask[static_cast<std::size_t>(k * crosslines + j)] == 0 ? 1 : 0;
        }
    }
    return dead;
}

workarea::LineAxis partOf(const workarea::LineAxis& axis, const IndexRange& r) {
    return {axis.first + r.first * axis.step, axis.first + r.last * axis.step, axis.step,
            r.count()};
}

// The box's manifest as far as its geometry goes, in this seisview's format: its axes (kriged:
// its grid), its corners on the source's fit, and so its placement, whose origin is the box's
// first trace; what its samples give (mask, statistics) is the caller's.
Manifest partGeometry(const Manifest& from, const ExtractBox& box) {
    Manifest m = from;
    m.formatVersion = workarea::kManifestFormatVersion;
    if (isKriged(from)) {
        for (std::size_t a = 0; a < 3; ++a) {
            m.grid[a].first =
                from.grid[a].first + static_cast<double>(box.axes[a].first) * from.grid[a].step;
            m.grid[a].count = box.axes[a].count();
        }
    } else {
        m.inlines = partOf(from.inlines, box.axes[2]);
        m.crosslines = partOf(from.crosslines, box.axes[1]);
        m.samples.count = box.axes[0].count();
        m.samples.firstMs = firstTimeUs(from.samples, box.axes[0].first) / 1000.0;
        if (const auto map = workarea::SurveyMap::of(from)) {
            m.coordinates = map->part(from.inlines, from.crosslines, box.axes[2].first,
                                      box.axes[2].last, box.axes[1].first, box.axes[1].last);
        }
    }
    m.placement = workarea::volumePlacement(m);
    return m;
}

// What `extracted_from` records: the source work area and the box, in indices and in the
// survey's own units.
std::string extractionJson(const OpenWorkArea& source, const ExtractBox& box) {
    const Manifest& m = source.manifest;
    nlohmann::ordered_json j;
    j["work_area"] = absolute(source.path);
    j["work_area_created"] = m.created;
    nlohmann::ordered_json indices;
    for (std::size_t a = 0; a < 3; ++a) {
        indices[m.volume.axes[a]] = {box.axes[a].first, box.axes[a].last};
    }
    j["indices"] = indices;
    if (isKriged(m)) {
        for (std::size_t a = 0; a < 3; ++a) {
            const workarea::GridAxis& g = m.grid[a];
            j[g.name] = {g.first + static_cast<double>(box.axes[a].first) * g.step,
                         g.first + static_cast<double>(box.axes[a].last) * g.step};
        }
    } else {
        const auto inlines = partOf(m.inlines, box.axes[2]);
        const auto crosslines = partOf(m.crosslines, box.axes[1]);
        j["inlines"] = {inlines.first, inlines.last};
        j["crosslines"] = {crosslines.first, crosslines.last};
        j["times"] = {firstTimeUs(m.samples, box.axes[0].first) / 1000.0,
                      firstTimeUs(m.samples, box.axes[0].last) / 1000.0};
    }
    return j.dump();
}

}  // namespace

// -------------------------------------------------------------------------------------------------

ExtractBox ExtractBox::whole(const Dims& dims) {
    return {{IndexRange{0, dims.samples - 1}, IndexRange{0, dims.crosslines - 1},
             IndexRange{0, dims.inlines - 1}}};
}

bool ExtractBox::within(const Dims& dims) const {
    const std::array<std::int64_t, 3> n = {dims.samples, dims.crosslines, dims.inlines};
    for (std::size_t a = 0; a < 3; ++a) {
        if (axes[a].first < 0 || axes[a].last < axes[a].first || axes[a].last >= n[a]) {
            return false;
        }
    }
    return true;
}

Range parseRange(const std::string& option, const std::string& text) {
    const auto parts = split(text, ':');
    if (parts.size() > 2) {
        throw std::invalid_argument(option + " " + text + ": give FIRST:LAST");
    }
    const double from = parseNumber(option, text, parts[0]);
    const double to = parts.size() == 2 ? parseNumber(option, text, parts[1]) : from;
    return {from, to};
}

ExtractBox extractBox(const Manifest& m, const ExtractRanges& ranges) {
    ExtractBox box;
    if (isKriged(m)) {
        if (ranges.inlines || ranges.crosslines || ranges.times) {
            throw ExtractError(
                "--inlines, --crosslines and --times are for seismic work areas: give this "
                "kriged one --x, --y and --z (grid coordinates)");
        }
        const std::array<const std::optional<Range>*, 3> given = {&ranges.x, &ranges.y, &ranges.z};
        static const char* options[3] = {"--x", "--y", "--z"};
        static const char* names[3] = {"x", "y", "z"};
        for (std::size_t a = 0; a < 3; ++a) {
            const workarea::GridAxis& g = m.grid[a];
            box.axes[a] = axisRange(
                {options[a], names[a], g.first, g.step, g.count, g.unit, false, "grid"}, *given[a]);
        }
        return box;
    }
    if (ranges.x || ranges.y || ranges.z) {
        throw ExtractError(
            "--x, --y and --z are for kriged work areas: give this seismic one --inlines, "
            "--crosslines and --times");
    }
    const auto line = [](const char* option, const char* name, const workarea::LineAxis& a) {
        const auto first = static_cast<double>(a.first);
        const auto step = static_cast<double>(a.step);
        return AxisSpec{option, name, first, step, a.count, "", true, "survey"};
    };
    box.axes[0] = axisRange({"--times", "times", m.samples.firstMs, m.samples.intervalUs / 1000.0,
                             m.samples.count, m.samples.unit, false, "survey"},
                            ranges.times);
    box.axes[1] = axisRange(line("--crosslines", "crosslines", m.crosslines), ranges.crosslines);
    box.axes[2] = axisRange(line("--inlines", "inlines", m.inlines), ranges.inlines);
    return box;
}

std::vector<LineNode> parseRandomLine(const std::string& option, const std::string& text) {
    std::vector<LineNode> nodes;
    for (const std::string& part : split(text, ':')) {
        const auto pair = split(part, ',');
        if (pair.size() != 2) {
            throw std::invalid_argument(option + " " + text + ": \"" + part +
                                        "\" is not INLINE,CROSSLINE (give IL,XL:IL,XL[:...])");
        }
        nodes.push_back({parseNumber(option, text, pair[0]), parseNumber(option, text, pair[1])});
    }
    return nodes;
}

std::vector<IndexPoint> randomLineNodes(const Manifest& m, const std::vector<LineNode>& nodes) {
    if (isKriged(m)) {
        throw ExtractError(
            "--random-line: a random line runs through a seismic survey's inlines and "
            "crosslines; this work area is a kriged grid");
    }
    if (nodes.empty()) {
        throw ExtractError("--random-line: a random line needs at least one node");
    }
    const auto index = [](const workarea::LineAxis& a, double line) {
        return (line - static_cast<double>(a.first)) / static_cast<double>(a.step);
    };
    const auto inside = [](const workarea::LineAxis& a, double i) {
        return i >= -1e-9 && i <= static_cast<double>(a.count - 1) + 1e-9;
    };
    const auto span = [](const workarea::LineAxis& a) {
        return std::to_string(std::min(a.first, a.last)) + " to " +
               std::to_string(std::max(a.first, a.last));
    };
    std::vector<IndexPoint> points;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const LineNode& n = nodes[k];
        const double i = index(m.inlines, n.inlineNumber);
        const double j = index(m.crosslines, n.crosslineNumber);
        if (!std::isfinite(i) || !std::isfinite(j) || !inside(m.inlines, i) ||
            !inside(m.crosslines, j)) {
            throw ExtractError("--random-line: node " + std::to_string(k + 1) + " " +
                               lineNodeText(n) + " is outside the survey: inlines " +
                               span(m.inlines) + ", crosslines " + span(m.crosslines));
        }
        points.push_back({0.0, std::clamp(j, 0.0, static_cast<double>(m.crosslines.count - 1)),
                          std::clamp(i, 0.0, static_cast<double>(m.inlines.count - 1))});
    }
    return points;
}

ExportKind exportKindOf(const std::string& target) {
    std::string extension = fs::path(target).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".sgy" || extension == ".segy") {
        return ExportKind::Segy;
    }
    if (extension == ".vti") {
        return ExportKind::Vti;
    }
    std::error_code error;
    if (extension.empty() || fs::is_directory(target, error)) {
        return ExportKind::WorkArea;
    }
    throw ExtractError(target +
                       ": seis export writes .sgy or .segy (SEG-Y), .vti (VTK image "
                       "data) or a folder (a work area), not " +
                       extension);
}

// -------------------------------------------------------------------------------------------------

ExtractResult extractToSegy(const OpenWorkArea& source, const ExtractBox& box,
                            const std::string& target, const ExtractOptions& options,
                            const ExtractProgress& progress) {
    requireSeismic(source, "SEG-Y");
    checkBox(source, box);
    checkFileTarget(source, target, options);
    const Manifest& m = source.manifest;
    const std::string path = absolute(target);
    const std::int64_t samples = box.axes[0].count();
    const SegySampling sampling = segySampling(m.samples, box.axes[0].first, path);
    const auto map = workarea::SurveyMap::of(m);

    ExtractResult result;
    result.path = path;
    result.samples = samples;
    result.traces = box.axes[1].count() * box.axes[2].count();
    result.deadTraces = deadTracesIn(source, box);
    result.warnings = sampling.warnings;
    if (!map) {
        result.warnings.push_back("the survey's traces carry no map coordinates: CDP X/Y are 0");
    }

    TextHeaderBuilder text;
    describeSource(text, "A SUB-VOLUME OF A WORK AREA, INLINE-SORTED", source);
    text.add(lineAxisText("INLINES", m.inlines, box.axes[2]));
    text.add(lineAxisText("CROSSLINES", m.crosslines, box.axes[1]));
    text.add(std::to_string(result.traces) + " TRACES, " + std::to_string(result.deadTraces) +
             " DEAD");
    describeLayout(text, source, sampling, samples, map);

    segy::SegyWriter writer(path, writerOptions(samples, sampling, text.text()));
    const std::vector<float> zeros(static_cast<std::size_t>(samples), 0.0f);
    ProgressGate gate(progress, path);
    std::int64_t sequence = 0;
    forEachRun(source, box, gate, [&](std::int64_t k, std::int64_t j, const float* run, bool live) {
        TraceFields f;
        f.sequence = ++sequence;
        f.live = live;
        f.inlineNumber = m.inlines.first + k * m.inlines.step;
        f.crosslineNumber = m.crosslines.first + j * m.crosslines.step;
        if (map) {
            f.position = map->at(static_cast<double>(k), static_cast<double>(j));
        }
        segy::TraceHeaderBytes header = writer.makeTraceHeader();
        fillTraceHeader(header, f, sampling, path);
        writer.writeTrace(header, live ? run : zeros.data());
    });
    gate.report(1.0, true);  // the last chance to cancel before the file is in place
    writer.finish();
    return result;
}

ExtractResult extractToVti(const OpenWorkArea& source, const ExtractBox& box,
                           const std::string& target, const ExtractOptions& options,
                           const ExtractProgress& progress) {
    checkBox(source, box);
    checkFileTarget(source, target, options);
    const Manifest& m = source.manifest;
    const std::string path = absolute(target);
    const Dims dims = box.dims();
    const workarea::VtiLayout layout =
        workarea::vtiLayout({dims.samples, dims.crosslines, dims.inlines},
                            *partGeometry(m, box).placement, m.volume.array);
    ExtractResult result;
    result.path = path;
    result.samples = dims.samples;
    result.traces = dims.crosslines * dims.inlines;
    result.deadTraces = isKriged(m) ? 0 : deadTracesIn(source, box);
    ProgressGate gate(progress, path);
    workarea::writeFileAtomically(path, "the volume", [&](std::ostream& out) {
        out.write(layout.header.data(), static_cast<std::streamsize>(layout.header.size()));
        // The work area's samples are little-endian float32 already: copied as they are.
        const auto bytes = static_cast<std::streamsize>(dims.samples * sizeof(float));
        forEachRun(source, box, gate, [&](std::int64_t, std::int64_t, const float* run, bool) {
            out.write(reinterpret_cast<const char*>(run), bytes);
        });
        out.write(layout.trailer.data(), static_cast<std::streamsize>(layout.trailer.size()));
        gate.report(1.0, true);
    });
    return result;
}

ExtractResult extractToWorkArea(const OpenWorkArea& source, const ExtractBox& box,
                                const std::string& target, const ExtractOptions& options,
                                const ExtractProgress& progress) {
    checkBox(source, box);
    refuseSourceAsTarget(source, target);
    const Manifest& from = source.manifest;
    const bool kriged = isKriged(from);
    const Dims dims = box.dims();
    Manifest m = partGeometry(from, box);
    const std::array<std::int64_t, 3> shape = {dims.samples, dims.crosslines, dims.inlines};

    // The volume, and a kriged work area's further arrays, each in a file of the same name.
    std::vector<std::pair<std::string, workarea::VtiLayout>> files;
    files.emplace_back(workarea::kVolumeName,
                       workarea::vtiLayout(shape, *m.placement, from.volume.array));
    for (const workarea::ExtraArray& a : from.arrays) {
        files.emplace_back(fs::path(a.path).filename().string(),
                           workarea::vtiLayout(shape, *m.placement, a.name));
    }
    const std::uint64_t traces =
        static_cast<std::uint64_t>(dims.crosslines) * static_cast<std::uint64_t>(dims.inlines);
    std::uint64_t bytes = traces + (1u << 20);
    for (const auto& file : files) {
        bytes += file.second.fileSize();
    }
    workarea::WorkAreaWriter writer(target, options.overwrite, bytes);
    std::vector<workarea::WorkAreaWriter::VolumeFile*> volumes;
    for (const auto& [name, layout] : files) {
        volumes.push_back(&writer.addVolume(name, layout));
    }

    ProgressGate gate(progress, writer.targetPath());
    workarea::AmplitudeTally tally;
    std::vector<std::uint8_t> mask;
    mask.reserve(traces);
    std::uint64_t overflowed = 0;
    std::uint64_t next = 0;  // the run's first sample in the new volume
    const auto run = static_cast<std::size_t>(dims.samples);
    forEachRun(
        source, box, gate, [&](std::int64_t k, std::int64_t j, const float* values, bool present) {
            volumes[0]->write(next, values, run);
            for (std::size_t a = 0; a < source.arrays.size(); ++a) {
                const Volume& array = source.arrays[a].second;
                volumes[a + 1]->write(next, array.data() + array.index(box.axes[0].first, j, k),
                                      run);
            }
            next += run;
            mask.push_back(present ? 1 : 0);
            if (present) {  // statistics leave out missing traces, as the conversion's do
                tally.add(values, run);
                if (from.statistics.overflowed > 0) {
                    overflowed += static_cast<std::uint64_t>(std::count_if(
                        values, values + run, [](float v) { return std::abs(v) == FLT_MAX; }));
                }
            }
        });
    for (workarea::WorkAreaWriter::VolumeFile* volume : volumes) {
        volume->flush();
    }
    gate.report(1.0, true);

    m.created = workarea::utcNow();
    m.volume.path = workarea::kVolumeName;
    m.volume.offset = files[0].second.dataOffset;
    for (std::size_t a = 0; a < m.arrays.size(); ++a) {
        m.arrays[a].path = files[a + 1].first;
        m.arrays[a].offset = files[a + 1].second.dataOffset;
    }
    if (!kriged) {
        m.missingTraces = static_cast<std::uint64_t>(std::count(mask.begin(), mask.end(), 0));
        m.duplicateTraces = 0;  // the source's were left out when it was converted
        m.traceMaskPath = workarea::kTraceMaskName;
    }
    m.statistics = tally.statistics();
    m.statistics.overflowed = overflowed;
    workarea::addAmplitudeHistogram(writer, tally.histogram(), m.statistics);
    m.extractionJson = extractionJson(source, box);
    if (!kriged) {
        writer.addFile(workarea::kTraceMaskName,
                       std::string(reinterpret_cast<const char*>(mask.data()), mask.size()));
    }
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    gate.report(1.0, true);

    ExtractResult result;
    result.warnings = writer.commit();
    result.path = writer.targetPath();
    result.samples = dims.samples;
    result.traces = static_cast<std::int64_t>(traces);
    result.deadTraces = static_cast<std::int64_t>(m.missingTraces);
    return result;
}

ExtractResult extractRandomLine(const OpenWorkArea& source, const std::vector<LineNode>& nodes,
                                const IndexRange& samples, const std::string& target,
                                const ExtractOptions& options, const ExtractProgress& progress) {
    requireSeismic(source, "a SEG-Y random line");
    const Manifest& m = source.manifest;
    const std::vector<IndexPoint> points = randomLineNodes(m, nodes);
    const Dims& dims = source.volume.dims();
    if (samples.first < 0 || samples.last < samples.first || samples.last >= dims.samples) {
        throw ExtractError(source.path + ": samples " + std::to_string(samples.first) + ".." +
                           std::to_string(samples.last) + " are not inside the survey's " +
                           std::to_string(dims.samples));
    }
    checkFileTarget(source, target, options);
    const std::string path = absolute(target);
    const SegySampling sampling = segySampling(m.samples, samples.first, path);
    const auto map = workarea::SurveyMap::of(m);

    // Distances along the line in map units where the survey has them; which columns are taken
    // does not depend on it.
    const auto positive = [](double v) { return v > 0.0 && std::isfinite(v) ? v : 1.0; };
    const IndexMetric metric = {m.samples.intervalUs / 1000.0,
                                positive(m.coordinates ? m.coordinates->crosslineSpacing : 0.0),
                                positive(m.coordinates ? m.coordinates->inlineSpacing : 0.0)};
    Section section = randomLineSection(dims, metric, 0, points);
    for (IndexPoint& column : section.columns) {
        column[0] = static_cast<double>(samples.first);
    }
    section.rows = samples.count();

    // A column interpolates between the traces around it (those with a weight): where one of
    // them was missing from the survey (held as zeros), the column is a dead trace.
    const auto around = [](double p) {
        const double r = std::nearbyint(p);
        if (std::abs(p - r) < 1e-9) {
            return std::pair<std::int64_t, std::int64_t>{static_cast<std::int64_t>(r),
                                                         static_cast<std::int64_t>(r)};
        }
        const auto below = static_cast<std::int64_t>(std::floor(p));
        return std::pair<std::int64_t, std::int64_t>{below, below + 1};
    };
    const std::int64_t columns = section.columnCount();
    std::vector<std::uint8_t> live(static_cast<std::size_t>(columns), 1);
    std::int64_t dead = 0;
    for (std::int64_t c = 0; c < columns; ++c) {
        const IndexPoint& p = section.columns[static_cast<std::size_t>(c)];
        const auto [j0, j1] = around(p[1]);
        const auto [k0, k1] = around(p[2]);
        for (const std::int64_t k : {k0, k1}) {
            for (const std::int64_t j : {j0, j1}) {
                if (source.traceMask[static_cast<std::size_t>(k * dims.crosslines + j)] == 0) {
                    live[static_cast<std::size_t>(c)] = 0;
                }
            }
        }
        dead += live[static_cast<std::size_t>(c)] == 0 ? 1 : 0;
    }

    ExtractResult result;
    result.path = path;
    result.samples = section.rows;
    result.traces = columns;
    result.deadTraces = dead;
    result.warnings = sampling.warnings;
    if (!map) {
        result.warnings.push_back("the survey's traces carry no map coordinates: CDP X/Y are 0");
    }

    TextHeaderBuilder text;
    describeSource(text, "A RANDOM LINE THROUGH A WORK AREA, AS A 2-D LINE", source);
    std::string nodeList = std::to_string(nodes.size()) + " NODES (INLINE,CROSSLINE):";
    for (const LineNode& n : nodes) {
        nodeList += " " + lineNodeText(n);
    }
    text.add(nodeList);
    text.add(std::to_string(columns) + " TRACES, " + std::to_string(dead) +
             " DEAD, AT MOST ONE LINE APART ALONG EACH AXIS, ONE ON EVERY NODE");
    text.add("SAMPLES INTERPOLATED BETWEEN THE FOUR SURROUNDING TRACES");
    text.add("INLINE 189 AND CROSSLINE 193: THE NEAREST LINES; CDP X/Y: THE TRACE'S OWN");
    describeLayout(text, source, sampling, section.rows, map);

    segy::SegyWriter writer(path, writerOptions(section.rows, sampling, text.text()));
    ProgressGate gate(progress, path);
    gate.report(0.0, true);
    const std::vector<float> zeros(static_cast<std::size_t>(section.rows), 0.0f);
    constexpr std::int64_t kColumnsPerPiece = 64;
    Section piece;
    piece.down = section.down;
    piece.rows = section.rows;
    for (std::int64_t start = 0; start < columns; start += kColumnsPerPiece) {
        const std::int64_t end = std::min(columns, start + kColumnsPerPiece);
        piece.columns.assign(section.columns.begin() + start, section.columns.begin() + end);
        const std::vector<float> values = sampleSection(source.volume, piece);
        for (std::int64_t c = start; c < end; ++c) {
            const IndexPoint& p = section.columns[static_cast<std::size_t>(c)];
            TraceFields f;
            f.sequence = c + 1;
            f.live = live[static_cast<std::size_t>(c)] != 0;
            f.inlineNumber = m.inlines.first + std::llround(p[2]) * m.inlines.step;
            f.crosslineNumber = m.crosslines.first + std::llround(p[1]) * m.crosslines.step;
            if (map) {
                f.position = map->at(p[2], p[1]);
            }
            segy::TraceHeaderBytes header = writer.makeTraceHeader();
            fillTraceHeader(header, f, sampling, path);
            writer.writeTrace(header,
                              f.live ? values.data() + (c - start) * section.rows : zeros.data());
        }
        gate.report(static_cast<double>(end) / static_cast<double>(columns));
    }
    gate.report(1.0, true);
    writer.finish();
    return result;
}

}  // namespace seisview::volume
