// The intervals a clip keeps along a ray, against membership tested point by point along random
// rays, and in the cases worked out by hand.

#include "ClipIntervals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace seisview::render::detail {
namespace {

struct Clip {
    Placement placement;
    IndexBox volume;
    std::optional<IndexBox> crop;
    bool inverted = false;
    std::vector<ClipPlane> planes;

    KeptIntervals along(const Ray& ray, double tMin, double tMax) const {
        return clipIntervals(ray, placement, volume, crop, inverted, planes, tMin, tMax);
    }
};

// Whether the clip keeps world point p, straight from the definition; `margin` is how far p is
// from the nearest surface where that can change (box face planes in index units, planes in
// world units), so that a test can leave out points too close to call.
bool keeps(const Clip& clip, const Vec3& p, double& margin) {
    margin = std::numeric_limits<double>::infinity();
    Vec3 index;
    for (int a = 0; a < 3; ++a) {
        index[a] = (p[a] - clip.placement.origin[a]) / clip.placement.spacing[a];
    }
    bool kept = true;
    for (int a = 0; a < 3; ++a) {
        margin = std::min({margin, std::fabs(index[a] - clip.volume.lo[a]),
                           std::fabs(index[a] - clip.volume.hi[a])});
        kept = kept && index[a] >= clip.volume.lo[a] && index[a] <= clip.volume.hi[a];
    }
    if (clip.crop) {
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
            const double lo = std::min(clip.crop->lo[a], clip.crop->hi[a]);
            const double hi = std::max(clip.crop->lo[a], clip.crop->hi[a]);
            margin = std::min({margin, std::fabs(index[a] - lo), std::fabs(index[a] - hi)});
            inside = inside && index[a] >= lo && index[a] <= hi;
        }
        kept = kept && inside != clip.inverted;
    }
    for (const ClipPlane& plane : clip.planes) {
        const double value = dot(plane.normal, p) - plane.offset;
        margin = std::min(margin, std::fabs(value) / std::max(length(plane.normal), 1e-300));
        kept = kept && value >= 0.0;
    }
    return kept;
}

void expectWellFormed(const KeptIntervals& kept, double tMin, double tMax) {
    ASSERT_GE(kept.count, 0);
    ASSERT_LE(kept.count, 2);
    for (int i = 0; i < kept.count; ++i) {
        EXPECT_LT(kept.interval[i].entry, kept.interval[i].exit);
        EXPECT_GE(kept.interval[i].entry, tMin);
        EXPECT_LE(kept.interval[i].exit, tMax);
    }
    if (kept.count == 2) {
        EXPECT_LT(kept.interval[0].exit, kept.interval[1].entry);  // a gap, or it would be one
    }
}

bool inIntervals(const KeptIntervals& kept, double t) {
    for (int i = 0; i < kept.count; ++i) {
        if (t >= kept.interval[i].entry && t <= kept.interval[i].exit) {
            return true;
        }
    }
    return false;
}

Vec3 randomUnit(std::mt19937& random) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (;;) {
        const Vec3 v{normal(random), normal(random), normal(random)};
        if (length(v) > 1e-3) {
            return normalized(v);
        }
    }
}

TEST(ClipIntervals, MatchMembershipAlongRandomRays) {
    std::mt19937 random(14);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> size(1, 30);
    int checked = 0;
    int twoIntervals = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        Clip clip;
        for (int a = 0; a < 3; ++a) {
            clip.placement.origin[a] = -20.0 + 40.0 * unit(random);
            clip.placement.spacing[a] = 0.3 + 3.0 * unit(random);
            clip.volume.lo[a] = 0.0;
            clip.volume.hi[a] = static_cast<double>(size(random) - 1);
        }
        const auto worldOf = [&](const Vec3& index) {
            Vec3 w;
            for (int a = 0; a < 3; ++a) {
                w[a] = clip.placement.origin[a] + index[a] * clip.placement.spacing[a];
            }
            return w;
        };
        // A point around the volume, in index coordinates (a third beyond it on every side).
        const auto around = [&] {
            Vec3 p;
            for (int a = 0; a < 3; ++a) {
                const double n = clip.volume.hi[a];
                p[a] = -0.35 * n - 1.0 + (1.7 * n + 2.0) * unit(random);
            }
            return p;
        };
        const auto inside = [&] {
            Vec3 p;
            for (int a = 0; a < 3; ++a) {
                p[a] = clip.volume.hi[a] * unit(random);
            }
            return p;
        };
        if (unit(random) < 0.75) {
            // Bounds in either order, partly outside the volume at times.
            clip.crop =
                unit(random) < 0.5 ? IndexBox{around(), around()} : IndexBox{inside(), inside()};
            clip.inverted = unit(random) < 0.5;
        }
        Ray ray{worldOf(around()), randomUnit(random)};
        if (clip.crop && unit(random) < 0.5) {
            // Through the box, or near it: where a box kept outside splits the ray.
            const Vec3 aim =
                worldOf((clip.crop->lo + clip.crop->hi) * 0.5) + randomUnit(random) * unit(random);
            if (length(aim - ray.origin) > 1e-6) {
                ray.direction = normalized(aim - ray.origin);
            }
        }
        if (unit(random) < 0.15) {
            // Along an axis: the slab tests' zero directions.
            const int axis = static_cast<int>(3.0 * unit(random)) % 3;
            ray.direction = {};
            ray.direction[axis] = unit(random) < 0.5 ? -1.0 : 1.0;
        }
        const int planes = static_cast<int>(4.0 * unit(random));
        for (int i = 0; i < planes; ++i) {
            ClipPlane plane;
            const double kind = unit(random);
            if (kind < 0.1) {
                plane.normal = normalized(cross(ray.direction, randomUnit(random)));  // parallel
            } else if (kind < 0.15) {
                plane.normal = {};  // keeps all or nothing by the offset's sign
            } else {
                plane.normal = randomUnit(random) * (0.1 + 5.0 * unit(random));  // any length
            }
            plane.offset = kind >= 0.1 && kind < 0.15 ? unit(random) - 0.5
                                                      : dot(plane.normal, worldOf(around()));
            clip.planes.push_back(plane);
        }
        const double tMin = unit(random) < 0.5 ? 0.0 : -200.0 * unit(random);
        const double tMax =
            unit(random) < 0.5 ? std::numeric_limits<double>::infinity() : 200.0 * unit(random);
        const KeptIntervals kept = clip.along(ray, tMin, tMax);
        SCOPED_TRACE(::testing::Message() << "trial " << trial);
        expectWellFormed(kept, tMin, tMax);
        twoIntervals += kept.count == 2;
        // Densely along the ray over everything it could cross (the scene lies within 400).
        const double from = std::max(tMin, -400.0);
        const double to = std::min(tMax, 400.0);
        constexpr int kSamples = 4000;
        for (int s = 0; s <= kSamples; ++s) {
            const double t = from + (to - from) * (s + 0.5 * unit(random)) / kSamples;
            if (t > to) {
                continue;
            }
            double margin;
            const bool expected = keeps(clip, ray.origin + ray.direction * t, margin);
            if (margin < 1e-7) {
                continue;  // on a boundary: either answer is right
            }
            ASSERT_EQ(inIntervals(kept, t), expected) << "t " << t;
            ++checked;
        }
        // Just inside each end is kept; just outside it is not, unless the end is tMin/tMax.
        for (int i = 0; i < kept.count; ++i) {
            const RayInterval& in = kept.interval[i];
            const double eps = 1e-6 * std::max(1.0, in.exit - in.entry);
            double margin;
            EXPECT_TRUE(keeps(clip, ray.origin + ray.direction * (in.entry + eps), margin));
            EXPECT_TRUE(keeps(clip, ray.origin + ray.direction * (in.exit - eps), margin));
            if (in.entry > tMin) {
                EXPECT_FALSE(keeps(clip, ray.origin + ray.direction * (in.entry - eps), margin));
            }
            if (in.exit < tMax) {
                EXPECT_FALSE(keeps(clip, ray.origin + ray.direction * (in.exit + eps), margin));
            }
        }
    }
    EXPECT_GT(checked, 1000000);
    EXPECT_GT(twoIntervals, 50);  // the inverted box's split was exercised
}

// Along +x through the middle of a volume of index points 0..10 on each axis, placed at the
// origin with unit spacing, from x = -5: the volume is t in [5, 15].
Clip unitVolume() {
    Clip clip;
    clip.volume = {{0.0, 0.0, 0.0}, {10.0, 10.0, 10.0}};
    return clip;
}
const Ray kAlongX{{-5.0, 5.0, 5.0}, {1.0, 0.0, 0.0}};
constexpr double kFar = std::numeric_limits<double>::infinity();

TEST(ClipIntervals, ByHand) {
    Clip clip = unitVolume();
    KeptIntervals kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 5.0);
    EXPECT_EQ(kept.interval[0].exit, 15.0);

    // A box kept inside, then outside: the part before it and the part after it.
    clip.crop = IndexBox{{6.0, 0.0, 0.0}, {3.0, 10.0, 10.0}};
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 8.0);
    EXPECT_EQ(kept.interval[0].exit, 11.0);
    clip.inverted = true;
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 2);
    EXPECT_EQ(kept.interval[0].entry, 5.0);
    EXPECT_EQ(kept.interval[0].exit, 8.0);
    EXPECT_EQ(kept.interval[1].entry, 11.0);
    EXPECT_EQ(kept.interval[1].exit, 15.0);
    // Opaque geometry inside the box ends the ray before its second part; an eye inside it
    // starts at its far face.
    kept = clip.along(kAlongX, 0.0, 9.0);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].exit, 8.0);
    kept = clip.along(kAlongX, 9.5, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 11.0);
    // A ray past the box keeps the whole volume; a box of zero thickness removes nothing.
    kept = clip.along({{1.0, 5.0, -5.0}, {0.0, 0.0, 1.0}}, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 5.0);
    EXPECT_EQ(kept.interval[0].exit, 15.0);
    clip.crop = IndexBox{{4.0, 0.0, 0.0}, {4.0, 10.0, 10.0}};
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 5.0);
    EXPECT_EQ(kept.interval[0].exit, 15.0);
    // Kept inside, it keeps nothing.
    clip.inverted = false;
    EXPECT_EQ(clip.along(kAlongX, 0.0, kFar).count, 0);
    // A box around the whole volume, kept outside, keeps nothing.
    clip.crop = IndexBox{{-1.0, -1.0, -1.0}, {11.0, 11.0, 11.0}};
    clip.inverted = true;
    EXPECT_EQ(clip.along(kAlongX, 0.0, kFar).count, 0);
}

TEST(ClipIntervals, PlanesKeepTheSideTheirNormalPointsTo) {
    Clip clip = unitVolume();
    // x >= 3 (a normal of any length), then also x <= 7.5.
    clip.planes.push_back({{2.0, 0.0, 0.0}, 6.0});
    KeptIntervals kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 8.0);
    EXPECT_EQ(kept.interval[0].exit, 15.0);
    clip.planes.push_back({{-1.0, 0.0, 0.0}, -7.5});
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 8.0);
    EXPECT_EQ(kept.interval[0].exit, 12.5);
    // Planes that cross nowhere along the ray: kept side or clipped side.
    clip.planes = {{{0.0, 1.0, 0.0}, 4.0}};  // y >= 4: the ray runs at y = 5
    EXPECT_EQ(clip.along(kAlongX, 0.0, kFar).count, 1);
    clip.planes = {{{0.0, 1.0, 0.0}, 6.0}};
    EXPECT_EQ(clip.along(kAlongX, 0.0, kFar).count, 0);
    // Planes that remove nothing, or everything.
    clip.planes = {{{1.0, 0.0, 0.0}, -100.0}};
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 5.0);
    EXPECT_EQ(kept.interval[0].exit, 15.0);
    clip.planes = {{{1.0, 0.0, 0.0}, 100.0}};
    EXPECT_EQ(clip.along(kAlongX, 0.0, kFar).count, 0);
    // In the placement's coordinates: x = 2 + 0.5 i, so world x >= 4 is index 4 and beyond.
    clip.placement = {{2.0, 0.0, 0.0}, {0.5, 1.0, 1.0}};
    clip.planes = {{{1.0, 0.0, 0.0}, 4.0}};
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].entry, 9.0);
    EXPECT_EQ(kept.interval[0].exit, 12.0);
    // With an inverted box: the plane cuts into the part after it.
    clip.placement = {};
    clip.crop = IndexBox{{3.0, 0.0, 0.0}, {6.0, 10.0, 10.0}};
    clip.inverted = true;
    clip.planes = {{{-1.0, 0.0, 0.0}, -8.0}};  // x <= 8
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 2);
    EXPECT_EQ(kept.interval[1].entry, 11.0);
    EXPECT_EQ(kept.interval[1].exit, 13.0);
    clip.planes = {{{-1.0, 0.0, 0.0}, -5.0}};  // x <= 5: only the part before the box
    kept = clip.along(kAlongX, 0.0, kFar);
    ASSERT_EQ(kept.count, 1);
    EXPECT_EQ(kept.interval[0].exit, 8.0);
}

}  // namespace
}  // namespace seisview::render::detail
