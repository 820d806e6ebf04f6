// All parameters in one contiguous buffer, addressed through named tensor views; gradients, Adam
// moments and checkpoints use the same layout.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace fastsim::nn {

// A parameter-sized buffer (parameters, their gradients) at Eigen's alignment. Eigen's vectorised
// reductions and small products over a Map peel scalars up to the first aligned packet, so with a
// plain std::vector (16-byte aligned by malloc) the summation order followed the buffer's address mod
// 64 in an AVX-512 build: the native build's training runs differed from each other in the 7th digit
// from the second iteration on. At a fixed alignment every tensor's offset, and so the order, is fixed.
template <class T>
using ParamVector = std::vector<T, Eigen::aligned_allocator<T>>;

struct TensorSpec {
  std::string name;
  int rows = 0, cols = 0;
  size_t offset = 0;
  size_t size() const { return static_cast<size_t>(rows) * cols; }
};

class ParamLayout {
 public:
  size_t add(const std::string& name, int rows, int cols) {
    tensors_.push_back({name, rows, cols, total_});
    total_ += static_cast<size_t>(rows) * cols;
    return tensors_.back().offset;
  }
  size_t total() const { return total_; }
  const std::vector<TensorSpec>& tensors() const { return tensors_; }

 private:
  std::vector<TensorSpec> tensors_;
  size_t total_ = 0;
};

}  // namespace fastsim::nn
