#include "core/memory.hpp"

#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cstdint>
#include <mutex>

#include "core/error.hpp"

namespace hstcad {

void reserve_large(std::string& s, std::size_t bytes) {
  s.reserve(bytes);
  constexpr std::size_t huge = std::size_t{2} << 20;  // x86-64's transparent huge page [B]
  if (s.capacity() < 2 * huge) return;
  // The buffer is fresh from mmap (glibc serves blocks this large that way) and not yet touched
  // beyond what s holds: the advice applies to the pages first touched from now on. The whole
  // huge pages inside it: from the first 2 MiB boundary, as many as fit.
  char* const begin = s.data();
  const std::size_t misalign = reinterpret_cast<std::uintptr_t>(begin) % huge;
  const std::size_t skip = misalign == 0 ? 0 : huge - misalign;
  const std::size_t length = (s.capacity() - skip) / huge * huge;
  if (length > 0) ::madvise(begin + skip, length, MADV_HUGEPAGE);
}

namespace {
std::mutex kept_mutex;
void* kept = nullptr;
std::size_t kept_bytes = 0;
}  // namespace

void keep_for_rendering(std::size_t bytes) {
  rlimit lim{};
  if (::getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return;
  const std::lock_guard<std::mutex> lock(kept_mutex);
  if (kept) return;
  void* p = ::mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED)
    throw output_error(fmt::format(
        "out of memory: the address-space limit (ulimit -v {} kB) leaves less than the {} MiB hstcad keeps "
        "for rendering a dossier; raise the limit",
        lim.rlim_cur / 1024, bytes >> 20));
  kept = p;
  kept_bytes = bytes;
}

void release_for_rendering() {
  const std::lock_guard<std::mutex> lock(kept_mutex);
  if (!kept) return;
  ::munmap(kept, kept_bytes);
  kept = nullptr;
  kept_bytes = 0;
}

std::size_t rendering_address_space(unsigned threads) {
  return (std::size_t{256} + std::size_t{64} * threads) << 20;
}

}  // namespace hstcad
