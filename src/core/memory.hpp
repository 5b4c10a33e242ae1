// Large output buffers: a dossier's transients.csv is tens of MB, built in memory before it is
// written. On this kind of virtual machine each first touch of a 4 KiB page costs several µs, so
// such a buffer is offered to the kernel for transparent huge pages (2 MiB each) before it is
// filled. Advice only: where the kernel has them off, or the call fails, nothing changes.
// And the address space the renderer needs, kept free while the runs allocate their samples.
#pragma once

#include <cstddef>
#include <string>

namespace hstcad {

/// Reserves `bytes` in `s` and advises the kernel to back the buffer with huge pages
/// (madvise MADV_HUGEPAGE on the whole 2 MiB pages inside it). Below 4 MiB it only reserves.
void reserve_large(std::string& s, std::size_t bytes);

/// Address space kept free for rendering (issue 25). Pango and fontconfig start threads through
/// GLib, which aborts the process when one cannot be made; under an address-space limit
/// (RLIMIT_AS, `ulimit -v`) the runs' samples must therefore run out first, as a std::bad_alloc
/// the commands report (exit 3), and never the renderer. Where RLIMIT_AS is finite this maps
/// `bytes` of address space with no access and no memory behind it (PROT_NONE, MAP_NORESERVE);
/// without a limit it does nothing. Throws output_error, naming the limit and the size, when the
/// limit does not leave `bytes`.
void keep_for_rendering(std::size_t bytes);

/// Gives back what keep_for_rendering kept; called right before the first rendering. Safe to call
/// from any thread, any number of times.
void release_for_rendering();

/// The address space keep_for_rendering keeps for a command that renders on `threads` threads:
/// 256 MiB and 64 MiB a thread (each thread's malloc arena reserves up to 64 MiB; fontconfig's
/// caches and Cairo's page surfaces the rest). HST design 2's dossier on 2 threads reached
/// 380 MB of address space.
std::size_t rendering_address_space(unsigned threads);

}  // namespace hstcad
