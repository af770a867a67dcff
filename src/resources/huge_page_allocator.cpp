// Large, huge-page-backed blocks (see huge_page_allocator.hpp).
#include "softgpu/detail/huge_page_allocator.hpp"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace softgpu::detail {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}

void* allocateLargeBlock(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* block = std::aligned_alloc(kHugePage, rounded);
  if (block == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(block, rounded, MADV_HUGEPAGE);  // a hint: without huge pages the block still works
#endif
  return block;
}

void freeLargeBlock(void* block, std::size_t bytes) noexcept {
  if (bytes < kHugePage) ::operator delete(block);
  else std::free(block);
}

}  // namespace softgpu::detail
