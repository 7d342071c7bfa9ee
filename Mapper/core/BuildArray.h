// The arrays a geometry build fills in parallel (the Mesh's and the face set's): std::vector
// with an allocator that leaves new elements of trivial types uninitialised and puts large
// blocks on transparent huge pages (Documentation/ARCHITECTURE.md, "Memory").
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include <sys/mman.h>

namespace sq
{

/// resize() default-initialises (no zeroing of trivial types): every element is written by the
/// parallel loop that fills the array, so its pages are first touched, and faulted in, by the
/// threads that write them rather than by one thread clearing them beforehand. Blocks of 2 MiB and
/// more are aligned to 2 MiB and advised to the kernel as huge-page candidates (madvise
/// MADV_HUGEPAGE; Debian's default THP mode honours it): a 50M-cell build touches gigabytes, and
/// 4 KiB pages cost one fault each.
template <class T>
struct BuildAllocator
{
  using value_type = T;

  BuildAllocator() = default;
  template <class U>
  BuildAllocator(const BuildAllocator<U>&) noexcept
  {
  }

  T* allocate(std::size_t n)
  {
    constexpr std::size_t HugePage = std::size_t(2) << 20;
    const std::size_t bytes = n * sizeof(T);
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
    {
      throw std::bad_alloc();
    }
    void* p = nullptr;
    if (bytes >= HugePage)
    {
      const std::size_t rounded = (bytes + HugePage - 1) / HugePage * HugePage;
      p = std::aligned_alloc(HugePage, rounded);
      if (p)
      {
        madvise(p, rounded, MADV_HUGEPAGE); // advice only: a refusal changes nothing
      }
    }
    else
    {
      p = std::malloc(bytes > 0 ? bytes : 1);
    }
    if (!p)
    {
      throw std::bad_alloc();
    }
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t) noexcept { std::free(p); }

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value)
  {
    ::new (static_cast<void*>(p)) U; // default-initialisation: trivial types stay unwritten
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const BuildAllocator<U>&) const noexcept
  {
    return true;
  }
  template <class U>
  bool operator!=(const BuildAllocator<U>&) const noexcept
  {
    return false;
  }
};

template <class T>
using BuildArray = std::vector<T, BuildAllocator<T>>;

} // namespace sq
