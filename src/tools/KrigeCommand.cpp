// seis krige: borehole samples onto a grid, into a kriged work area.

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "Interrupt.h"
#include "seisview/borehole/Gridding.h"
#include "seisview/borehole/Tops.h"
#include "seisview/borehole/VariogramFit.h"
#include "seisview/tools/Seis.h"
#include "seisview/wells/WellStore.h"

namespace seisview::tools {
namespace {

// A wrong command line found after parsing (a model name, a count of numbers): exit status 2.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

struct KrigeCommand {
    std::string samples;
    std::string target;
    std::string method = "ordinary";
    std::string variogram = "spherical";
    std::optional<double> sill;
    std::optional<double> range;
    std::optional<double> practicalRange;
    double nugget = 0.0;
    std::string model;
    bool fit = false;
    std::vector<double> anisotropy;
    std::vector<std::int64_t> grid;
    std::vector<double> bounds;
    std::size_t neighbours = 24;
    double radius = 0.0;
    std::size_t perOctant = 0;
    std::size_t perBorehole = 0;
    double power = 2.0;
    std::optional<double> mean;
    double spacing = 10.0;
    bool skipBadRows = false;
    std::string coincident = "mean";
    bool crossValidate = false;
    unsigned threads = 0;
    bool force = false;
    bool json = false;
    std::string property;            // a well store's values of this property
    std::vector<std::string> wells;  // a well store's wells to use (all when empty)
};

borehole::Anisotropy anisotropyOf(const std::vector<double>& values) {
    borehole::Anisotropy a;
    if (values.size() == 2) {  // 2-D: azimuth of the major axis and the minor/major ratio
        a.azimuthDeg = values[0];
        a.ratioMinor = values[1];
    } else if (values.size() == 5) {
        a = {values[0], values[1], values[2], values[3], values[4]};
    } else if (!values.empty()) {
        throw UsageError(
            "--anisotropy takes 2 numbers (azimuth, ratio) or gstat's 5 (azimuth, dip, rotation, "
            "minor ratio, vertical ratio)");
    }
    return a;
}

// The model the user gave: a gstat model string, or one structure with a total sill (nugget
// included) and gstat's range argument (or the practical range, converted).
borehole::Variogram modelOf(const KrigeCommand& c, const borehole::Anisotropy& anisotropy,
                            double variance, double cutoff) {
    if (!c.model.empty()) {
        return borehole::parseVariogram(c.model, anisotropy);
    }
    const borehole::ModelType type = borehole::parseModelType(c.variogram);
    double range = c.range.value_or(cutoff / 3.0);
    if (c.practicalRange) {
        range = *c.practicalRange;
        if (type == borehole::ModelType::Exponential) {
            range /= 3.0;
        } else if (type == borehole::ModelType::Gaussian) {
            range /= std::sqrt(3.0);
        }
    }
    const double sill = c.sill.value_or(variance);
    const double nugget = c.nugget;
    if (!(sill >= nugget)) {
        throw std::invalid_argument(
            "--sill is the total sill, nugget included: it must be at "
            "least --nugget");
    }
    std::vector<borehole::Structure> structures;
    if (nugget > 0.0 || c.fit) {
        // Fitting starts from a tenth of the sill as nugget when none is given.
        structures.push_back({borehole::ModelType::Nugget,
                              nugget > 0.0 ? nugget : (c.fit ? 0.1 * sill : 0.0),
                              0.0,
                              {}});
    }
    const double partial = sill - (structures.empty() ? 0.0 : structures.front().partialSill);
    structures.push_back({type, partial, range, anisotropy});
    return borehole::Variogram(std::move(structures));
}

nlohmann::ordered_json structuresJson(const borehole::Variogram& v) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& s : v.structures()) {
        nlohmann::ordered_json j{{"model", borehole::modelShortName(s.type)},
                                 {"psill", s.partialSill}};
        if (s.type != borehole::ModelType::Nugget) {
            j["range"] = s.range;
        }
        list.push_back(j);
    }
    return list;
}

// The neighbourhood in words, every limit that is used named.
std::string searchText(const borehole::SearchOptions& s) {
    std::ostringstream text;
    text << (s.neighbours == 0 ? std::string("every sample")
                               : "the " + std::to_string(s.neighbours) + " nearest samples");
    if (s.radius > 0.0) {
        text << " within " << s.radius;
    }
    if (s.perBorehole > 0) {
        text << ", at most " << s.perBorehole << " from one borehole";
    }
    if (s.perOctant > 0) {
        text << ", of those at most " << s.perOctant << " per octant";
    }
    return text.str();
}

/// The samples from a CSV file, or from a well store: its formation tops sampled down each hole,
/// or the values of --property.
borehole::SampleSet readKrigingSamples(const KrigeCommand& c, const borehole::ReadOptions& read) {
    if (!wells::isWellStoreLocation(c.samples)) {
        return borehole::readSamples(c.samples, read);
    }
    const auto store = wells::WellStore::openExisting(c.samples);
    if (!c.property.empty()) {
        return store->samples(c.property, c.wells, read);
    }
    return borehole::sampleTops(store->topsTable(c.wells), read);
}

int run(const KrigeCommand& c, const Console& console, std::ostream& out, std::ostream& err) {
    // What the command line says is checked before any file is read.
    borehole::Method method = borehole::Method::Ordinary;
    borehole::Anisotropy anisotropy;
    try {
        method = borehole::parseMethod(c.method);
        anisotropy = anisotropyOf(c.anisotropy);
        if (c.model.empty()) {
            borehole::parseModelType(c.variogram);
        } else {
            borehole::parseVariogram(c.model, anisotropy);
        }
        if ((!c.property.empty() || !c.wells.empty()) && !wells::isWellStoreLocation(c.samples)) {
            throw UsageError("--property and --wells choose from a well store; " +
                             wells::redactedLocation(c.samples) + " is not one");
        }
        if (c.grid.size() != 3) {
            throw UsageError("--grid takes NX,NY,NZ");
        }
        if (!c.bounds.empty() && c.bounds.size() != 6) {
            throw UsageError("--bounds takes X0,X1,Y0,Y1,Z0,Z1");
        }
    } catch (const std::invalid_argument& e) {
        err << "seis krige: " << e.what() << "\nusage: see seis krige --help\n";
        return kUsage;
    }
    const InterruptGuard guard;  // from here on Ctrl-C cancels: nothing half-made is left
    borehole::ReadOptions read;
    read.skipBadRows = c.skipBadRows;
    read.spacing = c.spacing;
    read.coincident = c.coincident == "first"  ? borehole::CoincidentPolicy::First
                      : c.coincident == "fail" ? borehole::CoincidentPolicy::Fail
                                               : borehole::CoincidentPolicy::Mean;
    const borehole::SampleSet set = readKrigingSamples(c, read);
    if (set.samples.empty()) {
        throw borehole::BoreholeError(set.path, 0, "holds no samples");
    }
    borehole::KrigeOptions options;
    borehole::GriddingOptions& g = options.gridding;
    g.threads = c.threads;
    g.estimator.method = method;
    g.estimator.power = c.power;
    g.estimator.search.neighbours = c.neighbours;
    g.estimator.search.radius = c.radius;
    g.estimator.search.perOctant = c.perOctant;
    g.estimator.search.perBorehole = c.perBorehole;
    // Indicator kriging models the indicators, whose variance is p (1 - p) at most 1/4: the
    // experimental variogram and default sill are the indicators' (of the commonest formation).
    const borehole::ModellingDefaults defaults =
        borehole::modellingDefaults(set, method, anisotropy);
    const std::vector<borehole::Sample>& modelled = defaults.modelled;
    const double variance = defaults.variance;
    g.estimator.mean = c.mean.value_or(defaults.mean);

    nlohmann::ordered_json extra;
    extra["command"] = "seis krige";
    const double cutoff = defaults.diagonal / 3.0;
    if (method != borehole::Method::Idw) {
        borehole::Variogram model = modelOf(c, anisotropy, variance, cutoff);
        if (c.fit) {
            borehole::ExperimentalOptions e;
            e.anisotropy = anisotropy;
            const auto bins = borehole::experimentalVariogram(modelled, e);
            const borehole::FitResult fitted = borehole::fitVariogram(bins, model);
            nlohmann::ordered_json table = nlohmann::ordered_json::array();
            for (const auto& b : bins) {
                table.push_back({{"distance", b.distance},
                                 {"semivariance", b.semivariance},
                                 {"pairs", b.pairs}});
            }
            extra["experimental_variogram"] = table;
            extra["fit"] = {{"initial", structuresJson(model)},
                            {"weights", "pairs / distance^2 (gstat fit.method 7)"},
                            {"weighted_squares", fitted.weightedSquares},
                            {"converged", fitted.converged}};
            model = fitted.model;
        }
        g.estimator.variogram = model;
    }
    if (c.crossValidate) {
        const auto cv = borehole::crossValidate(set.samples, g.estimator);
        double sum = 0.0, squares = 0.0, standardised = 0.0;
        std::size_t count = 0;
        for (const auto& r : cv) {
            if (std::isfinite(r.predicted)) {
                sum += r.residual();
                squares += r.residual() * r.residual();
                if (r.variance > 0.0) {
                    standardised += r.residual() * r.residual() / r.variance;
                }
                ++count;
            }
        }
        const double n = static_cast<double>(std::max<std::size_t>(count, 1));
        extra["cross_validation"] = {{"samples", count},
                                     {"mean_error", sum / n},
                                     {"rmse", std::sqrt(squares / n)},
                                     {"msdr", standardised / n}};
    }

    // The grid: nodes on the bounds (default: the samples' bounding box).
    std::vector<double> bounds = c.bounds;
    if (bounds.empty()) {
        bounds = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
        for (const auto& s : set.samples) {
            const double p[3] = {s.x, s.y, s.z};
            for (int i = 0; i < 3; ++i) {
                bounds[2 * i] = std::min(bounds[2 * i], p[i]);
                bounds[2 * i + 1] = std::max(bounds[2 * i + 1], p[i]);
            }
        }
    }
    for (int i = 0; i < 3; ++i) {
        g.grid.count[i] = c.grid[i];
        g.grid.first[i] = bounds[2 * i];
        g.grid.last[i] = bounds[2 * i + 1];
        if (c.bounds.empty() && c.grid[i] > 1 && !(bounds[2 * i + 1] > bounds[2 * i])) {
            throw std::invalid_argument(set.path + ": the samples do not spread along " +
                                        std::string(1, "xyz"[i]) +
                                        ": give --bounds, or one node along that axis");
        }
    }
    options.overwrite = c.force;
    options.extraJson = extra.dump();

    bool drew = false;
    const std::uint64_t nodes = g.grid.nodes();
    const auto progress = [&](const borehole::GriddingProgress& p) {
        if (console.errIsTerminal) {
            std::ostringstream rate;
            rate << std::fixed << std::setprecision(0) << std::setw(8)
                 << (p.seconds > 0.0 ? p.fraction * static_cast<double>(nodes) / p.seconds : 0.0)
                 << " nodes/s";
            err << progressLine("kriging", p.fraction, p.seconds, rate.str()) << std::flush;
            drew = true;
        }
        return !InterruptGuard::interrupted();
    };
    borehole::KrigeResult result;
    try {
        result = borehole::krigeToWorkArea(set, c.target, options, progress);
    } catch (...) {
        if (drew) {
            err << "\n";
        }
        throw;
    }
    if (drew) {
        err << "\n";
    }
    const borehole::GriddingStats& s = result.stats;
    const double rate = static_cast<double>(s.nodes) / std::max(s.seconds, 1e-9);
    std::vector<std::string> warnings = set.notes;
    warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());
    if (c.json) {
        nlohmann::ordered_json report;
        report["path"] = result.path;
        report["method"] = borehole::methodName(method);
        report["samples"] = set.samples.size();
        report["formations"] = set.formations.size();
        if (method != borehole::Method::Idw) {
            report["variogram"] = structuresJson(g.estimator.variogram);
        }
        report["search"] = searchText(g.estimator.search);
        report["grid"] = {{"count", g.grid.count},
                          {"first", g.grid.first},
                          {"last", g.grid.last},
                          {"step", {g.grid.step(0), g.grid.step(1), g.grid.step(2)}}};
        report["nodes"] = s.nodes;
        report["unestimated"] = s.unestimated;
        report["systems_solved"] = s.systemsSolved;
        report["systems_reused"] = s.systemsReused;
        report["seconds"] = s.seconds;
        report["nodes_per_second"] = rate;
        const auto kriging = nlohmann::ordered_json::parse(result.manifest.krigingJson);
        for (const char* key : {"fit", "experimental_variogram", "cross_validation"}) {
            if (kriging.contains(key)) {
                report[key] = kriging[key];
            }
        }
        report["arrays"] = nlohmann::ordered_json::array({result.manifest.volume.array});
        for (const auto& a : result.manifest.arrays) {
            report["arrays"].push_back(a.name);
        }
        report["warnings"] = warnings;
        out << report.dump() << "\n";
        return kSuccess;
    }
    out << result.path << ": "
        << (method == borehole::Method::Idw
                ? std::string("inverse distance weighting")
                : std::string(borehole::methodName(method)) + " kriging")
        << " of " << set.samples.size() << " samples onto " << g.grid.count[0] << " x "
        << g.grid.count[1] << " x " << g.grid.count[2] << " nodes; " << std::fixed
        << std::setprecision(2) << s.seconds << " s, " << std::setprecision(0) << rate
        << " nodes/s\n";
    out << "  search: " << searchText(g.estimator.search) << "\n";
    if (method != borehole::Method::Idw) {
        out << "  variogram:\n";
        std::istringstream lines(g.estimator.variogram.describe());
        for (std::string line; std::getline(lines, line);) {
            out << "    " << line << "\n";
        }
    }
    const auto kriging = nlohmann::ordered_json::parse(result.manifest.krigingJson);
    if (kriging.contains("experimental_variogram")) {
        out << "  experimental variogram (distance, semivariance, pairs):\n";
        for (const auto& b : kriging["experimental_variogram"]) {
            out << "    " << std::setprecision(6) << std::defaultfloat
                << b["distance"].get<double>() << "  " << b["semivariance"].get<double>() << "  "
                << b["pairs"].get<std::uint64_t>() << "\n";
        }
    }
    if (kriging.contains("cross_validation")) {
        const auto& cv = kriging["cross_validation"];
        out << std::defaultfloat << std::setprecision(5) << "  cross-validation: mean error "
            << cv["mean_error"].get<double>() << ", RMSE " << cv["rmse"].get<double>() << ", MSDR "
            << cv["msdr"].get<double>() << "\n";
    }
    for (const std::string& warning : warnings) {
        out << "  note: " << warning << "\n";
    }
    return kSuccess;
}

}  // namespace

void addKrigeCommand(CLI::App& app, Action& action, const Console& console) {
    auto c = std::make_shared<KrigeCommand>();
    CLI::App* command = app.add_subcommand(
        "krige", "interpolate borehole samples onto a grid, into a kriged work area");
    command
        ->add_option("samples", c->samples,
                     "CSV of samples (x,y,z,value or x,y,z,formation), a formation-top "
                     "table (x,y,name,altitude,top,base,formation), or a well store (an SQLite "
                     "file or a postgresql:// connection string: its tops, or --property)")
        ->required();
    command->add_option("workarea", c->target, "the work area folder to create")->required();
    command->add_option("--method", c->method, "ordinary, simple, indicator (formations) or idw")
        ->capture_default_str();
    command
        ->add_option("--variogram", c->variogram,
                     "spherical, exponential, gaussian, linear or power")
        ->capture_default_str();
    command->add_option("--sill", c->sill,
                        "total sill, nugget included (default: the samples' variance)");
    command->add_option("--range", c->range,
                        "gstat's range argument: spherical reaches its sill there; exponential is "
                        "1-exp(-h/R), practical range 3R; gaussian 1-exp(-(h/R)^2), practical "
                        "range sqrt(3)R (default: a ninth of the samples' diagonal)");
    command
        ->add_option("--practical-range", c->practicalRange,
                     "the distance where the model reaches 95% of its sill, converted to "
                     "gstat's range")
        ->excludes("--range");
    command->add_option("--nugget", c->nugget, "nugget")->capture_default_str();
    command
        ->add_option("--model", c->model,
                     "a sum of structures in gstat's syntax, e.g. \"0.1 Nug(0) + 4 Sph(15000)\"")
        ->excludes("--variogram")
        ->excludes("--sill")
        ->excludes("--range");
    command->add_flag("--fit", c->fit,
                      "fit the model's sills and ranges to the experimental variogram (weighted "
                      "least squares as gstat's fit.variogram), starting from what is given");
    command
        ->add_option("--anisotropy", c->anisotropy,
                     "AZIMUTH,RATIO (2-D) or gstat's AZIMUTH,DIP,ROTATION,MINOR,VERTICAL; e.g. "
                     "0,0,0,1,0.05 for vertical ranges a twentieth of horizontal ones")
        ->delimiter(',');
    command->add_option("--grid", c->grid, "NX,NY,NZ: nodes along x, y and z")
        ->delimiter(',')
        ->required();
    command
        ->add_option("--bounds", c->bounds,
                     "X0,X1,Y0,Y1,Z0,Z1: the first and last node on each axis (default: the "
                     "samples' bounding box)")
        ->delimiter(',');
    command
        ->add_option("--neighbours", c->neighbours,
                     "the K nearest samples by plain distance, as gstat's nmax (0: all)")
        ->capture_default_str();
    command->add_option("--radius", c->radius, "only samples this close (gstat's maxdist)");
    command->add_option("--octant", c->perOctant,
                        "of the neighbours, at most this many per octant (gstat's omax)");
    command->add_option("--per-borehole", c->perBorehole,
                        "at most this many neighbours from one borehole");
    command->add_option("--power", c->power, "inverse distance power")->capture_default_str();
    command->add_option("--mean", c->mean, "simple kriging's mean (default: the samples' mean)");
    command
        ->add_option("--spacing", c->spacing,
                     "formation-top tables: the sample spacing down each hole")
        ->capture_default_str();
    command->add_option("--property", c->property,
                        "a well store: krige the values of this property instead of the tops");
    command->add_option("--wells", c->wells, "a well store: only these wells (comma-separated)")
        ->delimiter(',');
    command->add_flag("--skip-bad-rows", c->skipBadRows,
                      "skip rows that do not parse (counted and reported) instead of stopping");
    command
        ->add_option("--coincident", c->coincident,
                     "samples at one point: mean (merged), first, or fail")
        ->check(CLI::IsMember({"mean", "first", "fail"}))
        ->capture_default_str();
    command->add_flag("--cross-validate", c->crossValidate,
                      "leave-one-out cross-validation of the model, reported and saved");
    command->add_option("--threads", c->threads, "threads (0: one per core)")
        ->capture_default_str()
        ->check(CLI::Range(0u, 256u));
    command->add_flag("--force", c->force, "replace an existing work area");
    command->add_flag("--json", c->json, "print one JSON object");
    command->callback([c, &action, console] {
        action = [c, console](std::ostream& out, std::ostream& err) {
            return run(*c, console, out, err);
        };
    });
}

}  // namespace seisview::tools
