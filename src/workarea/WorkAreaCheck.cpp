#include "seisview/workarea/WorkAreaCheck.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "seisview/segy/EscapedText.h"
#include "seisview/workarea/AmplitudeHistogram.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

namespace fs = std::filesystem;

// The samples start after a header seisview wrote: a few KB, padded. An offset far past that is
// a manifest that lies, not a header to read.
constexpr std::uint64_t kLargestHeader = 1 << 20;

class Checker {
  public:
    explicit Checker(const std::string& folder) : folder_(folder) { health_.folder = folder; }

    // What a problem says may quote the manifest's strings: escaped once, here.
    void problem(const fs::path& file, const std::string& what) {
        health_.problems.push_back({file.string(), segy::escapedText(what)});
    }
    void note(const fs::path& file, const std::string& what) {
        health_.notes.push_back({file.string(), segy::escapedText(what)});
    }

    // A path the manifest names: relative, without "..", and not leading out through a link.
    bool inside(const std::string& relative, const std::string& role) {
        const fs::path p(relative);
        const bool climbs =
            std::any_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".."; });
        if (relative.empty() || p.is_absolute() || climbs) {
            problem(folder_ / kManifestName, "the manifest's " + role + " path \"" + relative +
                                                 "\" leads outside the work area");
            return false;
        }
        std::error_code error;
        const fs::path base = fs::weakly_canonical(folder_, error);
        const fs::path target = fs::weakly_canonical(folder_ / p, error);
        if (!error) {
            const auto [end, unused] =
                std::mismatch(base.begin(), base.end(), target.begin(), target.end());
            if (end != base.end()) {
                problem(folder_ / p,
                        "is a link that leads outside the work area, to " + target.string());
                return false;
            }
        }
        return true;
    }

    // A regular file we can open; false (with the problem said) otherwise.
    bool regularFile(const fs::path& file, const std::string& role) {
        std::error_code error;
        const fs::file_status status = fs::status(file, error);
        if (!fs::exists(status)) {
            problem(file, "is missing (" + role + ")");
            return false;
        }
        if (fs::is_directory(status)) {
            problem(file, "is a folder where " + role + " should be");
            return false;
        }
        if (!fs::is_regular_file(status)) {
            problem(file, "is not a regular file, not " + role);
            return false;
        }
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            problem(file, std::string("cannot be read (") + std::strerror(errno) + ")");
            return false;
        }
        return true;
    }

    void checkVti(const std::string& relative, std::uint64_t offset, const std::string& array,
                  const std::array<std::int64_t, 3>& dims, std::uint64_t samples) {
        const std::string role = "the " + array + " array's .vti file";
        if (!inside(relative, array + " array's")) {
            return;
        }
        const fs::path file = folder_ / relative;
        if (!regularFile(file, role)) {
            return;
        }
        const std::string shape = std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                                  " x " + std::to_string(dims[2]);
        const std::uint64_t bytes = samples * sizeof(float);
        if (offset < 9 || offset % alignof(float) != 0 || offset > kLargestHeader) {
            problem(folder_ / kManifestName, "the manifest puts the " + array +
                                                 " samples at byte " + std::to_string(offset) +
                                                 " of " + relative +
                                                 ", where no .vti header seisview writes ends");
            return;
        }
        const std::string trailer = vtiLayout(dims, VolumePlacement{}, array).trailer;
        std::error_code error;
        const std::uint64_t size = fs::file_size(file, error);
        const std::uint64_t expected = offset + bytes + trailer.size();
        if (!error && size != expected) {
            problem(file, "is " + std::to_string(size) + " bytes, not the " +
                              std::to_string(expected) + " that the manifest's " + shape +
                              " float32 samples at byte " + std::to_string(offset) + " take" +
                              (size < expected ? " (cut short)" : ""));
            return;
        }
        std::ifstream in(file, std::ios::binary);
        std::string header(offset, '\0');
        if (!in.read(header.data(), static_cast<std::streamsize>(offset))) {
            problem(file, "its header cannot be read");
            return;
        }
        checkHeader(file, header, array, dims, bytes);
        std::string end(trailer.size(), '\0');
        in.seekg(static_cast<std::streamoff>(offset + bytes));
        if (!in.read(end.data(), static_cast<std::streamsize>(end.size())) || end != trailer) {
            problem(file, "does not close its XML after the samples (it ends \"" +
                              segy::escapedText(end, 40) + "\"): VTK's readers refuse it");
        }
    }

    void checkHeader(const fs::path& file, const std::string& header, const std::string& array,
                     const std::array<std::int64_t, 3>& dims, std::uint64_t bytes) {
        const std::size_t vtk = header.find("<VTKFile ");
        if (header.rfind("<?xml", 0) != 0 || vtk == std::string::npos ||
            attribute(header, vtk, "type") != "ImageData") {
            problem(file, "its header is not a VTK ImageData header (it begins \"" +
                              segy::escapedText(header, 48) + "\")");
            return;
        }
        if (attribute(header, vtk, "byte_order") != "LittleEndian" ||
            attribute(header, vtk, "header_type") != "UInt64") {
            problem(file,
                    "its header is not little-endian with a UInt64 byte count (byte_order \"" +
                        segy::escapedText(attribute(header, vtk, "byte_order"), 40) +
                        "\", header_type \"" +
                        segy::escapedText(attribute(header, vtk, "header_type"), 40) + "\")");
        }
        const std::string extent = "0 " + std::to_string(dims[0] - 1) + " 0 " +
                                   std::to_string(dims[1] - 1) + " 0 " +
                                   std::to_string(dims[2] - 1);
        const std::size_t image = header.find("<ImageData ");
        const std::string whole =
            image == std::string::npos ? "" : attribute(header, image, "WholeExtent");
        if (whole != extent) {
            problem(file, "its header's extent \"" + segy::escapedText(whole, 60) +
                              "\" is not the manifest's \"" + extent + "\"");
        }
        const std::size_t named = header.find("Name=\"" + array + "\"");
        const std::size_t data =
            named == std::string::npos ? named : header.rfind("<DataArray ", named);
        if (data == std::string::npos) {
            problem(file, "its header has no array named \"" + array + "\"");
        } else if (attribute(header, data, "type") != "Float32" ||
                   attribute(header, data, "format") != "appended" ||
                   attribute(header, data, "offset") != "0" ||
                   attribute(header, data, "NumberOfComponents", "1") != "1") {
            problem(file, "its header's \"" + array + "\" array is " +
                              segy::escapedText(attribute(header, data, "type"), 40) + " " +
                              segy::escapedText(attribute(header, data, "format"), 40) +
                              " at offset " +
                              segy::escapedText(attribute(header, data, "offset"), 40) +
                              ", not the one-component Float32 appended at 0 the manifest says");
        }
        const std::size_t appended = header.find("<AppendedData ");
        if (appended == std::string::npos || attribute(header, appended, "encoding") != "raw" ||
            header[header.size() - 9] != '_') {
            problem(file, "its header does not end in raw appended data just before the samples");
            return;
        }
        std::uint64_t count = 0;
        for (int i = 7; i >= 0; --i) {
            count = count << 8 | static_cast<unsigned char>(header[header.size() - 8 + i]);
        }
        if (count != bytes) {
            problem(file, "its appended data says " + std::to_string(count) +
                              " bytes, not the manifest's " + std::to_string(bytes));
        }
    }

    // The value of `name="..."` in the tag that starts at `tag`, or `absent`.
    static std::string attribute(const std::string& text, std::size_t tag, const std::string& name,
                                 const std::string& absent = "") {
        const std::size_t close = text.find('>', tag);
        const std::string key = " " + name + "=\"";
        const std::size_t at = text.find(key, tag);
        if (at == std::string::npos || (close != std::string::npos && at > close)) {
            return absent;
        }
        const std::size_t begin = at + key.size();
        const std::size_t end = text.find('"', begin);
        return end == std::string::npos ? absent : text.substr(begin, end - begin);
    }

    void checkMask(const Manifest& m) {
        if (!inside(m.traceMaskPath, "trace mask")) {
            return;
        }
        const fs::path file = folder_ / m.traceMaskPath;
        if (!regularFile(file, "the trace mask")) {
            return;
        }
        const std::uint64_t traces = static_cast<std::uint64_t>(m.inlines.count) *
                                     static_cast<std::uint64_t>(m.crosslines.count);
        std::error_code error;
        const std::uint64_t size = fs::file_size(file, error);
        if (size != traces) {
            problem(file, "is " + std::to_string(size) + " bytes, not one for each of the " +
                              std::to_string(m.inlines.count) + " x " +
                              std::to_string(m.crosslines.count) + " traces");
            return;
        }
        std::ifstream in(file, std::ios::binary);
        std::uint64_t missing = 0;
        std::uint64_t other = 0;
        char buffer[1 << 16];
        while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
            for (std::streamsize i = 0; i < in.gcount(); ++i) {
                missing += buffer[i] == 0;
                other += buffer[i] != 0 && buffer[i] != 1;
            }
        }
        if (other > 0) {
            problem(file, "holds " + std::to_string(other) + " values other than 0 and 1");
        } else if (missing != m.missingTraces) {
            problem(file, "marks " + std::to_string(missing) +
                              " traces missing; the manifest says " +
                              std::to_string(m.missingTraces));
        }
    }

    void checkDerived(const Manifest& m) {
        if (!m.statistics.histogramPath.empty() &&
            inside(m.statistics.histogramPath, "amplitude histogram")) {
            try {
                readAmplitudeHistogram(folder_.string(), m.statistics);
            } catch (const std::exception& e) {
                note(folder_ / m.statistics.histogramPath,
                     std::string(e.what()) + "; it is worked out again from the volume");
            }
        }
        std::error_code error;
        const fs::path cache = folder_ / "cache";
        if (fs::exists(fs::symlink_status(cache, error)) && !fs::is_directory(cache, error)) {
            note(cache, "is not a folder: the derived copies are made anew on each opening");
        }
    }

    WorkAreaHealth run() {
        std::error_code error;
        if (!fs::is_directory(folder_, error)) {
            problem(folder_, fs::exists(folder_, error) ? "is not a folder" : "does not exist");
            return std::move(health_);
        }
        try {
            health_.manifest = readManifest(folder_.string());
        } catch (const WorkAreaError& e) {
            // The error names the manifest or the folder; the problem names it once.
            const std::string what = e.what();
            const std::string named = segy::escapedText(e.path()) + ": ";
            problem(e.path(), what.rfind(named, 0) == 0 ? what.substr(named.size()) : what);
            return std::move(health_);
        }
        const Manifest& m = *health_.manifest;
        const bool kriged = m.kind == WorkAreaKind::Kriged;
        const std::array<std::string, 3> axes =
            kriged ? std::array<std::string, 3>{"x", "y", "z"}
                   : std::array<std::string, 3>{"sample", "crossline", "inline"};
        if (m.volume.dtype != "float32" || m.volume.byteOrder != "little" ||
            m.volume.axes != axes) {
            problem(folder_ / kManifestName, "the volume's layout (" + m.volume.dtype + ", " +
                                                 m.volume.byteOrder + ", axes " + m.volume.axes[0] +
                                                 ", " + m.volume.axes[1] + ", " + m.volume.axes[2] +
                                                 ") is not one this seisview reads");
            return std::move(health_);
        }
        const auto dims = m.dims();
        checkVti(m.volume.path, m.volume.offset, m.volume.array, dims, m.sampleCount());
        for (const ExtraArray& array : m.arrays) {
            checkVti(array.path, array.offset, array.name, dims, m.sampleCount());
        }
        if (!kriged) {
            checkMask(m);
        }
        checkDerived(m);
        return std::move(health_);
    }

  private:
    fs::path folder_;
    WorkAreaHealth health_;
};

}  // namespace

std::string WorkAreaHealth::shownName(const WorkAreaProblem& problem) const {
    const fs::path relative = fs::path(problem.file).lexically_relative(folder);
    return segy::escapedText(relative.empty() || relative == "." || *relative.begin() == ".."
                                 ? problem.file
                                 : relative.string());
}

std::string WorkAreaHealth::summary() const {
    std::string text = "damaged:";
    const char* separator = " ";
    for (const WorkAreaProblem& p : problems) {
        text += separator + shownName(p) + ": " + p.what;
        separator = "; ";
    }
    return text;
}

WorkAreaHealth checkWorkArea(const std::string& folder) {
    return Checker(folder).run();
}

void requireHealthy(const std::string& folder, const WorkAreaHealth& health) {
    if (health.healthy()) {
        return;
    }
    if (!health.manifest) {  // not a work area, or one of a newer seisview: not damaged as such
        const WorkAreaProblem& p = health.problems.front();
        throw WorkAreaError(p.file, p.what);
    }
    throw WorkAreaError(folder, health.summary());
}

}  // namespace seisview::workarea
