// The distance map behind the ray caster's leaps: each transparent block's chessboard distance to
// the nearest block that is not, checked against a brute-force search.

#include "EmptySpace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <vector>

namespace seisview::render::detail {
namespace {

std::vector<std::uint8_t> bruteForce(const std::vector<std::uint8_t>& transparent,
                                     const std::int64_t n[3]) {
    std::vector<std::uint8_t> distance(transparent.size(), kMaxBlockDistance);
    for (std::int64_t z = 0; z < n[2]; ++z) {
        for (std::int64_t y = 0; y < n[1]; ++y) {
            for (std::int64_t x = 0; x < n[0]; ++x) {
                std::int64_t nearest = kMaxBlockDistance;
                for (std::size_t q = 0; q < transparent.size(); ++q) {
                    if (transparent[q]) {
                        continue;
                    }
                    const auto qi = static_cast<std::int64_t>(q);
                    const std::int64_t qx = qi % n[0];
                    const std::int64_t qy = qi / n[0] % n[1];
                    const std::int64_t qz = qi / (n[0] * n[1]);
                    nearest = std::min(
                        nearest, std::max({std::abs(qx - x), std::abs(qy - y), std::abs(qz - z)}));
                }
                distance[static_cast<std::size_t>((z * n[1] + y) * n[0] + x)] =
                    static_cast<std::uint8_t>(nearest);
            }
        }
    }
    return distance;
}

TEST(EmptySpace, DistancesAreChessboardDistancesToTheNearestVisibleBlock) {
    std::mt19937 random(7);
    for (const double visibleShare : {0.002, 0.02, 0.2, 0.9}) {
        for (const auto& shape : {std::vector<std::int64_t>{9, 7, 11}, {1, 13, 5}, {17, 1, 1}}) {
            const std::int64_t n[3] = {shape[0], shape[1], shape[2]};
            std::bernoulli_distribution visible(visibleShare);
            std::vector<std::uint8_t> transparent(static_cast<std::size_t>(n[0] * n[1] * n[2]));
            for (auto& t : transparent) {
                t = visible(random) ? 0 : 1;
            }
            EXPECT_EQ(blockDistances(transparent, n), bruteForce(transparent, n))
                << "share " << visibleShare << ", " << n[0] << "x" << n[1] << "x" << n[2];
        }
    }
}

TEST(EmptySpace, AnAllTransparentGridIsAsFarAsCanBe) {
    const std::int64_t n[3] = {4, 4, 4};
    const std::vector<std::uint8_t> transparent(64, 1);
    for (const std::uint8_t d : blockDistances(transparent, n)) {
        EXPECT_EQ(d, kMaxBlockDistance);
    }
}

TEST(EmptySpace, DistancesStopAtTheCap) {
    // One visible block at a corner of a 300-block row: distances grow to the cap and stay.
    const std::int64_t n[3] = {300, 1, 1};
    std::vector<std::uint8_t> transparent(300, 1);
    transparent[0] = 0;
    const std::vector<std::uint8_t> d = blockDistances(transparent, n);
    EXPECT_EQ(d[0], 0);
    EXPECT_EQ(d[1], 1);
    EXPECT_EQ(d[254], 254);
    EXPECT_EQ(d[255], kMaxBlockDistance);
    EXPECT_EQ(d[299], kMaxBlockDistance);
}

TEST(EmptySpace, AMismatchedGridIsRefused) {
    const std::int64_t n[3] = {2, 2, 2};
    EXPECT_THROW(blockDistances(std::vector<std::uint8_t>(7, 1), n), std::invalid_argument);
}

}  // namespace
}  // namespace seisview::render::detail
