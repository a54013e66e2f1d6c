#pragma once
// A level of detail kept in its volume's derived cache (docs/formats.md, "Levels of detail"), so
// that a work area makes its levels once: the level's float samples in a file of their own,
// mapped when read back (they then live in the page cache, not in the process's memory), with
// a derived cache of their own beside them for the level's quantised copies and min-max grids.
// Internal to the render layer.

#include <optional>
#include <string>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/volume/Volume.h"

namespace seisview::render::detail {

/// Where level `level` (>= 1) of a volume cached at `fine` keeps its samples and derived copies:
/// the folder `level-L` inside the volume's cache folder, with a key of its own.
volume::DerivedCache levelCache(const volume::DerivedCache& fine, int level);
/// The level's samples inside levelCache(fine, level).folder.
std::string levelSamplesFile(const volume::DerivedCache& fine, int level);

/// The level's samples mapped from `file` when it holds them for this key and shape: checked
/// whole (header, size, checksum) as it is read once through the map, with progress and cancel
/// (QuantizationCancelled); nothing where the file is missing, stale or damaged.
std::optional<volume::Volume> readLevelSamples(const std::string& file, const std::string& key,
                                               const volume::Dims& dims,
                                               const QuantizeProgress& progress = {});
/// Writes `level`'s samples and `key` to `file` through a temporary file renamed into place, and
/// returns them mapped from it. The level's folder is made where missing, and the cache folder
/// above it, but nothing above that: a work area deleted meanwhile is not brought back. Progress
/// (the fraction written) may cancel (QuantizationCancelled, nothing left). Throws
/// std::runtime_error naming the file.
volume::Volume writeLevelSamples(const std::string& file, const std::string& key,
                                 const volume::Volume& level,
                                 const QuantizeProgress& progress = {});

}  // namespace seisview::render::detail
