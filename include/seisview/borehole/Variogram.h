#pragma once
// Variogram models as gstat writes them: a sum of structures (nugget, spherical, exponential,
// Gaussian, linear, power), each with a partial sill, gstat's `range` argument and a geometric
// anisotropy (gstat's and GSLIB's five parameters).

#include <string>
#include <vector>

namespace seisview::borehole {

enum class ModelType { Nugget, Spherical, Exponential, Gaussian, Linear, Power };

/// "Nug", "Sph", "Exp", "Gau", "Lin", "Pow": gstat's short names.
const char* modelShortName(ModelType type);
/// Parses a full or short name (spherical, sph, exponential, exp, gaussian, gau, nugget, nug,
/// linear, lin, power, pow); throws std::invalid_argument naming the word.
ModelType parseModelType(const std::string& name);

/// gstat's anis = c(p, q, r, s, t): the major axis's azimuth (degrees clockwise from north, +y),
/// its dip and a rotation about it, then the ratios of the minor horizontal range and of the
/// vertical range to the major range. All zero angles and unit ratios: isotropic.
struct Anisotropy {
    double azimuthDeg = 0.0;
    double dipDeg = 0.0;
    double rotationDeg = 0.0;
    double ratioMinor = 1.0;
    double ratioVertical = 1.0;

    bool isotropic() const {
        return azimuthDeg == 0.0 && dipDeg == 0.0 && rotationDeg == 0.0 && ratioMinor == 1.0 &&
               ratioVertical == 1.0;
    }
};

/// GSLIB's setrot (GSLIB 2nd ed., p. 27), which gstat's anisotropy follows: the matrix that
/// rotates a lag into the ellipsoid's axes and divides its minor and vertical components by their
/// ratios, so that every direction's range becomes the major range.
void anisotropyMatrix(const Anisotropy& anisotropy, double matrix[3][3]);

/// One structure. `range` is gstat's argument: spherical reaches its sill at `range`;
/// exponential is 1 - exp(-h/range) (practical range 3 range); Gaussian 1 - exp(-(h/range)^2)
/// (practical range sqrt(3) range); linear is partialSill * min(h / range, 1), or slope
/// partialSill when range is 0; power is partialSill * h^range (0 < range < 2). A nugget has no
/// range.
struct Structure {
    ModelType type = ModelType::Spherical;
    double partialSill = 1.0;
    double range = 1.0;
    Anisotropy anisotropy;
};

class Variogram {
  public:
    Variogram() = default;
    explicit Variogram(std::vector<Structure> structures);

    const std::vector<Structure>& structures() const { return structures_; }
    /// The semivariance at lag (dx, dy, dz); 0 at lag 0 exactly, nugget included just beyond.
    double semivariance(double dx, double dy, double dz) const;
    /// The semivariance of an isotropic lag h measured in the major axis's units.
    double semivarianceAt(double h) const;
    /// sill - semivariance for a bounded model; -semivariance for an unbounded one (a
    /// pseudo-covariance: ordinary kriging's weights are the same, simple kriging needs a sill).
    double covariance(double dx, double dy, double dz) const {
        return covarianceShift_ - semivariance(dx, dy, dz);
    }
    /// covariance() of an isotropic lag h in the major axis's units.
    double covarianceAt(double h) const { return covarianceShift_ - semivarianceAt(h); }
    /// When every structure but the nugget has the same anisotropy, fills its matrix and returns
    /// true: lags may then be scaled once per point (|M p - M q|) instead of once per pair.
    bool commonAnisotropy(double matrix[3][3]) const;
    /// Every structure reaches a sill (no linear or power one).
    bool bounded() const { return bounded_; }
    /// The total sill, nugget included (bounded models).
    double sill() const { return sill_; }
    double nugget() const;
    /// The model as gstat's print of vgm() would list it, one structure a line.
    std::string describe() const;

  private:
    struct Prepared {
        ModelType type;
        double partialSill;
        double inverseRange;
        double exponent;
        bool anisotropic;
        double rotation[3][3];  // lag -> scaled lag (ranges become the major range)
    };
    /// One structure's semivariance at a scaled lag h > 0.
    static double structureValue(const Prepared& p, double h);
    std::vector<Structure> structures_;
    std::vector<Prepared> prepared_;
    bool bounded_ = true;
    double sill_ = 0.0;
    double covarianceShift_ = 0.0;
};

/// Parses gstat's model syntax, "0.1 Nug(0) + 4 Sph(15000)": terms of a partial sill, a model
/// name and its range (a power model's exponent) in brackets, joined by '+'. `anisotropy` applies
/// to every structure but the nugget. Throws std::invalid_argument saying which term is wrong.
Variogram parseVariogram(const std::string& text, const Anisotropy& anisotropy = {});

}  // namespace seisview::borehole
