#pragma once
// Reading a SEG-Y file the way the segyio reference was computed: every trace decoded to float32,
// hashed and summed.

#include <cstdint>
#include <string>
#include <vector>

#include "seisview/segy/SegyFile.h"

namespace seisview::test {

struct DecodedSummary {
    std::string sha256;  // of all traces' float32 samples, little-endian, trace after trace
    double sum = 0.0;
    double sumOfSquares = 0.0;
};

DecodedSummary summarise(const segy::SegyFile& file);
std::vector<float> decodeAll(const segy::SegyFile& file);

}  // namespace seisview::test
