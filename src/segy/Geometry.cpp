#include "seisview/segy/Geometry.h"

#include <algorithm>
#include <numeric>
#include <tuple>

#include "seisview/segy/Error.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::segy {
namespace {

int sign(std::int64_t v) {
    return (v > 0) - (v < 0);
}

struct Order {
    bool ok = false;
    int slowDirection = 0;
    int fastDirection = 0;
};

// Whether the traces run through `slow` lines one after the other (each line one block, the
// blocks in one direction) with `fast` moving one way inside every block. Equal neighbours in
// a block are traces at one position (offsets, or duplicates).
Order traceOrder(const std::vector<std::int32_t>& slow, const std::vector<std::int32_t>& fast) {
    Order order;
    for (std::size_t i = 1; i < slow.size(); ++i) {
        const int slowStep = sign(std::int64_t{slow[i]} - slow[i - 1]);
        if (slowStep != 0) {
            if (order.slowDirection != 0 && slowStep != order.slowDirection) {
                return order;
            }
            order.slowDirection = slowStep;
            continue;
        }
        const int fastStep = sign(std::int64_t{fast[i]} - fast[i - 1]);
        if (fastStep != 0) {
            if (order.fastDirection != 0 && fastStep != order.fastDirection) {
                return order;
            }
            order.fastDirection = fastStep;
        }
    }
    order.ok = true;
    return order;
}

LineAxis makeAxis(const std::vector<std::int32_t>& lines, int direction) {
    std::vector<std::int32_t> distinct(lines);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    std::int64_t step = 0;
    for (std::size_t i = 1; i < distinct.size(); ++i) {
        step = std::gcd(step, std::int64_t{distinct[i]} - distinct[i - 1]);
    }
    LineAxis axis;
    const std::int64_t lo = distinct.front();
    const std::int64_t hi = distinct.back();
    step = std::max<std::int64_t>(step, 1);
    axis.count = (hi - lo) / step + 1;
    if (direction < 0) {
        axis.first = hi;
        axis.last = lo;
        axis.step = -step;
    } else {
        axis.first = lo;
        axis.last = hi;
        axis.step = step;
    }
    return axis;
}

bool allEqual(const std::vector<std::int32_t>& v) {
    return std::adjacent_find(v.begin(), v.end(), std::not_equal_to<>()) == v.end();
}

}  // namespace

const char* sortingName(Sorting sorting) {
    switch (sorting) {
        case Sorting::Inline:
            return "inline";
        case Sorting::Crossline:
            return "crossline";
        case Sorting::Unstructured:
            return "unstructured";
    }
    return "unstructured";
}

std::int64_t LineAxis::indexOf(std::int64_t line) const {
    const std::int64_t distance = line - first;
    if (distance % step != 0) {
        return -1;
    }
    const std::int64_t index = distance / step;
    return index >= 0 && index < count ? index : -1;
}

Geometry inferGeometry(const std::vector<std::int32_t>& il, const std::vector<std::int32_t>& xl,
                       const std::vector<std::int32_t>& off) {
    Geometry g;
    const auto n = static_cast<std::int64_t>(il.size());
    g.traceCount = n;
    if (n == 0) {
        g.unstructuredReason = "the file holds no traces";
        return g;
    }
    const auto unstructured = [&g](std::string reason) {
        g.sorting = Sorting::Unstructured;
        g.unstructuredReason = std::move(reason);
        g.inlines.reset();
        g.crosslines.reset();
        g.offsets = 1;
        g.offsetValues.clear();
        g.missing.clear();
        g.duplicates.clear();
        g.traceIndexGrid.clear();
        return g;
    };

    // Sorting. One position, or one inline with several crosslines, follow segyio's naming.
    const bool inlineConstant = allEqual(il);
    const bool crosslineConstant = allEqual(xl);
    const Order byInline = traceOrder(il, xl);
    const Order byCrossline = traceOrder(xl, il);
    int inlineDirection = 1;
    int crosslineDirection = 1;
    bool useCrossline = false;
    if (inlineConstant && crosslineConstant) {
        useCrossline = true;
    } else if (crosslineConstant || inlineConstant) {
        useCrossline = crosslineConstant;
        if (!(useCrossline ? byCrossline.ok : byInline.ok)) {
            return unstructured("the traces of the single " +
                                std::string(useCrossline ? "crossline" : "inline") +
                                " are not ordered in one direction");
        }
    } else if (byInline.ok || byCrossline.ok) {
        useCrossline = !byInline.ok;
    } else {
        return unstructured(
            "the traces are ordered neither by inline nor by crossline (each line one block "
            "of traces, the lines in one direction)");
    }
    const Order& order = useCrossline ? byCrossline : byInline;
    g.sorting = useCrossline ? Sorting::Crossline : Sorting::Inline;
    inlineDirection = useCrossline ? order.fastDirection : order.slowDirection;
    crosslineDirection = useCrossline ? order.slowDirection : order.fastDirection;
    g.inlines = makeAxis(il, inlineDirection >= 0 ? 1 : -1);
    g.crosslines = makeAxis(xl, crosslineDirection >= 0 ? 1 : -1);

    // Compared by division: the product of two wild line ranges overflows 64 bits.
    const std::int64_t gridLimit = 16 * n + 4096;
    if (g.inlines->count > gridLimit / g.crosslines->count) {
        return unstructured("the line numbers span " + std::to_string(g.inlines->count) + " x " +
                            std::to_string(g.crosslines->count) + " grid positions for only " +
                            std::to_string(n) + " traces");
    }
    const std::int64_t gridSize = g.inlines->count * g.crosslines->count;

    // The first trace at each grid position; later traces there are offsets or duplicates.
    std::vector<std::int64_t> firstTrace(static_cast<std::size_t>(gridSize), -1);
    std::vector<std::int64_t> cellOf(static_cast<std::size_t>(n));
    std::vector<std::int64_t> repeats;
    for (std::int64_t t = 0; t < n; ++t) {
        const std::int64_t cell =
            g.inlines->indexOf(il[t]) * g.crosslines->count + g.crosslines->indexOf(xl[t]);
        cellOf[t] = cell;
        if (firstTrace[cell] < 0) {
            firstTrace[cell] = t;
        } else {
            repeats.push_back(t);
        }
    }
    const auto occupied = static_cast<std::int64_t>(n - static_cast<std::int64_t>(repeats.size()));

    if (!repeats.empty()) {
        // Every trace at a position that holds more than one, ordered by position and offset.
        std::vector<std::tuple<std::int64_t, std::int32_t, std::int64_t>> shared;
        std::vector<char> isShared(static_cast<std::size_t>(gridSize), 0);
        for (std::int64_t t : repeats) {
            isShared[cellOf[t]] = 1;
        }
        for (std::int64_t t = 0; t < n; ++t) {
            if (isShared[cellOf[t]]) {
                shared.emplace_back(cellOf[t], off[t], t);
            }
        }
        std::sort(shared.begin(), shared.end());
        std::int64_t positionsWithSeveralOffsets = 0;
        std::int64_t mostOffsets = 1;
        for (std::size_t i = 0; i < shared.size();) {
            std::size_t j = i;
            std::int64_t distinctOffsets = 0;
            for (; j < shared.size() && std::get<0>(shared[j]) == std::get<0>(shared[i]); ++j) {
                distinctOffsets += j == i || std::get<1>(shared[j]) != std::get<1>(shared[j - 1]);
            }
            positionsWithSeveralOffsets += distinctOffsets > 1;
            mostOffsets = std::max(mostOffsets, distinctOffsets);
            i = j;
        }
        const bool prestack = positionsWithSeveralOffsets * 2 > occupied;
        if (prestack) {
            g.offsets = mostOffsets;
            std::vector<std::int64_t> values(off.begin(), off.end());
            std::sort(values.begin(), values.end());
            values.erase(std::unique(values.begin(), values.end()), values.end());
            g.offsetValues = values;
        }
        for (std::size_t i = 1; i < shared.size(); ++i) {
            const auto& [cell, offset, trace] = shared[i];
            const auto& [previousCell, previousOffset, previousTrace] = shared[i - 1];
            const bool samePlace = cell == previousCell && (!prestack || offset == previousOffset);
            if (samePlace) {
                const std::int64_t firstAtPlace = prestack ? previousTrace : firstTrace[cell];
                g.duplicates.push_back({trace, firstAtPlace, il[trace], xl[trace], offset});
            }
        }
        std::sort(
            g.duplicates.begin(), g.duplicates.end(),
            [](const DuplicateTrace& a, const DuplicateTrace& b) { return a.trace < b.trace; });
        if (static_cast<std::int64_t>(g.duplicates.size()) * 2 > n) {
            return unstructured(std::to_string(g.duplicates.size()) + " of the " +
                                std::to_string(n) +
                                " traces repeat an inline, crossline and offset already seen: "
                                "the keys do not describe a 3-D grid (a 2-D line, or gathers)");
        }
    }
    if (gridSize > 100 && occupied * 10 < gridSize) {
        return unstructured("only " + std::to_string(occupied) + " of the " +
                            std::to_string(g.inlines->count) + " x " +
                            std::to_string(g.crosslines->count) + " grid positions hold a trace");
    }

    for (std::int64_t cell = 0; cell < gridSize; ++cell) {
        if (firstTrace[cell] < 0) {
            g.missing.push_back({g.inlines->lineAt(cell / g.crosslines->count),
                                 g.crosslines->lineAt(cell % g.crosslines->count)});
        }
    }
    g.traceIndexGrid = std::move(firstTrace);
    return g;
}

ScanCancelled::ScanCancelled(const std::string& path)
    : std::runtime_error(path + ": the scan was cancelled") {}

Geometry inferGeometry(const SegyFile& file, const KeyBytes& keys, const Progress& progress) {
    const int headerBytes = static_cast<int>(kTraceHeaderBytes) * (1 + file.extraTraceHeaders());
    for (const auto& [name, byte] :
         {std::pair{"inline", keys.inlineByte}, std::pair{"crossline", keys.crosslineByte},
          std::pair{"offset", keys.offsetByte}}) {
        if (byte < 1 || static_cast<std::int64_t>(byte) + 3 > headerBytes) {
            throw SegyError(file.path(),
                            std::string("the ") + name + " key at byte " + std::to_string(byte) +
                                " does not fit a 4-byte integer in the " +
                                std::to_string(headerBytes) + "-byte trace header (bytes 1-" +
                                std::to_string(headerBytes - 3) + ")");
        }
    }
    const std::int64_t n = file.traceCount();
    std::vector<std::int32_t> il(static_cast<std::size_t>(n));
    std::vector<std::int32_t> xl(static_cast<std::size_t>(n));
    std::vector<std::int32_t> off(static_cast<std::size_t>(n));
    const Endian e = file.endian();
    // Often enough to stop within milliseconds, rarely enough to cost nothing.
    constexpr std::int64_t kTracesPerReport = 4096;
    const auto report = [&](std::int64_t done) {
        if (progress &&
            !progress(n > 0 ? static_cast<double>(done) / static_cast<double>(n) : 1.0)) {
            throw ScanCancelled(file.path());
        }
    };
    for (std::int64_t t = 0; t < n; ++t) {
        if (t % kTracesPerReport == 0) {
            report(t);
        }
        const std::uint8_t* header = file.traceHeader(t);
        il[t] = static_cast<std::int32_t>(loadU32(header + keys.inlineByte - 1, e));
        xl[t] = static_cast<std::int32_t>(loadU32(header + keys.crosslineByte - 1, e));
        off[t] = static_cast<std::int32_t>(loadU32(header + keys.offsetByte - 1, e));
    }
    report(n);
    Geometry g = inferGeometry(il, xl, off);
    if (!g.structured() && n > 0) {
        g.unstructuredReason += " (inline at byte " + std::to_string(keys.inlineByte) +
                                ", crossline at byte " + std::to_string(keys.crosslineByte) +
                                "; other byte locations can be given)";
    }
    return g;
}

}  // namespace seisview::segy
