// glint/core/inline_optional.h — an optional for large trivially destructible values that
// hot loops construct by the million: unlike std::optional (whose libstdc++ default
// constructor clears the storage of an ~13 KB glint BSDF), constructing an empty one writes
// one flag. The interface is std::optional's subset that the renderer uses.
#pragma once

#include <new>
#include <type_traits>
#include <utility>

namespace glint {

template <class T>
class InlineOptional {
  static_assert(std::is_trivially_destructible_v<T>, "InlineOptional never runs destructors");

 public:
  InlineOptional() noexcept {}
  InlineOptional(const InlineOptional& o) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    if (o.m_engaged) emplace(*o);
  }
  InlineOptional& operator=(const InlineOptional& o) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    if (this != &o) {
      m_engaged = false;
      if (o.m_engaged) emplace(*o);
    }
    return *this;
  }

  template <class... Args>
  T& emplace(Args&&... args) {
    m_engaged = false;
    T* t = ::new (static_cast<void*>(m_storage)) T(std::forward<Args>(args)...);
    m_engaged = true;
    return *t;
  }
  void reset() noexcept { m_engaged = false; }

  bool has_value() const noexcept { return m_engaged; }
  explicit operator bool() const noexcept { return m_engaged; }
  T& operator*() noexcept { return *std::launder(reinterpret_cast<T*>(m_storage)); }
  const T& operator*() const noexcept { return *std::launder(reinterpret_cast<const T*>(m_storage)); }
  T* operator->() noexcept { return &**this; }
  const T* operator->() const noexcept { return &**this; }

 private:
  alignas(T) unsigned char m_storage[sizeof(T)];
  bool m_engaged = false;
};

}  // namespace glint
