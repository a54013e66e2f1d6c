#include "seisview/segy/MappedFile.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include "seisview/segy/Error.h"

namespace seisview::segy {
namespace {

// The registry of mappings. The SIGBUS handler reads it, so lookups use only lock-free atomics
// on a fixed array; what the handler never touches (paths, sizes) sits behind a mutex.
constexpr int kSlots = 1024;  // mappings beyond that still work, unguarded

struct Slot {
    std::atomic<bool> used{false};
    std::atomic<std::uintptr_t> begin{0};  // 0: no range (yet, or any more)
    std::atomic<std::uintptr_t> end{0};
    std::atomic<std::uint64_t> damagedAt{0};  // truncation count when first found damaged
};
static_assert(std::atomic<std::uintptr_t>::is_always_lock_free &&
                  std::atomic<std::uint64_t>::is_always_lock_free,
              "the SIGBUS handler needs lock-free atomics");

Slot slots[kSlots];
std::atomic<std::uint64_t> truncations{0};
std::uintptr_t pageSize = 4096;
struct sigaction previousBus {};

struct Released {
    std::uint64_t at;
    std::string path;
    std::string message;
};
std::mutex registryMutex;
std::string slotPath[kSlots];
std::uint64_t slotSize[kSlots];
std::vector<Released> released;  // the last few damaged mappings that were unmapped since

void onBus(int signal, siginfo_t* info, void* context) {
    const int savedErrno = errno;
    // A fault has si_code > 0; a SIGBUS sent by kill() or raise() carries no address.
    const auto address = info->si_code > 0 ? reinterpret_cast<std::uintptr_t>(info->si_addr) : 0;
    for (Slot& slot : slots) {
        const std::uintptr_t begin = slot.begin.load(std::memory_order_acquire);
        if (begin == 0 || address < begin || address >= slot.end.load(std::memory_order_acquire)) {
            continue;
        }
        // Zeros where the file's page was, so that the read that faulted goes on.
        void* page = reinterpret_cast<void*>(address & ~(pageSize - 1));
        if (::mmap(page, pageSize, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0) ==
            MAP_FAILED) {
            break;
        }
        const std::uint64_t count = truncations.fetch_add(1) + 1;
        std::uint64_t never = 0;
        slot.damagedAt.compare_exchange_strong(never, count);
        errno = savedErrno;
        return;
    }
    // Not a mapping of ours: what would have happened without this handler.
    if ((previousBus.sa_flags & SA_SIGINFO) != 0 && previousBus.sa_sigaction != nullptr) {
        previousBus.sa_sigaction(signal, info, context);
    } else if (previousBus.sa_handler != SIG_DFL && previousBus.sa_handler != SIG_IGN) {
        previousBus.sa_handler(signal);
    } else {
        struct sigaction fallback {};
        fallback.sa_handler = SIG_DFL;
        sigemptyset(&fallback.sa_mask);
        ::sigaction(SIGBUS, &fallback, nullptr);
        ::raise(SIGBUS);  // delivered, with the default action, when this handler returns
    }
    errno = savedErrno;
}

void installHandler() {
    static std::once_flag once;
    std::call_once(once, [] {
        pageSize = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
        struct sigaction action {};
        action.sa_sigaction = onBus;
        action.sa_flags = SA_SIGINFO | SA_RESTART;
        sigemptyset(&action.sa_mask);
        ::sigaction(SIGBUS, &action, &previousBus);
    });
}

int registerMapping(const std::string& path, std::uint64_t size, const void* data) {
    installHandler();
    for (int i = 0; i < kSlots; ++i) {
        bool unused = false;
        if (!slots[i].used.compare_exchange_strong(unused, true)) {
            continue;
        }
        {
            const std::lock_guard<std::mutex> lock(registryMutex);
            slotPath[i] = path;
            slotSize[i] = size;
        }
        const auto begin = reinterpret_cast<std::uintptr_t>(data);
        slots[i].damagedAt.store(0);
        slots[i].end.store((begin + size + pageSize - 1) & ~(pageSize - 1),
                           std::memory_order_release);
        slots[i].begin.store(begin, std::memory_order_release);  // last: the range is whole
        return i;
    }
    return -1;
}

std::string truncatedMessage(const std::string& path, std::uint64_t wasSize) {
    struct stat info {};
    const std::string now = ::stat(path.c_str(), &info) == 0
                                ? "now " + std::to_string(info.st_size) + " bytes"
                                : std::string("now gone");
    return "was truncated while seisview read it (" + now + ", was " + std::to_string(wasSize) +
           "): the data read from it is incomplete";
}

void unregisterMapping(int slot) noexcept {
    slots[slot].begin.store(0, std::memory_order_release);
    slots[slot].end.store(0, std::memory_order_release);
    const std::uint64_t at = slots[slot].damagedAt.load();
    try {
        const std::lock_guard<std::mutex> lock(registryMutex);
        if (at != 0) {
            if (released.size() >= 16) {
                released.erase(released.begin());
            }
            released.push_back(
                {at, slotPath[slot], truncatedMessage(slotPath[slot], slotSize[slot])});
        }
        slotPath[slot].clear();
    } catch (...) {  // out of memory: the report is lost, never the program
    }
    slots[slot].damagedAt.store(0);  // before the slot is free: never blamed on the next mapping
    slots[slot].used.store(false);
}

}  // namespace

std::uint64_t truncationCount() {
    return truncations.load();
}

void throwIfTruncatedSince(std::uint64_t count) {
    if (truncations.load() == count) {
        return;
    }
    const std::lock_guard<std::mutex> lock(registryMutex);
    for (int i = 0; i < kSlots; ++i) {
        const std::uint64_t at = slots[i].damagedAt.load();
        if (slots[i].used.load() && at > count && !slotPath[i].empty()) {
            throw SegyError(slotPath[i], truncatedMessage(slotPath[i], slotSize[i]));
        }
    }
    for (const Released& r : released) {
        if (r.at > count) {
            throw SegyError(r.path, r.message);
        }
    }
    throw std::runtime_error("a file seisview read was truncated meanwhile");
}

MappedFile::MappedFile(const std::string& path) : path_(path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw SegyError(path, std::string("cannot open for reading: ") + std::strerror(errno));
    }
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error = errno;
        ::close(fd);
        throw SegyError(path, std::string("cannot read file status: ") + std::strerror(error));
    }
    if (S_ISDIR(info.st_mode)) {
        ::close(fd);
        throw SegyError(path, "is a directory, not a SEG-Y file");
    }
    if (!S_ISREG(info.st_mode)) {
        ::close(fd);
        throw SegyError(path, "is not a regular file");
    }
    size_ = static_cast<std::uint64_t>(info.st_size);
    mtimeNs_ = static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    if (size_ == 0) {
        ::close(fd);
        throw SegyError(path, "is empty (0 bytes)");
    }
    void* mapped = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    const int error = errno;
    ::close(fd);
    if (mapped == MAP_FAILED) {
        throw SegyError(path, std::string("cannot map into memory: ") + std::strerror(error));
    }
    data_ = static_cast<const std::uint8_t*>(mapped);
    slot_ = registerMapping(path_, size_, data_);
}

MappedFile::~MappedFile() {
    release();
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : path_(std::move(other.path_)),
      data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      mtimeNs_(other.mtimeNs_),
      slot_(std::exchange(other.slot_, -1)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
    if (this != &other) {
        release();
        path_ = std::move(other.path_);
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
        mtimeNs_ = other.mtimeNs_;
        slot_ = std::exchange(other.slot_, -1);
    }
    return *this;
}

void MappedFile::adviseSequential() const {
    if (data_ != nullptr) {
        ::madvise(const_cast<std::uint8_t*>(data_), size_, MADV_SEQUENTIAL);
    }
}

bool MappedFile::damaged() const {
    return slot_ >= 0 && slots[slot_].damagedAt.load() != 0;
}

void MappedFile::throwIfDamaged() const {
    if (damaged()) {
        throw SegyError(path_, truncatedMessage(path_, size_));
    }
}

void MappedFile::release() noexcept {
    if (slot_ >= 0) {
        unregisterMapping(slot_);  // before the unmap: the handler never zeroes a freed range
        slot_ = -1;
    }
    if (data_ != nullptr) {
        ::munmap(const_cast<std::uint8_t*>(data_), size_);
        data_ = nullptr;
    }
}

}  // namespace seisview::segy
