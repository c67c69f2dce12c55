// An allocator whose vectors grow without zeroing their new elements.
#pragma once
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace mlsurf::internal {

/// \brief std::allocator, except that resize(n) default-initialises (for a
/// trivial type: leaves as is) instead of value-initialising.
///
/// Why: a large array filled by a parallel loop should be first touched by
/// that loop. Zeroed by resize(), its pages are faulted in by one thread, and
/// on this VM a fresh page costs more than the writes (the 3M sites of the
/// 1M-point sample: 0.37 s, most of it in the kernel's clear_page).
template <class T, class Base = std::allocator<T>>
struct Default_init_allocator : Base {
  template <class U>
  struct rebind {
    using other = Default_init_allocator<U, typename std::allocator_traits<Base>::template rebind_alloc<U>>;
  };
  using Base::Base;

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    std::allocator_traits<Base>::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
  }
};

}  // namespace mlsurf::internal
