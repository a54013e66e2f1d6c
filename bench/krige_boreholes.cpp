// Synthetic boreholes for the kriging benchmark (bench/run_krige_bench.sh): boreholes at random
// (fixed-seed) positions over a rectangle, each sampled at a fixed step down from its collar,
// every sample with a continuous property (a porosity-like fraction) from gently dipping layers
// with smooth lateral variation plus noise, or with the code of its layer.
//
//   krige_boreholes OUT.csv [--wells N] [--extent X,Y] [--origin X0,Y0] [--depth D] [--step S]
//                           [--seed N] [--noise SD] [--formations]
//
// Defaults: 500 wells over 11500 x 10000 m from (0, 0), sampled every 2 m down 340 m (samples at
// 1, 3, ..., 339 m below the collar: 170 a hole, 85,000 in all), seed 1, noise 0.01.
// Writes `well,x,y,z,value` (or `well,x,y,z,formation` with --formations: names F01..F09, F01 the
// shallowest), z as elevation (up positive). The numbers come from splitmix64 and Box-Muller
// written here, not from <random>'s distributions (which differ between standard libraries), and
// are rounded as written, so the file is the same wherever it is made.
//
// The field: collars at 150 m +- about 20 m, varying smoothly; eight layer boundaries 55-60 m
// apart dipping 0.46 degrees towards +x and 0.17 degrees towards +y, each undulating by +-6 m
// over a few kilometres; each layer's property its own mean (sands and shales alternating, 0.10
// to 0.28), decreasing with depth inside the layer and overall (compaction), plus a smooth
// lateral variation (+-0.026, wavelengths 2.5-7 km) and white noise (sd 0.01), kept at 0.001 or
// more. Prints the samples' count, range, mean and variance on stderr, for choosing a variogram.

#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double normal() {                                                           // Box-Muller
        const double u1 = 1.0 - uniform();                                      // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    }
};

constexpr int kBoundaries = 8;  // layer boundaries; kBoundaries + 1 formations
constexpr double kBoundaryDepth[kBoundaries] = {15, 70, 125, 185, 240, 300, 360, 420};
constexpr double kLayerMean[kBoundaries + 1] = {0.28, 0.13, 0.25, 0.11, 0.22,
                                                0.12, 0.19, 0.10, 0.17};

struct Field {
    double x0, y0, width, height;
    double phase[kBoundaries + 1][4];  // per layer (and per boundary): lateral phases

    double collar(double x, double y) const {
        const double u = (x - x0) / width, v = (y - y0) / height;
        return 150.0 + 12.0 * std::sin(2.0 * kPi * 0.8 * u + 0.3) * std::cos(2.0 * kPi * 0.6 * v) +
               6.0 * (u - 0.5) - 4.0 * std::sin(2.0 * kPi * 1.3 * v + 1.1);
    }
    // Boundary i's elevation: gentle dip towards +x and +y, undulating.
    double boundary(int i, double x, double y) const {
        const double dx = x - x0, dy = y - y0;
        const double* p = phase[i];
        return 160.0 - kBoundaryDepth[i] - 0.008 * dx - 0.003 * dy +
               4.0 * std::sin(2.0 * kPi * dx / 4200.0 + p[0]) *
                   std::cos(2.0 * kPi * dy / 3600.0 + p[1]) +
               2.0 * std::sin(2.0 * kPi * (dx + dy) / 6500.0 + p[2]);
    }
    // Layer k's smooth lateral variation of the property.
    double lateral(int k, double x, double y) const {
        const double dx = x - x0, dy = y - y0;
        const double* p = phase[k];
        return 0.012 * std::sin(2.0 * kPi * dx / 5200.0 + p[0]) *
                   std::cos(2.0 * kPi * dy / 4100.0 + p[1]) +
               0.008 * std::sin(2.0 * kPi * (0.6 * dx - 0.8 * dy) / 2500.0 + p[2]) +
               0.006 * std::cos(2.0 * kPi * dy / 7000.0 + p[3]);
    }
};

[[noreturn]] void usage(const char* message) {
    std::fprintf(stderr,
                 "krige_boreholes: %s\nusage: krige_boreholes OUT.csv [--wells N] [--extent X,Y] "
                 "[--origin X0,Y0] [--depth D] [--step S] [--seed N] [--noise SD] "
                 "[--formations]\n",
                 message);
    std::exit(2);
}

void pair(const char* text, double& a, double& b) {
    char* end = nullptr;
    a = std::strtod(text, &end);
    if (*end != ',') {
        usage("expected two numbers A,B");
    }
    b = std::strtod(end + 1, &end);
    if (*end != '\0') {
        usage("expected two numbers A,B");
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::string out;
    long wells = 500;
    double width = 11500.0, height = 10000.0, x0 = 0.0, y0 = 0.0, depth = 340.0, step = 2.0;
    double noise = 0.01;
    std::uint64_t seed = 1;
    bool formations = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto value = [&]() -> const char* {
            if (i + 1 >= argc) {
                usage((a + " needs a value").c_str());
            }
            return argv[++i];
        };
        if (a == "--wells") {
            wells = std::strtol(value(), nullptr, 10);
        } else if (a == "--extent") {
            pair(value(), width, height);
        } else if (a == "--origin") {
            pair(value(), x0, y0);
        } else if (a == "--depth") {
            depth = std::strtod(value(), nullptr);
        } else if (a == "--step") {
            step = std::strtod(value(), nullptr);
        } else if (a == "--seed") {
            seed = std::strtoull(value(), nullptr, 10);
        } else if (a == "--noise") {
            noise = std::strtod(value(), nullptr);
        } else if (a == "--formations") {
            formations = true;
        } else if (a == "--help" || a == "-h") {
            usage("synthetic boreholes as CSV");
        } else if (!a.empty() && a[0] == '-') {
            usage(("unknown option " + a).c_str());
        } else if (out.empty()) {
            out = a;
        } else {
            usage("one output file");
        }
    }
    if (out.empty() || wells < 1 || !(width > 0) || !(height > 0) || !(depth > 0) || !(step > 0)) {
        usage("an output file, and positive counts and sizes");
    }

    SplitMix64 rng{seed};
    Field field{x0, y0, width, height, {}};
    for (auto& layer : field.phase) {
        for (double& p : layer) {
            p = 2.0 * kPi * rng.uniform();
        }
    }
    std::FILE* f = std::fopen(out.c_str(), "w");
    if (f == nullptr) {
        std::perror(out.c_str());
        return 1;
    }
    std::fprintf(f, formations ? "well,x,y,z,formation\n" : "well,x,y,z,value\n");
    const long perHole = static_cast<long>(std::floor(depth / step));
    std::uint64_t count = 0;
    double sum = 0.0, squares = 0.0, low = HUGE_VAL, high = -HUGE_VAL;
    double zLow = HUGE_VAL, zHigh = -HUGE_VAL;
    for (long w = 0; w < wells; ++w) {
        // Positions rounded to the decimetre and collars to the millimetre, as the CSV writes them.
        // (Collars rounded to the centimetre put many grid nodes exactly midway between two samples
        // of one hole, where the K nearest are a tie that each program breaks its own way.)
        const double x = std::round((x0 + width * rng.uniform()) * 10.0) / 10.0;
        const double y = std::round((y0 + height * rng.uniform()) * 10.0) / 10.0;
        const double collar = std::round(field.collar(x, y) * 1000.0) / 1000.0;
        double tops[kBoundaries];
        for (int i = 0; i < kBoundaries; ++i) {
            tops[i] = field.boundary(i, x, y);
        }
        for (long s = 0; s < perHole; ++s) {
            const double z = collar - step * (static_cast<double>(s) + 0.5);
            int layer = 0;  // boundaries above the sample
            while (layer < kBoundaries && tops[layer] > z) {
                ++layer;
            }
            const double layerTop = layer == 0 ? collar : tops[layer - 1];
            double v = kLayerMean[layer] - 0.0003 * (layerTop - z) - 0.00005 * (collar - z) +
                       field.lateral(layer, x, y) + noise * rng.normal();
            v = std::round(std::max(v, 0.001) * 1e6) / 1e6;  // a porosity: never below 0.1 %
            if (formations) {
                std::fprintf(f, "W%03ld,%.1f,%.1f,%.3f,F%02d\n", w + 1, x, y, z, layer + 1);
            } else {
                std::fprintf(f, "W%03ld,%.1f,%.1f,%.3f,%.6f\n", w + 1, x, y, z, v);
            }
            ++count;
            sum += v;
            squares += v * v;
            low = std::min(low, v);
            high = std::max(high, v);
            zLow = std::min(zLow, z);
            zHigh = std::max(zHigh, z);
        }
    }
    if (std::fclose(f) != 0) {
        std::perror(out.c_str());
        return 1;
    }
    const double mean = sum / static_cast<double>(count);
    const double variance =
        (squares - static_cast<double>(count) * mean * mean) / static_cast<double>(count - 1);
    std::fprintf(stderr,
                 "krige_boreholes: %" PRIu64
                 " samples in %ld wells; z %.2f..%.2f; value %.6f..%.6f, mean %.6f, variance %.6g "
                 "(noise variance %.6g)\n",
                 count, wells, zLow, zHigh, low, high, mean, variance, noise * noise);
    return 0;
}
