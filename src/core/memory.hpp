// Large output buffers: a dossier's transients.csv is tens of MB, built in memory before it is
// written. On this kind of virtual machine each first touch of a 4 KiB page costs several µs, so
// such a buffer is offered to the kernel for transparent huge pages (2 MiB each) before it is
// filled. Advice only: where the kernel has them off, or the call fails, nothing changes.
#pragma once

#include <cstddef>
#include <string>

namespace hstcad {

/// Reserves `bytes` in `s` and advises the kernel to back the buffer with huge pages
/// (madvise MADV_HUGEPAGE on the whole 2 MiB pages inside it). Below 4 MiB it only reserves.
void reserve_large(std::string& s, std::size_t bytes);

}  // namespace hstcad
