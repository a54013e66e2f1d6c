#include "seisview/borehole/Variogram.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace seisview::borehole {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

bool unbounded(const Structure& s) {
    return s.type == ModelType::Power || (s.type == ModelType::Linear && s.range == 0.0);
}

}  // namespace

void anisotropyMatrix(const Anisotropy& a, double m[3][3]) {
    const double alpha =
        (a.azimuthDeg >= 0.0 && a.azimuthDeg < 270.0 ? 90.0 - a.azimuthDeg : 450.0 - a.azimuthDeg) *
        kDegree;
    const double beta = -a.dipDeg * kDegree;
    const double theta = a.rotationDeg * kDegree;
    const double sina = std::sin(alpha), cosa = std::cos(alpha);
    const double sinb = std::sin(beta), cosb = std::cos(beta);
    const double sint = std::sin(theta), cost = std::cos(theta);
    const double minor = 1.0 / a.ratioMinor;
    const double vertical = 1.0 / a.ratioVertical;
    m[0][0] = cosb * cosa;
    m[0][1] = cosb * sina;
    m[0][2] = -sinb;
    m[1][0] = minor * (-cost * sina + sint * sinb * cosa);
    m[1][1] = minor * (cost * cosa + sint * sinb * sina);
    m[1][2] = minor * (sint * cosb);
    m[2][0] = vertical * (sint * sina + cost * sinb * cosa);
    m[2][1] = vertical * (-sint * cosa + cost * sinb * sina);
    m[2][2] = vertical * (cost * cosb);
}

const char* modelShortName(ModelType type) {
    switch (type) {
        case ModelType::Nugget:
            return "Nug";
        case ModelType::Spherical:
            return "Sph";
        case ModelType::Exponential:
            return "Exp";
        case ModelType::Gaussian:
            return "Gau";
        case ModelType::Linear:
            return "Lin";
        case ModelType::Power:
            return "Pow";
    }
    return "?";
}

ModelType parseModelType(const std::string& name) {
    std::string word;
    for (char c : name) {
        word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
    if (word == "spherical" || word == "sph")
        return ModelType::Spherical;
    if (word == "exponential" || word == "exp")
        return ModelType::Exponential;
    if (word == "gaussian" || word == "gau")
        return ModelType::Gaussian;
    if (word == "nugget" || word == "nug")
        return ModelType::Nugget;
    if (word == "linear" || word == "lin")
        return ModelType::Linear;
    if (word == "power" || word == "pow")
        return ModelType::Power;
    throw std::invalid_argument("'" + name +
                                "' is not a variogram model (spherical, exponential, gaussian, "
                                "nugget, linear, power)");
}

Variogram::Variogram(std::vector<Structure> structures) : structures_(std::move(structures)) {
    for (const Structure& s : structures_) {
        const std::string name = modelShortName(s.type);
        if (!std::isfinite(s.partialSill) || s.partialSill < 0.0) {
            throw std::invalid_argument(name + ": the partial sill must be a number >= 0");
        }
        if (s.type != ModelType::Nugget) {
            const bool rangeOk =
                s.type == ModelType::Power
                    ? s.range > 0.0 && s.range < 2.0
                    : (s.type == ModelType::Linear ? s.range >= 0.0 : s.range > 0.0);
            if (!std::isfinite(s.range) || !rangeOk) {
                throw std::invalid_argument(name + (s.type == ModelType::Power
                                                        ? ": the exponent must lie in (0, 2)"
                                                        : ": the range must be a number > 0"));
            }
        }
        const Anisotropy& a = s.anisotropy;
        if (!(a.ratioMinor > 0.0 && a.ratioMinor <= 1.0 && a.ratioVertical > 0.0 &&
              std::isfinite(a.ratioVertical) && std::isfinite(a.azimuthDeg) &&
              std::isfinite(a.dipDeg) && std::isfinite(a.rotationDeg))) {
            throw std::invalid_argument(name +
                                        ": anisotropy ratios must lie in (0, 1] for the minor "
                                        "axis and be > 0 for the vertical one");
        }
        Prepared p{};
        p.type = s.type;
        p.partialSill = s.partialSill;
        p.inverseRange = s.range > 0.0 && s.type != ModelType::Power ? 1.0 / s.range : 0.0;
        p.exponent = s.range;
        p.anisotropic = !a.isotropic();
        anisotropyMatrix(a, p.rotation);
        prepared_.push_back(p);
        if (unbounded(s)) {
            bounded_ = false;
        }
        sill_ += s.partialSill;
    }
    covarianceShift_ = bounded_ ? sill_ : 0.0;
}

bool Variogram::commonAnisotropy(double matrix[3][3]) const {
    const Anisotropy* common = nullptr;
    for (const Structure& s : structures_) {
        if (s.type == ModelType::Nugget) {
            continue;
        }
        const Anisotropy& a = s.anisotropy;
        if (common != nullptr &&
            (a.azimuthDeg != common->azimuthDeg || a.dipDeg != common->dipDeg ||
             a.rotationDeg != common->rotationDeg || a.ratioMinor != common->ratioMinor ||
             a.ratioVertical != common->ratioVertical)) {
            return false;
        }
        common = &a;
    }
    anisotropyMatrix(common != nullptr ? *common : Anisotropy{}, matrix);
    return true;
}

double Variogram::nugget() const {
    double total = 0.0;
    for (const Structure& s : structures_) {
        if (s.type == ModelType::Nugget) {
            total += s.partialSill;
        }
    }
    return total;
}

double Variogram::semivarianceAt(double h) const {
    double gamma = 0.0;
    if (h > 0.0) {
        for (const Prepared& p : prepared_) {
            gamma += structureValue(p, h);
        }
    }
    return gamma;
}

double Variogram::semivariance(double dx, double dy, double dz) const {
    const double isotropic = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (isotropic == 0.0) {
        return 0.0;
    }
    double gamma = 0.0;
    for (const Prepared& p : prepared_) {
        double h = isotropic;
        if (p.anisotropic) {
            const double u = p.rotation[0][0] * dx + p.rotation[0][1] * dy + p.rotation[0][2] * dz;
            const double v = p.rotation[1][0] * dx + p.rotation[1][1] * dy + p.rotation[1][2] * dz;
            const double w = p.rotation[2][0] * dx + p.rotation[2][1] * dy + p.rotation[2][2] * dz;
            h = std::sqrt(u * u + v * v + w * w);
        }
        gamma += structureValue(p, h);
    }
    return gamma;
}

double Variogram::structureValue(const Prepared& p, double h) {
    const double r = h * p.inverseRange;
    switch (p.type) {
        case ModelType::Nugget:
            return p.partialSill;
        case ModelType::Spherical:
            return r >= 1.0 ? p.partialSill : p.partialSill * r * (1.5 - 0.5 * r * r);
        case ModelType::Exponential:
            return p.partialSill * -std::expm1(-r);
        case ModelType::Gaussian:
            return p.partialSill * -std::expm1(-r * r);
        case ModelType::Linear:
            return p.inverseRange == 0.0 ? p.partialSill * h : p.partialSill * std::min(r, 1.0);
        case ModelType::Power:
            return p.partialSill * std::pow(h, p.exponent);
    }
    return 0.0;
}

std::string Variogram::describe() const {
    std::ostringstream text;
    text << std::setprecision(8);
    for (const Structure& s : structures_) {
        text << modelShortName(s.type) << " psill " << s.partialSill;
        if (s.type != ModelType::Nugget) {
            text << (s.type == ModelType::Power ? " exponent " : " range ") << s.range;
        }
        const Anisotropy& a = s.anisotropy;
        if (!a.isotropic() && s.type != ModelType::Nugget) {
            text << " anis(" << a.azimuthDeg << ", " << a.dipDeg << ", " << a.rotationDeg << ", "
                 << a.ratioMinor << ", " << a.ratioVertical << ")";
        }
        text << "\n";
    }
    return text.str();
}

Variogram parseVariogram(const std::string& text, const Anisotropy& anisotropy) {
    std::vector<Structure> structures;
    std::size_t begin = 0;
    while (begin <= text.size()) {
        std::size_t end = text.find('+', begin);
        if (end == std::string::npos) {
            end = text.size();
        }
        const std::string term = text.substr(begin, end - begin);
        const auto fail = [&](const std::string& why) {
            return std::invalid_argument("variogram term '" + term + "': " + why +
                                         " (write terms as PSILL MODEL(RANGE), e.g. "
                                         "\"0.1 Nug(0) + 4 Sph(15000)\")");
        };
        std::istringstream in(term);
        double psill = 0.0;
        if (!(in >> psill)) {
            throw fail("no partial sill");
        }
        std::string rest;
        std::getline(in, rest);
        const std::size_t open = rest.find('(');
        const std::size_t close = rest.find(')');
        if (open == std::string::npos || close == std::string::npos || close < open) {
            throw fail("no (RANGE) after the model name");
        }
        std::string name = rest.substr(0, open);
        name.erase(std::remove_if(name.begin(), name.end(),
                                  [](unsigned char c) { return std::isspace(c) != 0; }),
                   name.end());
        Structure s;
        try {
            s.type = parseModelType(name);
        } catch (const std::invalid_argument& e) {
            throw fail(e.what());
        }
        std::istringstream range(rest.substr(open + 1, close - open - 1));
        if (!(range >> s.range)) {
            throw fail("the range is not a number");
        }
        std::string trailing;
        if (range >> trailing || rest.find_first_not_of(" \t", close + 1) != std::string::npos) {
            throw fail("unexpected text");
        }
        s.partialSill = psill;
        if (s.type == ModelType::Nugget) {
            s.range = 0.0;
        } else {
            s.anisotropy = anisotropy;
        }
        structures.push_back(s);
        begin = end + 1;
    }
    return Variogram(std::move(structures));
}

}  // namespace seisview::borehole
