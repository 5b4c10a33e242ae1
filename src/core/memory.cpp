#include "core/memory.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace hstcad {

void reserve_large(std::string& s, std::size_t bytes) {
  s.reserve(bytes);
  constexpr std::size_t huge = std::size_t{2} << 20;  // x86-64's transparent huge page [B]
  if (s.capacity() < 2 * huge) return;
  // The buffer is fresh from mmap (glibc serves blocks this large that way) and not yet touched
  // beyond what s holds: the advice applies to the pages first touched from now on.
  const auto begin = reinterpret_cast<std::uintptr_t>(s.data());
  const std::uintptr_t end = begin + s.capacity();
  const std::uintptr_t lo = (begin + huge - 1) / huge * huge, hi = end / huge * huge;
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace hstcad
