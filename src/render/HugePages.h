#pragma once
// Backing the quantised copies and the brick cache's slabs with 2 MiB pages where the kernel
// gives them on request (transparent huge pages in "madvise" mode): rays cross a page or more at
// every step along inlines, and most of those TLB misses go. Internal to the render layer.

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace seisview::render::detail {

/// Asks for huge pages for the whole 2 MiB pages inside [data, data + bytes): a hint only, best
/// given before the memory is first touched.
inline void adviseHugePages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
    if (end > begin) {
        ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
    }
#else
    (void)data;
    (void)bytes;
#endif
}

}  // namespace seisview::render::detail
