#pragma once
// The JSON that `seis scan --json` prints; its keys are stable once released.

#include <nlohmann/json.hpp>

#include "seisview/segy/Geometry.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::tools {

/// Lists longer than this are cut in the report (the counts stay whole).
constexpr std::size_t kReportListLimit = 1000;

nlohmann::ordered_json lineAxisJson(const std::optional<segy::LineAxis>& axis);
nlohmann::ordered_json scanReport(const segy::SegyFile& file, const segy::Geometry& geometry,
                                  const segy::KeyBytes& keys);

}  // namespace seisview::tools
