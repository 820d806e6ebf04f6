#include "rl/nn/gemm.hpp"

#include <libxsmm.h>
#include <libxsmm_cpuid.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sim/common/error.hpp"

namespace fastsim::nn {
namespace {

// The build's level decides the kernels (CMakeLists.txt's FASTSIM_ISA); below AVX2 float uses Eigen.
#if defined(__AVX512F__)
constexpr const char* kTarget = "skx";
constexpr int kTargetId = LIBXSMM_X86_AVX512_CORE;
#elif defined(__AVX2__)
constexpr const char* kTarget = "hsw";
constexpr int kTargetId = LIBXSMM_X86_AVX2;
#else
constexpr const char* kTarget = "";
constexpr int kTargetId = 0;
#endif

// op(A)'s and op(B)'s shared inner size, after checking that C = op(A) op(B) fits.
template <class T>
int checked_inner(MatView<T> C, MatView<const T> A, Op op_a, MatView<const T> B, Op op_b) {
  const int m = op_a == Op::N ? A.rows : A.cols, k_a = op_a == Op::N ? A.cols : A.rows;
  const int k_b = op_b == Op::N ? B.rows : B.cols, n = op_b == Op::N ? B.cols : B.rows;
  if (k_a != k_b || C.rows != m || C.cols != n)
    throw InvariantError("gemm: op(A) is " + std::to_string(m) + " x " + std::to_string(k_a) + ", op(B) " +
                         std::to_string(k_b) + " x " + std::to_string(n) + ", C " + std::to_string(C.rows) + " x " +
                         std::to_string(C.cols));
  return k_a;
}

template <class T>
using StridedMap = Eigen::Map<Mat<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <class T>
using CStridedMap = Eigen::Map<const Mat<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

template <class T>
void eigen_gemm(MatView<T> C, MatView<const T> A, Op op_a, MatView<const T> B, Op op_b, bool accumulate) {
  StridedMap<T> c(C.data, C.rows, C.cols, Eigen::OuterStride<>(C.ld));
  const CStridedMap<T> a(A.data, A.rows, A.cols, Eigen::OuterStride<>(A.ld));
  const CStridedMap<T> b(B.data, B.rows, B.cols, Eigen::OuterStride<>(B.ld));
  if (!accumulate) c.setZero();
  if (op_a == Op::N && op_b == Op::N) c.noalias() += a * b;
  if (op_a == Op::T && op_b == Op::N) c.noalias() += a.transpose() * b;
  if (op_a == Op::N && op_b == Op::T) c.noalias() += a * b.transpose();
  if (op_a == Op::T && op_b == Op::T) c.noalias() += a.transpose() * b.transpose();
}

// Read column-major, row-major C = op(A) B is C^T = B^T op(A)^T. libxsmm (column-major) then
// multiplies our B (its A, not transposed) by our A (its B, transposed exactly when op_a is T); its m,
// n, k are C's columns, C's rows and the inner size. False if libxsmm has no kernel.
bool xsmm_gemm_b_plain(MatView<float> C, MatView<const float> A, Op op_a, MatView<const float> B, bool accumulate) {
  const libxsmm_blasint m = C.cols, n = C.rows, k = op_a == Op::N ? A.cols : A.rows;
  const libxsmm_blasint lda = B.ld, ldb = A.ld, ldc = C.ld;
  const float alpha = 1.0f, beta = accumulate ? 1.0f : 0.0f;
  const int flags = (accumulate ? 0 : LIBXSMM_GEMM_FLAG_BETA_0) | (op_a == Op::T ? LIBXSMM_GEMM_FLAG_TRANS_B : 0);
  const int prefetch = LIBXSMM_GEMM_PREFETCH_NONE;
  const libxsmm_smmfunction kernel = libxsmm_smmdispatch(m, n, k, &lda, &ldb, &ldc, &alpha, &beta, &flags, &prefetch);
  if (!kernel) return false;
  kernel(B.data, A.data, C.data);
  return true;
}

}  // namespace

void pin_gemm_kernels() {
  if (*kTarget == '\0') return;
  // Set only when it differs (the first call, or after something else set it): once pinned,
  // concurrent calls only read.
  if (libxsmm_get_target_archid() != kTargetId) libxsmm_set_target_archid(kTargetId);
}

const char* gemm_kernel_target() { return kTarget; }

std::string gemm_kernel_arch() { return libxsmm_get_target_arch(); }

void set_gemm_kernel_arch_as_detected(const std::string& arch) { libxsmm_set_target_arch(arch.c_str()); }

void gemm(MatView<double> C, MatView<const double> A, Op op_a, MatView<const double> B, Op op_b, bool accumulate) {
  checked_inner(C, A, op_a, B, op_b);
  eigen_gemm(C, A, op_a, B, op_b, accumulate);
}

void gemm(MatView<float> C, MatView<const float> A, Op op_a, MatView<const float> B, Op op_b, bool accumulate) {
  const int k = checked_inner(C, A, op_a, B, op_b);
  if (C.rows == 0 || C.cols == 0) return;
  if (k == 0) {
    if (!accumulate)
      for (int r = 0; r < C.rows; ++r) std::fill_n(C.data + r * static_cast<size_t>(C.ld), C.cols, 0.0f);
    return;
  }
  if (*kTarget == '\0') return eigen_gemm(C, A, op_a, B, op_b, accumulate);
  pin_gemm_kernels();
  MatView<const float> b = B;
  if (op_b == Op::T) {
    // libxsmm 1.17's JIT has no kernel for a transposed B of ours (its TRANS_A): B^T is copied into a
    // per-thread buffer first. Only one head's keys or values come here (the backward gets the weights
    // already transposed), small next to their product.
    thread_local std::vector<float> bt;
    bt.resize(static_cast<size_t>(B.rows) * B.cols);
    for (int r = 0; r < B.rows; ++r)
      for (int c = 0; c < B.cols; ++c) bt[static_cast<size_t>(c) * B.rows + r] = B.data[static_cast<size_t>(r) * B.ld + c];
    b = {bt.data(), B.cols, B.rows, B.rows};
  }
  if (!xsmm_gemm_b_plain(C, A, op_a, b, accumulate))
    throw InvariantError("gemm: libxsmm has no kernel for " + std::to_string(C.rows) + " x " + std::to_string(k) +
                         " x " + std::to_string(C.cols));
}

}  // namespace fastsim::nn
