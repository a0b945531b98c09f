// A zero-filled, 64-byte aligned array that only grows: workspaces keep their memory between
// calls, so steady-state calls allocate nothing.
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>
#include <new>

namespace pushgn::detail {

template <class T>
class AlignedBuffer {
 public:
  static constexpr std::size_t kAlignment = 64;

  // Ensures room for n elements; growing discards the contents and zero-fills.
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    data_.reset(static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kAlignment})));
    std::memset(static_cast<void*>(data_.get()), 0, n * sizeof(T));
    capacity_ = n;
  }
  // Zero-fills the first n elements (n <= capacity).
  void zero(std::size_t n) {
    if (n != 0) std::memset(static_cast<void*>(data_.get()), 0, n * sizeof(T));
  }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::size_t capacity() const { return capacity_; }

 private:
  struct Free {
    void operator()(T* p) const { ::operator delete (p, std::align_val_t{kAlignment}); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t capacity_ = 0;
};

}  // namespace pushgn::detail
