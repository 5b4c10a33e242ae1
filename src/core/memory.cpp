#include "core/memory.hpp"

#include <sys/mman.h>

#include <cstdint>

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

}  // namespace hstcad
