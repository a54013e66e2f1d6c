#pragma once
// Where a work area's volume lies in the world: the origin, spacing and direction matrix that its
// .vti header gives VTK (9.1 reads and writes `Direction`) and its manifest records, so that
// ParaView shows a survey where it lies. Pure arithmetic, no I/O.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace seisview::workarea {

struct Manifest;
struct GridAxis;

/// What a placement's world coordinates are.
enum class PlacementFrame {
    Map,          // seismic: x, y the traces' CDP X/Y; z the time (or depth) negated, so down
    LineNumbers,  // seismic without coordinates: x the inline number, y the crossline; z as Map
    Grid,         // kriged: the grid's own x, y, z (z up: elevation)
    Survey,       // version 1's seismic header: x the time, y the crossline, z the inline number
};

/// VTK's image placement: index (i, j, k), fastest first, lies at
/// origin + direction * (spacing[0] i, spacing[1] j, spacing[2] k).
struct VolumePlacement {
    PlacementFrame frame = PlacementFrame::Grid;
    std::array<double, 3> origin{};  // the first sample, index (0, 0, 0)
    /// Between neighbours along each index axis, fastest first: positive (version 1's headers
    /// had signed line steps and the identity direction).
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    /// Row-major 3x3 (VTK's `Direction` attribute and vtkImageData::GetDirectionMatrix()):
    /// column a is the unit direction of index axis a in the world.
    std::array<double, 9> direction{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    /// Of world x, y and z: "m", "ft", "ms", "line", or "" where unknown.
    std::array<std::string, 3> units;

    /// The world position of an index point (fractions lie between samples).
    std::array<double, 3> at(const std::array<double, 3>& index) const;
};

/// The placement a format-2 header gives the manifest's volume. Seismic with coordinates: the
/// survey's rigid bin grid (SurveyMap::binGrid): origin (X, Y, -t) of the first trace's first
/// sample, spacing (sample interval, crossline bin, inline bin), the sample axis down. Without
/// coordinates: the same with line numbers for X (inline) and Y (crossline), the steps' signs in
/// the direction. Kriged: gridPlacement. Whatever placement the manifest records is not read.
VolumePlacement volumePlacement(const Manifest& manifest);
/// A kriged grid's: origin the first nodes, spacing |step|, the steps' signs in the direction.
VolumePlacement gridPlacement(const GridAxis& x, const GridAxis& y, const GridAxis& z);
/// What the manifest's .vti header holds: the placement it records (format 2, or
/// volumePlacement where none is recorded), or version 1's (`Origin` and `Spacing` in the
/// survey's units, no `Direction`).
VolumePlacement headerPlacement(const Manifest& manifest);

/// "map", "lines", "grid", "survey": the manifest's names of the frames.
const char* placementFrameName(PlacementFrame frame);
std::optional<PlacementFrame> placementFrameNamed(const std::string& name);

}  // namespace seisview::workarea
