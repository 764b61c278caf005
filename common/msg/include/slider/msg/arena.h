#pragma once
// Scratch memory for building outgoing IDL samples: nested sequences of structs need arrays
// that live until dds_write returns. Flat buffers (points, pixels) alias the core object.
#include <cstddef>
#include <memory>
#include <vector>

namespace slider::msg {

class Arena {
 public:
  template <class T>
  T* alloc(std::size_t n) {
    if (n == 0) return nullptr;
    auto block = std::shared_ptr<T[]>(new T[n]());
    T* p = block.get();
    blocks_.push_back(std::move(block));
    return p;
  }
  void clear() { blocks_.clear(); }

 private:
  std::vector<std::shared_ptr<void>> blocks_;
};

}  // namespace slider::msg
