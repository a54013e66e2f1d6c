#include "seisview/render/Reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "ClipIntervals.h"

namespace seisview::render {
namespace {

double extentOf(const volume::Dims& dims, int axis) {
    const std::int64_t n = axis == 0 ? dims.samples : (axis == 1 ? dims.crosslines : dims.inlines);
    return static_cast<double>(n - 1);
}

}  // namespace

bool intersectBox(const Ray& ray, const Placement& placement, const IndexBox& box, double& entry,
                  double& exit) {
    entry = -std::numeric_limits<double>::infinity();
    exit = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
        // In index space: p(t) = (origin_ray - origin) / spacing + t * direction / spacing.
        const double o = (ray.origin[axis] - placement.origin[axis]) / placement.spacing[axis];
        const double d = ray.direction[axis] / placement.spacing[axis];
        const double lo = box.lo[axis];
        const double hi = box.hi[axis];
        if (!(lo <= hi)) {
            return false;
        }
        if (d == 0.0) {
            if (o < lo || o > hi) {
                return false;
            }
            continue;
        }
        double t0 = (lo - o) / d;
        double t1 = (hi - o) / d;
        if (t0 > t1) {
            std::swap(t0, t1);
        }
        entry = std::max(entry, t0);
        exit = std::min(exit, t1);
    }
    return entry <= exit;
}

IndexBox renderedBox(const volume::Dims& dims, const std::optional<IndexBox>& crop) {
    IndexBox box{{0.0, 0.0, 0.0}, {extentOf(dims, 0), extentOf(dims, 1), extentOf(dims, 2)}};
    if (crop) {
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::max(box.lo[a], std::min(crop->lo[a], crop->hi[a]));
            box.hi[a] = std::min(box.hi[a], std::max(crop->lo[a], crop->hi[a]));
        }
    }
    return box;
}

double trilinear(const volume::Volume& volume, const Vec3& p) {
    const volume::Dims& d = volume.dims();
    const std::int64_t size[3] = {d.samples, d.crosslines, d.inlines};
    std::int64_t lo[3];
    std::int64_t hi[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
        const double c = std::clamp(p[a], 0.0, static_cast<double>(size[a] - 1));
        const double f = std::floor(c);
        lo[a] = static_cast<std::int64_t>(f);
        hi[a] = std::min(lo[a] + 1, size[a] - 1);
        w[a] = c - f;
    }
    double value = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const std::int64_t i = (corner & 1) ? hi[0] : lo[0];
        const std::int64_t j = (corner & 2) ? hi[1] : lo[1];
        const std::int64_t k = (corner & 4) ? hi[2] : lo[2];
        const double weight = ((corner & 1) ? w[0] : 1.0 - w[0]) *
                              ((corner & 2) ? w[1] : 1.0 - w[1]) *
                              ((corner & 4) ? w[2] : 1.0 - w[2]);
        const double v = volume.at(i, j, k);
        if (!std::isfinite(v)) {
            return std::numeric_limits<double>::quiet_NaN();
        }
        value += weight * v;
    }
    return value;
}

Image renderReference(const volume::Volume& volume, const Placement& placement,
                      const Camera& camera, const TransferFunction& transfer, int width, int height,
                      const ReferenceOptions& options, const DepthImage* depth,
                      RenderReport* report) {
    if (width <= 0 || height <= 0) {
        throw std::invalid_argument("an image needs a positive size");
    }
    if (volume.empty()) {
        throw std::invalid_argument("nothing to render: the volume is empty");
    }
    if (depth != nullptr && (depth->width != width || depth->height != height)) {
        throw std::invalid_argument("the depth image's size differs from the image's");
    }
    Image image(width, height);
    const RayGenerator rays(camera, width, height);
    const double smallest =
        std::min({placement.spacing.x, placement.spacing.y, placement.spacing.z});
    const double step = options.stepVoxels * smallest;
    const unsigned threads =
        std::max(1u, options.threads != 0 ? options.threads : std::thread::hardware_concurrency());
    const IndexBox box = renderedBox(volume.dims(), std::nullopt);
    std::atomic<int> nextRow{0};
    std::vector<RenderReport> reports(threads);
    const auto work = [&](unsigned worker) {
        const auto started = std::chrono::steady_clock::now();
        RenderReport& r = reports[worker];
        for (int row; (row = nextRow.fetch_add(1)) < height;) {
            for (int column = 0; column < width; ++column) {
                ++r.rays;
                const Ray ray = rays.ray(column, row);
                // From the eye (a camera inside the volume) to the depth image's distance.
                const double limit =
                    depth != nullptr
                        ? depth->distance[static_cast<std::size_t>(row) * width + column]
                        : std::numeric_limits<double>::infinity();
                const detail::KeptIntervals kept =
                    detail::clipIntervals(ray, placement, box, options.crop, options.cropInverted,
                                          options.clipPlanes, 0.0, limit);
                if (kept.count == 0) {
                    continue;
                }
                ++r.raysHit;
                double red = 0.0;
                double green = 0.0;
                double blue = 0.0;
                double alpha = 0.0;
                // Front to back through each kept interval; a gap between two adds nothing.
                for (int i = 0; i < kept.count; ++i) {
                    const double entry = kept.interval[i].entry;
                    const double exit = kept.interval[i].exit;
                    // Segments of `step` (the last one shorter), each sampled at its middle.
                    const auto segments =
                        static_cast<std::int64_t>(std::ceil((exit - entry) / step));
                    for (std::int64_t s = 0; s < segments; ++s) {
                        const double t0 = entry + static_cast<double>(s) * step;
                        const double length = std::min(step, exit - t0);
                        const double t = t0 + 0.5 * length;
                        const Vec3 world = ray.origin + ray.direction * t;
                        const Vec3 index{(world.x - placement.origin.x) / placement.spacing.x,
                                         (world.y - placement.origin.y) / placement.spacing.y,
                                         (world.z - placement.origin.z) / placement.spacing.z};
                        const double value = trilinear(volume, index);
                        ++r.samples;
                        if (std::isnan(value)) {
                            ++r.nonFiniteSamples;
                            continue;
                        }
                        const double a = correctedOpacity(transfer.opacity.evaluate(value), length,
                                                          transfer.unitDistance);
                        if (a <= 0.0) {
                            continue;
                        }
                        const Rgb c = transfer.color.evaluate(value);
                        const double weight = (1.0 - alpha) * a;
                        red += weight * c.r;
                        green += weight * c.g;
                        blue += weight * c.b;
                        alpha += weight;
                    }
                }
                float* p = image.pixel(column, row);
                p[0] = static_cast<float>(red);
                p[1] = static_cast<float>(green);
                p[2] = static_cast<float>(blue);
                p[3] = static_cast<float>(alpha);
            }
        }
        r.threadSeconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    };
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < threads; ++w) {
        pool.emplace_back(work, w);
    }
    work(0);
    for (auto& t : pool) {
        t.join();
    }
    if (report != nullptr) {
        *report = {};
        for (const RenderReport& r : reports) {
            report->rays += r.rays;
            report->raysHit += r.raysHit;
            report->samples += r.samples;
            report->nonFiniteSamples += r.nonFiniteSamples;
            report->threadSeconds.insert(report->threadSeconds.end(), r.threadSeconds.begin(),
                                         r.threadSeconds.end());
        }
    }
    return image;
}

}  // namespace seisview::render
