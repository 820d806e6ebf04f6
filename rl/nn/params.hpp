// All parameters in one contiguous buffer, addressed through named tensor views; gradients, Adam
// moments and checkpoints use the same layout.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace fastsim::nn {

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
