// The variogram models as gstat defines them: values at the origin, the range and beyond, the
// conventions of `range` for each model, geometric anisotropy, and gstat's model syntax.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "seisview/borehole/Variogram.h"

namespace seisview::borehole {
namespace {

Variogram one(ModelType type, double psill, double range, Anisotropy a = {}) {
    return Variogram({{type, psill, range, a}});
}

TEST(Variogram, EachModelStartsAtZeroAndReachesItsSillAsGstatDefinesRange) {
    const Variogram sph = one(ModelType::Spherical, 2.0, 100.0);
    EXPECT_EQ(sph.semivariance(0, 0, 0), 0.0);
    EXPECT_DOUBLE_EQ(sph.semivarianceAt(50.0), 2.0 * (1.5 * 0.5 - 0.5 * 0.125));
    EXPECT_DOUBLE_EQ(sph.semivarianceAt(100.0), 2.0);
    EXPECT_DOUBLE_EQ(sph.semivarianceAt(1e6), 2.0);
    // Exponential: 1 - exp(-h/a), 95 % of the sill at the practical range 3a.
    const Variogram exp = one(ModelType::Exponential, 1.0, 100.0);
    EXPECT_NEAR(exp.semivarianceAt(300.0), 1.0 - std::exp(-3.0), 1e-15);
    EXPECT_NEAR(exp.semivarianceAt(300.0), 0.95, 0.001);
    // Gaussian: 1 - exp(-(h/a)^2), 95 % at sqrt(3) a.
    const Variogram gau = one(ModelType::Gaussian, 1.0, 100.0);
    EXPECT_NEAR(gau.semivarianceAt(100.0 * std::sqrt(3.0)), 0.95, 0.001);
    EXPECT_TRUE(sph.bounded());
    EXPECT_DOUBLE_EQ(sph.sill(), 2.0);
}

TEST(Variogram, TheNuggetJumpsJustBeyondTheOrigin) {
    const Variogram v({{ModelType::Nugget, 0.1, 0.0, {}}, {ModelType::Spherical, 1.0, 10.0, {}}});
    EXPECT_EQ(v.semivariance(0, 0, 0), 0.0);
    EXPECT_NEAR(v.semivariance(1e-9, 0, 0), 0.1, 1e-9);
    EXPECT_DOUBLE_EQ(v.nugget(), 0.1);
    EXPECT_DOUBLE_EQ(v.sill(), 1.1);
    EXPECT_DOUBLE_EQ(v.covariance(0, 0, 0), 1.1);
    EXPECT_DOUBLE_EQ(v.covariance(20, 0, 0), 0.0);
}

TEST(Variogram, LinearAndPowerModelsAreUnbounded) {
    // gstat's vgm(1, "Lin", 0): range 0 is a slope of psill per unit of distance.
    const Variogram slope = one(ModelType::Linear, 1.0, 0.0);
    EXPECT_DOUBLE_EQ(slope.semivarianceAt(7.5), 7.5);
    EXPECT_FALSE(slope.bounded());
    EXPECT_DOUBLE_EQ(slope.covariance(3, 4, 0), -5.0);  // the pseudo-covariance -gamma
    // With a range it levels off there, as gstat's does.
    const Variogram levelled = one(ModelType::Linear, 2.0, 10.0);
    EXPECT_DOUBLE_EQ(levelled.semivarianceAt(5.0), 1.0);
    EXPECT_DOUBLE_EQ(levelled.semivarianceAt(50.0), 2.0);
    EXPECT_TRUE(levelled.bounded());
    const Variogram power = one(ModelType::Power, 1.0, 1.5);
    EXPECT_NEAR(power.semivarianceAt(4.0), 8.0, 1e-12);
    EXPECT_FALSE(power.bounded());
}

TEST(Variogram, AVerticalRatioShortensTheVerticalRange) {
    // anis = c(0, 0, 0, 1, 0.05): 750 m vertically correlates as 15 km horizontally.
    const Anisotropy strata{0.0, 0.0, 0.0, 1.0, 0.05};
    const Variogram v = one(ModelType::Spherical, 4.0, 15000.0, strata);
    EXPECT_NEAR(v.semivariance(0, 0, 750.0), 4.0, 1e-12);
    EXPECT_NEAR(v.semivariance(0, 0, 375.0), v.semivariance(7500.0, 0, 0), 1e-12);
    EXPECT_NEAR(v.semivariance(0, 7500.0, 0), v.semivariance(7500.0, 0, 0), 1e-12);
}

TEST(Variogram, TheAzimuthTurnsTheMajorAxisClockwiseFromNorth) {
    // Major axis to the east (azimuth 90), the minor (north) range a quarter of it.
    const Variogram v = one(ModelType::Spherical, 1.0, 100.0, {90.0, 0.0, 0.0, 0.25, 1.0});
    EXPECT_NEAR(v.semivariance(100.0, 0, 0), 1.0, 1e-12);
    EXPECT_NEAR(v.semivariance(0, 25.0, 0), 1.0, 1e-12);
    EXPECT_NEAR(v.semivariance(0, 12.5, 0), v.semivariance(50.0, 0, 0), 1e-12);
    // Azimuth 0: the major axis is north.
    const Variogram north = one(ModelType::Spherical, 1.0, 100.0, {0.0, 0.0, 0.0, 0.25, 1.0});
    EXPECT_NEAR(north.semivariance(0, 50.0, 0), v.semivariance(50.0, 0, 0), 1e-12);
}

TEST(Variogram, BadParametersAreRefusedWithTheModelNamed) {
    EXPECT_THROW(one(ModelType::Spherical, -1.0, 10.0), std::invalid_argument);
    EXPECT_THROW(one(ModelType::Spherical, 1.0, 0.0), std::invalid_argument);
    EXPECT_THROW(one(ModelType::Exponential, 1.0, NAN), std::invalid_argument);
    EXPECT_THROW(one(ModelType::Power, 1.0, 2.5), std::invalid_argument);
    EXPECT_THROW(one(ModelType::Spherical, 1.0, 10.0, {0, 0, 0, 0.0, 1.0}), std::invalid_argument);
    try {
        one(ModelType::Gaussian, 1.0, -3.0);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("Gau"), std::string::npos) << e.what();
    }
}

TEST(Variogram, GstatModelStringsParse) {
    const Variogram v = parseVariogram("0.1 Nug(0) + 4 Sph(15000)", {0, 0, 0, 1, 0.05});
    ASSERT_EQ(v.structures().size(), 2u);
    EXPECT_EQ(v.structures()[0].type, ModelType::Nugget);
    EXPECT_DOUBLE_EQ(v.structures()[0].partialSill, 0.1);
    EXPECT_EQ(v.structures()[1].type, ModelType::Spherical);
    EXPECT_DOUBLE_EQ(v.structures()[1].range, 15000.0);
    EXPECT_DOUBLE_EQ(v.structures()[1].anisotropy.ratioVertical, 0.05);
    EXPECT_TRUE(v.structures()[0].anisotropy.isotropic());
    const Variogram nested = parseVariogram("1 exp(300)+0.5 Gaussian( 40 )");
    EXPECT_EQ(nested.structures().size(), 2u);
    EXPECT_EQ(nested.structures()[1].type, ModelType::Gaussian);
    for (const char* bad :
         {"", "Sph(10)", "1 Sph", "1 Cubic(10)", "1 Sph(ten)", "1 Sph(10) x", "1 Sph(10) +"}) {
        EXPECT_THROW(parseVariogram(bad), std::invalid_argument) << bad;
    }
}

}  // namespace
}  // namespace seisview::borehole
