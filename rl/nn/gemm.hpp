// The network's matrix products, C = op(A) op(B) or C += op(A) op(B), on row-major blocks (a matrix,
// a map over the parameters, or a run of a matrix's columns such as one attention head's).
//
// float goes through libxsmm's JIT kernels for small products: the network's products are about
// 120 x 32 x 32 per sample, where they run 1.4-2x Eigen's blocked GEMM with no packing and no zeroing
// of C (bench/fastsim-gemm-libs, docs/speed.md). libxsmm generates its kernels for the instruction
// set it is told; pin_gemm_kernels() tells it the build's level (not the CPU's), so that the same
// shapes run the same instructions, and round the same way, on every machine of that level (on this
// CPU the AVX2 and AVX-512 kernels round alike; kernels without FMA do not).
// double (the tests' finite differences) goes through Eigen.
#pragma once
#include <Eigen/Core>
#include <string>
#include <type_traits>
#include <utility>

#include "rl/nn/tensor.hpp"

namespace fastsim::nn {

// A row-major block: rows x cols entries, row r starting at data + r * ld.
template <class T>
struct MatView {
  T* data;
  int rows, cols, ld;
};

// The view of an Eigen row-major matrix, map or block (contiguous rows).
template <class D>
MatView<std::remove_pointer_t<decltype(std::declval<D&>().data())>> view(D&& m) {
  static_assert(std::decay_t<D>::IsRowMajor, "the network's matrices are row-major");
  eigen_assert(m.innerStride() == 1);
  return {m.data(), static_cast<int>(m.rows()), static_cast<int>(m.cols()), static_cast<int>(m.outerStride())};
}

enum class Op { N, T };  // op(X) = X or X^T

// C (=, or += when accumulate) op(A) op(B). C must already have op(A)'s rows and op(B)'s columns; C
// may not overlap A or B.
void gemm(MatView<float> C, MatView<const float> A, Op op_a, MatView<const float> B, Op op_b, bool accumulate);
void gemm(MatView<double> C, MatView<const double> A, Op op_a, MatView<const double> B, Op op_b, bool accumulate);

// Tells libxsmm to generate kernels for the build's instruction-set level (x86-64-v4: AVX-512 "skx",
// x86-64-v3: AVX2 "hsw"), whatever the CPU it runs on reports. Every gemm() calls it first.
void pin_gemm_kernels();

// The libxsmm target the build pins ("" where the build uses Eigen for float too), and the one libxsmm
// generates kernels for now.
const char* gemm_kernel_target();
std::string gemm_kernel_arch();

// For tests: makes libxsmm generate kernels for arch ("snb", "hsw", "skx", ...), as it would on a CPU
// that reports it, until the next pin_gemm_kernels().
void set_gemm_kernel_arch_as_detected(const std::string& arch);

// Convenience forms on Eigen objects: y = x W, y += x^T dy, and so on.
template <class CD, class AD, class BD>
void matmul(CD&& C, const AD& A, Op op_a, const BD& B, Op op_b, bool accumulate = false) {
  using T = typename std::decay_t<CD>::Scalar;
  const MatView<T> c = view(C);
  const auto a = view(A), b = view(B);
  gemm(c, MatView<const T>{a.data, a.rows, a.cols, a.ld}, op_a, MatView<const T>{b.data, b.rows, b.cols, b.ld}, op_b,
       accumulate);
}

}  // namespace fastsim::nn
