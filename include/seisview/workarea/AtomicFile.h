#pragma once
// One file written so that no reader ever sees half of it: the caches, exported tables, images.

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace seisview::workarea {

/// Writes `file` through a temporary file beside it (a name of this process's own), renamed
/// into place: a crash or an error leaves the old file or none, never a part. `write` fills the
/// stream. With `makeFolder` the file's folder is made where missing (its parent must exist).
/// Throws std::runtime_error naming the file and `what` it was to hold; an exception from `write`
/// (a cancel) is passed on, with the temporary file removed.
void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write, bool makeFolder = false);

/// A file of a size known beforehand, written at any offsets in any order (a transposed copy
/// whose parts come from every part of the source), with writeFileAtomically's guarantees and
/// messages: a temporary file beside `file`, made of its whole size at once (a full disk fails
/// before the work, not after), synced and renamed into place by commit(); removed unless
/// committed (an error, a cancel). Not put in place when a mapped file was cut short meanwhile.
class SizedAtomicFile {
  public:
    SizedAtomicFile(std::string file, std::string what, std::uint64_t size,
                    bool makeFolder = false);
    ~SizedAtomicFile();
    SizedAtomicFile(const SizedAtomicFile&) = delete;
    SizedAtomicFile& operator=(const SizedAtomicFile&) = delete;

    void write(const void* data, std::uint64_t bytes, std::uint64_t offset);
    void commit();

  private:
    [[noreturn]] void fail(const std::string& reason);
    void discard();

    std::string file_;
    std::string what_;
    std::string temporary_;
    std::uint64_t truncations_;
    int fd_ = -1;
    bool ours_ = false;  // the temporary file is there to remove
};

}  // namespace seisview::workarea
