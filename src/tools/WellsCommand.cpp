// seis wells: the well store from the command line (import, list, show, export).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "seisview/borehole/Tops.h"
#include "seisview/tools/Seis.h"
#include "seisview/wells/WellStore.h"
#include "seisview/workarea/AtomicFile.h"

namespace seisview::tools {
namespace {

struct ImportCommand {
    std::string source;
    std::string store;
    bool skipBadRows = false;
    std::string well;
    std::optional<double> x;
    std::optional<double> y;
    std::optional<double> elevation;
    std::optional<double> totalDepth;
    std::string crs;
    bool json = false;
};

struct ListCommand {
    std::string store;
    bool json = false;
};

struct ShowCommand {
    std::string store;
    std::string well;
    bool json = false;
};

struct ExportCommand {
    std::string store;
    std::string output;
    std::string table = "tops";
    std::string property;
    std::vector<std::string> wells;
};

struct RemoveCommand {
    std::string store;
    std::vector<std::string> wells;
};

using nlohmann::ordered_json;

ordered_json optionalJson(const std::optional<double>& v) {
    return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json headerJson(const wells::WellHeader& h) {
    return {{"name", h.name}, {"x", h.x},
            {"y", h.y},       {"elevation", optionalJson(h.elevation)},
            {"crs", h.crs},   {"total_depth", optionalJson(h.totalDepth)}};
}

// Coordinates and depths in a table: to the centimetre.
std::string number(double v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << v;
    return s.str();
}

std::string optionalText(const std::optional<double>& v) {
    return v ? number(*v) : std::string("-");
}

// Exact numbers for files read back: the shortest text that reads as the same double.
std::string exact(double v) {
    std::ostringstream s;
    s.precision(std::numeric_limits<double>::max_digits10);
    s << v;
    const std::string full = s.str();
    for (int digits = 6; digits < std::numeric_limits<double>::max_digits10; ++digits) {
        std::ostringstream shorter;
        shorter.precision(digits);
        shorter << v;
        if (std::stod(shorter.str()) == v) {
            return shorter.str();
        }
    }
    return full;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) {
        return s;
    }
    std::string out = "\"";
    for (char c : s) {
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return out + "\"";
}

int runImport(const ImportCommand& c, std::ostream& out) {
    if (wells::isWellStoreLocation(c.source)) {
        throw std::invalid_argument(wells::redactedLocation(c.source) +
                                    " is a well store, not a file to import: the file comes "
                                    "first, then the store (seis wells import FILE STORE)");
    }
    const bool wellOptions = !c.well.empty() || c.x || c.y || c.elevation || c.totalDepth;
    if (wellOptions && !borehole::isStriplog(c.source)) {
        throw std::invalid_argument(c.source +
                                    ": --well, --x, --y, --elevation and --total-depth are for a "
                                    "striplog of one well; this file names its wells itself");
    }
    wells::SourceOptions options;
    options.read.skipBadRows = c.skipBadRows;
    options.striplogName = c.well;
    options.crs = c.crs;
    options.striplogTotalDepth = c.totalDepth;
    if (c.x || c.y || c.elevation) {
        if (!c.x || !c.y || !c.elevation) {
            throw std::invalid_argument(
                "a striplog's well position takes --x, --y and --elevation together");
        }
        borehole::WellPosition position;
        position.name = c.well;
        position.x = *c.x;
        position.y = *c.y;
        position.altitude = *c.elevation;
        position.totalDepth = c.totalDepth;
        options.striplogWell = position;
    }
    // Read the whole file first: a bad row stops before the store is touched.
    const wells::ImportData data = wells::readImportSource(c.source, options);
    const bool created = !wells::isPostgresLocation(c.store) && !std::filesystem::exists(c.store);
    std::unique_ptr<wells::WellStore> store;
    wells::ImportReport r;
    try {
        store = wells::WellStore::open(c.store);
        r = store->import(data);
    } catch (...) {
        if (created) {
            // A store this command made for an import that failed: nothing left behind.
            store.reset();
            std::error_code ignored;
            std::filesystem::remove(c.store, ignored);
            std::filesystem::remove(c.store + "-journal", ignored);
        }
        throw;
    }
    if (c.json) {
        ordered_json report = {{"store", store->location()},
                               {"source", c.source},
                               {"wells_added", r.wellsAdded},
                               {"wells_updated", r.wellsUpdated},
                               {"tops", r.tops},
                               {"values", r.values},
                               {"formations_added", r.formationsAdded},
                               {"rows", r.rows},
                               {"skipped_rows", r.skippedRows},
                               {"notes", r.notes}};
        out << report.dump() << "\n";
        return kSuccess;
    }
    out << store->location() << ": imported " << c.source << ": " << r.wellsAdded + r.wellsUpdated
        << (r.wellsAdded + r.wellsUpdated == 1 ? " well" : " wells") << " (" << r.wellsAdded
        << " added, " << r.wellsUpdated << " updated), " << r.tops << " tops, " << r.values
        << " values, " << r.formationsAdded << " new formations\n";
    for (const auto& note : r.notes) {
        out << "  note: " << note << "\n";
    }
    return kSuccess;
}

int runList(const ListCommand& c, std::ostream& out) {
    const auto store = wells::WellStore::openExisting(c.store);
    const auto list = store->wells();
    const auto formations = store->formations();
    if (c.json) {
        ordered_json report = {{"store", store->location()},
                               {"backend", store->postgres() ? "postgresql" : "sqlite"},
                               {"schema_version", store->schemaVersion()}};
        report["wells"] = ordered_json::array();
        for (const auto& w : list) {
            ordered_json well = headerJson(w.header);
            well["tops"] = w.tops;
            well["values"] = w.values;
            well["formations"] = w.formations;
            well["properties"] = w.properties;
            report["wells"].push_back(well);
        }
        report["formations"] = ordered_json::array();
        for (const auto& f : formations) {
            report["formations"].push_back(
                {{"name", f.name}, {"code", f.code}, {"order", f.order}, {"colour", f.colour}});
        }
        report["properties"] = store->properties();
        out << report.dump() << "\n";
        return kSuccess;
    }
    out << store->location() << ": " << list.size() << (list.size() == 1 ? " well, " : " wells, ")
        << formations.size() << " formations (schema version " << store->schemaVersion() << ")\n";
    if (list.empty()) {
        return kSuccess;
    }
    std::size_t width = 4;
    for (const auto& w : list) {
        width = std::max(width, w.header.name.size());
    }
    out << "  " << std::left << std::setw(static_cast<int>(width)) << "well" << std::right
        << std::setw(14) << "x" << std::setw(14) << "y" << std::setw(11) << "elevation"
        << std::setw(6) << "tops" << std::setw(8) << "values"
        << "  formations\n";
    for (const auto& w : list) {
        std::string names;
        for (const auto& f : w.formations) {
            names += (names.empty() ? "" : ", ") + f;
        }
        out << "  " << std::left << std::setw(static_cast<int>(width)) << w.header.name
            << std::right << std::setw(14) << number(w.header.x) << std::setw(14)
            << number(w.header.y) << std::setw(11) << optionalText(w.header.elevation)
            << std::setw(6) << w.tops << std::setw(8) << w.values << "  " << names << "\n";
    }
    return kSuccess;
}

int runShow(const ShowCommand& c, std::ostream& out) {
    const auto store = wells::WellStore::openExisting(c.store);
    const auto record = store->well(c.well);
    if (!record) {
        throw wells::WellStoreError(store->location(), "no well '" + c.well + "'");
    }
    const wells::WellHeader& h = record->header;
    std::map<std::string, std::vector<const wells::ValueRecord*>> byProperty;
    for (const auto& v : record->values) {
        byProperty[v.property].push_back(&v);
    }
    if (c.json) {
        ordered_json report = headerJson(h);
        report["source"] = record->source;
        report["imported_at"] = record->importedAt;
        report["tops"] = ordered_json::array();
        for (const auto& t : record->tops) {
            report["tops"].push_back(
                {{"formation", t.formation}, {"top", t.top}, {"base", optionalJson(t.base)}});
        }
        report["values"] = ordered_json::array();
        for (const auto& v : record->values) {
            ordered_json value = {{"property", v.property}, {"x", v.x}, {"y", v.y}, {"z", v.z}};
            if (v.formation.empty()) {
                value["value"] = optionalJson(v.value);
            } else {
                value["formation"] = v.formation;
            }
            report["values"].push_back(value);
        }
        out << report.dump() << "\n";
        return kSuccess;
    }
    out << h.name << " in " << store->location() << "\n"
        << "  collar       x " << number(h.x) << ", y " << number(h.y) << ", elevation "
        << optionalText(h.elevation) << (h.crs.empty() ? "" : " (" + h.crs + ")") << "\n"
        << "  total depth  " << optionalText(h.totalDepth) << "\n"
        << "  imported     " << (record->source.empty() ? "-" : record->source)
        << (record->importedAt.empty() ? "" : " at " + record->importedAt) << "\n";
    if (!record->tops.empty()) {
        out << "  tops (depth below the collar" << (h.elevation ? "; z = elevation - depth" : "")
            << ")\n"
            << "    " << std::left << std::setw(24) << "formation" << std::right << std::setw(13)
            << "top" << std::setw(13) << "base" << std::setw(13) << "thickness";
        if (h.elevation) {
            out << std::setw(13) << "top z";
        }
        out << "\n";
        for (const auto& t : record->tops) {
            out << "    " << std::left << std::setw(24) << t.formation << std::right
                << std::setw(13) << number(t.top) << std::setw(13) << optionalText(t.base)
                << std::setw(13) << (t.base ? number(*t.base - t.top) : std::string("-"));
            if (h.elevation) {
                out << std::setw(13) << number(*h.elevation - t.top);
            }
            out << "\n";
        }
    }
    for (const auto& [property, values] : byProperty) {
        out << "  " << property << ": " << values.size() << " samples";
        if (values.front()->formation.empty()) {
            double lo = HUGE_VAL;
            double hi = -HUGE_VAL;
            for (const auto* v : values) {
                if (v->value) {
                    lo = std::min(lo, *v->value);
                    hi = std::max(hi, *v->value);
                }
            }
            out << ", " << number(lo) << " to " << number(hi);
        } else {
            out << " of formations";
        }
        out << "\n";
    }
    return kSuccess;
}

// In the store's order (wells as imported, tops by depth): the table krige reads gives the same
// samples as the store itself.
std::string exportTops(const wells::WellStore& store, const std::vector<std::string>& names,
                       std::size_t& rows, std::vector<std::string>& notes) {
    std::ostringstream csv;
    csv << "name,x,y,altitude,top,base,formation\n";
    const borehole::TopsTable table = store.topsTable(names);
    notes = table.notes;
    for (const auto& in : table.intervals) {
        csv << csvField(in.well) << "," << exact(in.x) << "," << exact(in.y) << ","
            << exact(in.altitude) << "," << exact(in.top) << ","
            << (in.base ? exact(*in.base) : std::string()) << "," << csvField(in.formation) << "\n";
        ++rows;
    }
    return csv.str();
}

std::string exportValues(const wells::WellStore& store, const ExportCommand& c, std::size_t& rows) {
    std::string property = c.property;
    if (property.empty()) {
        const auto properties = store.properties();
        if (properties.size() != 1) {
            throw std::invalid_argument(properties.empty()
                                            ? "the store holds no values"
                                            : "the store holds several properties: choose one with "
                                              "--property");
        }
        property = properties.front();
    }
    std::ostringstream csv;
    bool header = false;
    std::vector<std::string> wanted = c.wells;
    if (wanted.empty()) {
        for (const auto& w : store.wells()) {
            wanted.push_back(w.header.name);
        }
    }
    for (const auto& name : wanted) {
        const auto record = store.well(name);
        if (!record) {
            throw wells::WellStoreError(store.location(), "no well '" + name + "'");
        }
        for (const auto& v : record->values) {
            if (v.property != property) {
                continue;
            }
            if (!header) {
                csv << "well,x,y,z," << csvField(v.formation.empty() ? property : "formation")
                    << "\n";
                header = true;
            }
            csv << csvField(name) << "," << exact(v.x) << "," << exact(v.y) << "," << exact(v.z)
                << "," << (v.formation.empty() ? exact(*v.value) : csvField(v.formation)) << "\n";
            ++rows;
        }
    }
    if (!header) {
        throw wells::WellStoreError(store.location(), "no values of '" + property + "'");
    }
    return csv.str();
}

std::string exportHeads(const wells::WellStore& store, const std::vector<std::string>& names,
                        std::size_t& rows) {
    for (const auto& name : names) {
        if (!store.well(name)) {
            throw wells::WellStoreError(store.location(), "no well '" + name + "'");
        }
    }
    std::ostringstream csv;
    csv << "name,x,y,elevation,total_depth,crs\n";
    for (const auto& w : store.wells()) {
        if (!names.empty() && std::find(names.begin(), names.end(), w.header.name) == names.end()) {
            continue;
        }
        const auto& h = w.header;
        csv << csvField(h.name) << "," << exact(h.x) << "," << exact(h.y) << ","
            << (h.elevation ? exact(*h.elevation) : std::string()) << ","
            << (h.totalDepth ? exact(*h.totalDepth) : std::string()) << "," << csvField(h.crs)
            << "\n";
        ++rows;
    }
    return csv.str();
}

int runExport(const ExportCommand& c, std::ostream& out) {
    const auto store = wells::WellStore::openExisting(c.store);
    std::size_t rows = 0;
    std::vector<std::string> notes;
    const std::string text = c.table == "tops"     ? exportTops(*store, c.wells, rows, notes)
                             : c.table == "values" ? exportValues(*store, c, rows)
                                                   : exportHeads(*store, c.wells, rows);
    if (rows == 0) {
        throw wells::WellStoreError(store->location(), "nothing to export: no " + c.table);
    }
    workarea::writeFileAtomically(c.output, "the exported " + c.table,
                                  [&](std::ostream& file) { file << text; });
    out << c.output << ": " << rows << " rows of " << c.table << " from " << store->location()
        << "\n";
    for (const auto& note : notes) {
        out << "  note: " << note << "\n";
    }
    return kSuccess;
}

int runRemove(const RemoveCommand& c, std::ostream& out) {
    const auto store = wells::WellStore::openExisting(c.store);
    for (const auto& name : c.wells) {
        if (!store->well(name)) {
            throw wells::WellStoreError(store->location(), "no well '" + name + "'");
        }
    }
    for (const auto& name : c.wells) {
        store->removeWell(name);
        out << store->location() << ": removed " << name << "\n";
    }
    return kSuccess;
}

constexpr const char* kStoreHelp =
    "the well store: an SQLite file, or a postgresql:// connection string";

}  // namespace

void addWellsCommand(CLI::App& app, Action& action) {
    CLI::App* wellsCommand =
        app.add_subcommand("wells", "the well store: well heads, formation tops and values");
    wellsCommand->require_subcommand(1);

    {
        auto c = std::make_shared<ImportCommand>();
        CLI::App* command = wellsCommand->add_subcommand(
            "import",
            "import a file into the store (one transaction; a well imported again is "
            "updated, not duplicated)");
        command
            ->add_option("source", c->source,
                         "a formation-top table (x,y,name,altitude,top,base,formation), a "
                         "striplog of one well (top,formation), a well-head table "
                         "(name,x,y[,elevation,total_depth,crs]) or a samples CSV "
                         "(x,y,z,value or formation[,well])")
            ->required();
        command->add_option("store", c->store, std::string(kStoreHelp) + " (created when missing)")
            ->required();
        command->add_flag("--skip-bad-rows", c->skipBadRows,
                          "skip rows that do not parse (counted and reported) instead of stopping");
        command->add_option("--well", c->well, "a striplog's well (default: the file's stem)");
        command->add_option("--x", c->x, "a striplog's well: collar x");
        command->add_option("--y", c->y, "a striplog's well: collar y");
        command->add_option("--elevation", c->elevation, "a striplog's well: collar elevation");
        command->add_option("--total-depth", c->totalDepth,
                            "a striplog's well: total depth (the base of its last formation)");
        command->add_option("--crs", c->crs,
                            "the coordinate reference of the file's wells, as text (EPSG:26911)");
        command->add_flag("--json", c->json, "print one JSON object");
        command->callback([c, &action] {
            action = [c](std::ostream& out, std::ostream&) { return runImport(*c, out); };
        });
    }
    {
        auto c = std::make_shared<ListCommand>();
        CLI::App* command = wellsCommand->add_subcommand("list", "list the store's wells");
        command->add_option("store", c->store, kStoreHelp)->required();
        command->add_flag("--json", c->json,
                          "print one JSON object with a wells array and the formations");
        command->callback([c, &action] {
            action = [c](std::ostream& out, std::ostream&) { return runList(*c, out); };
        });
    }
    {
        auto c = std::make_shared<ShowCommand>();
        CLI::App* command =
            wellsCommand->add_subcommand("show", "a well's head, formation tops and values");
        command->add_option("store", c->store, kStoreHelp)->required();
        command->add_option("well", c->well, "the well's name")->required();
        command->add_flag("--json", c->json, "print one JSON object");
        command->callback([c, &action] {
            action = [c](std::ostream& out, std::ostream&) { return runShow(*c, out); };
        });
    }
    {
        auto c = std::make_shared<ExportCommand>();
        CLI::App* command = wellsCommand->add_subcommand(
            "export", "write the store's tops (a formation-top table), values or heads as CSV");
        command->add_option("store", c->store, kStoreHelp)->required();
        command->add_option("-o,--output", c->output, "the CSV file to write")->required();
        command->add_option("--table", c->table, "tops, values or heads")
            ->check(CLI::IsMember({"tops", "values", "heads"}))
            ->capture_default_str();
        command->add_option("--property", c->property, "--table values: which property");
        command->add_option("--wells", c->wells, "only these wells (comma-separated)")
            ->delimiter(',');
        command->callback([c, &action] {
            action = [c](std::ostream& out, std::ostream&) { return runExport(*c, out); };
        });
    }
    {
        auto c = std::make_shared<RemoveCommand>();
        CLI::App* command =
            wellsCommand->add_subcommand("remove", "remove wells with their tops and values");
        command->add_option("store", c->store, kStoreHelp)->required();
        command->add_option("wells", c->wells, "the wells' names")->required();
        command->callback([c, &action] {
            action = [c](std::ostream& out, std::ostream&) { return runRemove(*c, out); };
        });
    }
}

}  // namespace seisview::tools
