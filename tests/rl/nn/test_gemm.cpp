// The network's float products (libxsmm's JIT kernels) against a double reference: every combination
// of transposes, strided blocks (one attention head's columns), accumulation, empty and odd shapes.
// And the pin of the kernels' instruction set.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>

#include "rl/nn/gemm.hpp"
#include "sim/common/rng.hpp"

using namespace fastsim;
using namespace fastsim::nn;

namespace {

// A float product's error is at most K * FLT_EPSILON * sum_k |a_ik b_kj| (the standard bound for a
// sum of K rounded products); twice that leaves room for the order of the kernel's sums.
constexpr double kErrorPerTermInUlps = 2.0;

Mat<float> random_mat(int r, int c, Rng& rng) {
  Mat<float> m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = static_cast<float>(2.0 * rng.uniform() - 1.0);
  return m;
}

// C_ij (+)= sum_k op(A)_ik op(B)_kj as one in-order chain of fused multiply-adds.
float fma_chain(const Mat<float>& A, Op oa, const Mat<float>& B, Op ob, int i, int j, float start) {
  const int k_size = oa == Op::N ? static_cast<int>(A.cols()) : static_cast<int>(A.rows());
  float acc = start;
  for (int k = 0; k < k_size; ++k)
    acc = std::fma(oa == Op::N ? A(i, k) : A(k, i), ob == Op::N ? B(k, j) : B(j, k), acc);
  return acc;
}

// op(X) in double.
Mat<double> op(const Mat<float>& x, Op o) {
  const Mat<double> d = x.cast<double>();
  return o == Op::N ? d : Mat<double>(d.transpose());
}

// C (one block of C_full's columns starting at col0) = op(A) op(B) (+ C), checked entry by entry.
void check_product(int m, int n, int k, Op oa, Op ob, bool accumulate, int extra_cols, Rng& rng) {
  const Mat<float> A = oa == Op::N ? random_mat(m, k, rng) : random_mat(k, m, rng);
  const Mat<float> B = ob == Op::N ? random_mat(k, n, rng) : random_mat(n, k, rng);
  Mat<float> C_full = random_mat(m, n + extra_cols, rng);
  const int col0 = extra_cols / 2;
  const Mat<float> before = C_full;
  matmul(C_full.middleCols(col0, n), A, oa, B, ob, accumulate);
  const Mat<double> exact = op(A, oa) * op(B, ob);
  const Mat<double> bound = op(A, oa).cwiseAbs() * op(B, ob).cwiseAbs();
  INFO(m << " x " << k << " x " << n << (oa == Op::T ? " A^T" : "") << (ob == Op::T ? " B^T" : "")
          << (accumulate ? " +=" : " =") << ", block of " << n + extra_cols << " columns");
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n + extra_cols; ++j) {
      if (j < col0 || j >= col0 + n) {
        REQUIRE(C_full(i, j) == before(i, j));  // outside the block: untouched
        continue;
      }
      const double want = exact(i, j - col0) + (accumulate ? before(i, j) : 0.0);
      const double tol =
          kErrorPerTermInUlps * FLT_EPSILON * ((k + 1) * bound(i, j - col0) + std::abs(accumulate ? before(i, j) : 0.0));
      REQUIRE(std::abs(C_full(i, j) - want) <= tol + 1e-30);
    }
}

}  // namespace

TEST_CASE("the network's float products equal the exact ones within float rounding", "[nn][gemm]") {
  Rng rng(20261225, 1);
  const int shapes[][3] = {{1, 1, 1},   {120, 32, 32}, {120, 64, 64}, {7, 6, 64},  {120, 120, 8},
                           {33, 17, 5}, {64, 128, 120}, {1, 64, 64}, {120, 8, 64}, {3, 200, 2}};
  for (const auto& s : shapes)
    for (Op oa : {Op::N, Op::T})
      for (Op ob : {Op::N, Op::T})
        for (bool acc : {false, true})
          for (int extra : {0, 5}) check_product(s[0], s[1], s[2], oa, ob, acc, extra, rng);
}

TEST_CASE("a product with an empty inner dimension sets C to zero, or leaves it when accumulating", "[nn][gemm]") {
  Mat<float> A(3, 0), B(0, 4), C = Mat<float>::Constant(3, 4, 7.0f);
  matmul(C, A, Op::N, B, Op::N, /*accumulate=*/true);
  REQUIRE((C.array() == 7.0f).all());
  matmul(C, A, Op::N, B, Op::N);
  REQUIRE((C.array() == 0.0f).all());
  Mat<float> empty(0, 4);
  matmul(empty, Mat<float>(0, 2), Op::N, Mat<float>(2, 4), Op::N);  // no rows: nothing to do, no crash
}

TEST_CASE("mismatched shapes are a clear error, not a wrong product", "[nn][gemm]") {
  Mat<float> A(3, 4), B(5, 2), C(3, 2);
  REQUIRE_THROWS_WITH(matmul(C, A, Op::N, B, Op::N), Catch::Contains("op(A) is 3 x 4, op(B) 5 x 2"));
}

TEST_CASE("the kernels are generated for the build's level whatever libxsmm detects", "[nn][gemm]") {
  if (*gemm_kernel_target() == '\0') {
    SUCCEED("this build's level has no libxsmm kernels (float products use Eigen)");
    return;
  }
  // "snb" (AVX without FMA) multiplies and adds separately, so its kernels round differently. On a CPU
  // that libxsmm detects as such, the pin must still give the build's kernels. For a shape used nowhere
  // else (no kernel of it is cached) with more than a few rows, the AVX2 and AVX-512 kernels compute
  // each entry as one in-order chain of fused multiply-adds (libxsmm 1.17; checked for skx, cpx, hsw),
  // and snb's kernel the in-order unfused sum.
  Rng rng(7, 1);
  const Mat<float> A = random_mat(119, 41, rng), B = random_mat(41, 29, rng);
  Mat<float> C(119, 29);
  set_gemm_kernel_arch_as_detected("snb");
  REQUIRE(gemm_kernel_arch() != gemm_kernel_target());
  matmul(C, A, Op::N, B, Op::N);
  REQUIRE(gemm_kernel_arch() == gemm_kernel_target());
  for (int i = 0; i < 119; ++i)
    for (int j = 0; j < 29; ++j) REQUIRE(C(i, j) == fma_chain(A, Op::N, B, Op::N, i, j, 0.0f));
}
