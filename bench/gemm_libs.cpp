// fastsim-gemm-libs: the network's matrix products (issue 41's shapes) in the network's own path
// (rl/nn/gemm.hpp: libxsmm 1.17's JIT kernels for float), in Eigen (row-major, blocking pinned; the
// network's path until libxsmm), against OpenBLAS 0.3.21 (float32; Debian builds it without its
// bfloat16 sbgemm) and oneDNN 2.6 (float32, and bfloat16 inputs with float32 accumulation), one thread
// each, in one run. A measurement program, never a test: it
// decides whether a library beats the hand-kept Eigen path on exactly the products the trainer runs.
#include <cblas.h>
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dnnl.hpp>
#include <string>
#include <vector>

#include "rl/nn/gemm.hpp"
#include "rl/nn/gemm_blocking.hpp"
#include "rl/nn/tensor.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using fastsim::nn::Mat;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Runs f until `budget_s` has passed (at least 3 times, after one warm-up call); GFLOP/s of an M x K x N product.
template <class F>
double gflops(long m, long k, long n, double budget_s, F&& f) {
  f();
  int reps = 0;
  const auto t0 = Clock::now();
  while (reps < 3 || seconds_since(t0) < budget_s) {
    f();
    ++reps;
  }
  return 2.0 * m * k * n * reps / seconds_since(t0) / 1e9;
}

// A product C[M x N] = A[M x K] B[K x N] of the network, row-major, and where it occurs.
struct Shape {
  long m, k, n;
  const char* where;
};

// bfloat16 by round-to-nearest-even of a float's upper half (OpenBLAS's and oneDNN's storage format).
uint16_t to_bf16(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  u += 0x7FFF + ((u >> 16) & 1);
  return static_cast<uint16_t>(u >> 16);
}

double max_rel_diff(const float* a, const float* b, long n) {
  double worst = 0.0, scale = 0.0;
  for (long i = 0; i < n; ++i) scale = std::max(scale, static_cast<double>(std::fabs(b[i])));
  for (long i = 0; i < n; ++i) worst = std::max(worst, std::fabs(static_cast<double>(a[i]) - b[i]));
  return scale > 0 ? worst / scale : worst;
}

// oneDNN's matmul primitive for one shape and input type, float32 output; executed with the given buffers.
struct DnnlMatmul {
  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  dnnl::stream strm{eng};
  dnnl::matmul prim;
  dnnl::memory a, b, c;
  DnnlMatmul(const Shape& s, dnnl::memory::data_type in, void* pa, void* pb, float* pc) {
    using dt = dnnl::memory::data_type;
    using tag = dnnl::memory::format_tag;
    const dnnl::memory::desc ad({s.m, s.k}, in, tag::ab), bd({s.k, s.n}, in, tag::ab), cd({s.m, s.n}, dt::f32, tag::ab);
    const dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(ad, bd, cd), eng);
    prim = dnnl::matmul(pd);
    a = dnnl::memory(ad, eng, pa);
    b = dnnl::memory(bd, eng, pb);
    c = dnnl::memory(cd, eng, pc);
  }
  void run() {
    prim.execute(strm, {{DNNL_ARG_SRC, a}, {DNNL_ARG_WEIGHTS, b}, {DNNL_ARG_DST, c}});
    strm.wait();
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The network's matrix products (per sample and stacked over a 600-sample minibatch of ~120 tokens, d 64, ff "
      "128, 4 heads of 16; the default critic's d 32, ff 64, one head) in the network's own path (libxsmm), Eigen "
      "(the network's path before), OpenBLAS (float32) and oneDNN (float32, and "
      "bfloat16 x bfloat16 -> float32), one thread each, in one run: GFLOP/s, the ratio to Eigen and the "
      "largest difference from Eigen's product.",
      "fastsim-gemm-libs"};
  double budget_s = 0.3;
  app.add_option("--seconds", budget_s, "Time per product and library")->check(CLI::Range(0.01, 60.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  omp_set_num_threads(1);
  openblas_set_num_threads(1);
  Eigen::setNbThreads(1);
  fastsim::nn::pin_gemm_blocking();

  const long tokens = 120, samples = 600, stacked = tokens * samples;
  const std::vector<Shape> shapes = {
      {tokens, 64, 64, "a layer's projection, one sample"},
      {tokens, 64, 128, "feed-forward in, one sample"},
      {tokens, 128, 64, "feed-forward out, one sample"},
      {tokens, 16, tokens, "a head's scores, one sample"},
      {tokens, 32, 32, "critic projection, one sample"},
      {tokens, 32, tokens, "critic scores, one sample"},
      {tokens, tokens, 32, "critic context P V, one sample"},
      {stacked, 64, 64, "projection, stacked minibatch"},
      {stacked, 64, 128, "feed-forward in, stacked"},
      {stacked, 128, 64, "feed-forward out, stacked"},
      {64, stacked, 64, "weight gradient X^T dY, stacked"},
  };
  std::printf("%-34s %16s %8s %8s %8s %8s %8s   (GFLOP/s, one thread; x = ratio to Eigen f32)\n", "product",
              "M x K x N", "Eigen", "libxsmm", "OpenBLAS", "oneDNN", "DNN bf16");
  for (const Shape& s : shapes) {
    const Mat<float> a = Mat<float>::Random(s.m, s.k), b = Mat<float>::Random(s.k, s.n);
    Mat<float> ce(s.m, s.n), cx(s.m, s.n), co(s.m, s.n), cd(s.m, s.n), cdb(s.m, s.n);
    std::vector<uint16_t> a16(s.m * s.k), b16(s.k * s.n);
    for (long i = 0; i < s.m * s.k; ++i) a16[i] = to_bf16(a.data()[i]);
    for (long i = 0; i < s.k * s.n; ++i) b16[i] = to_bf16(b.data()[i]);
    const double eigen = gflops(s.m, s.k, s.n, budget_s, [&] { ce.noalias() = a * b; });
    const double xsmm = gflops(s.m, s.k, s.n, budget_s, [&] {
      fastsim::nn::matmul(cx, a, fastsim::nn::Op::N, b, fastsim::nn::Op::N);
    });
    const double oblas = gflops(s.m, s.k, s.n, budget_s, [&] {
      cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, s.m, s.n, s.k, 1.0f, a.data(), s.k, b.data(), s.n, 0.0f,
                  co.data(), s.n);
    });
    const double dnnl_f32 = gflops(s.m, s.k, s.n, budget_s, [&] {
      dnnl_sgemm('N', 'N', s.m, s.n, s.k, 1.0f, a.data(), s.k, b.data(), s.n, 0.0f, cd.data(), s.n);
    });
    DnnlMatmul mm(s, dnnl::memory::data_type::bf16, a16.data(), b16.data(), cdb.data());
    const double dnnl_bf16 = gflops(s.m, s.k, s.n, budget_s, [&] { mm.run(); });
    char dims[64];
    std::snprintf(dims, sizeof dims, "%ld x %ld x %ld", s.m, s.k, s.n);
    std::printf("%-34s %16s %8.1f %8.1f %8.1f %8.1f %8.1f\n", s.where, dims, eigen, xsmm, oblas, dnnl_f32,
                dnnl_bf16);
    std::printf("%-34s %16s %8s %7.2fx %7.2fx %7.2fx %7.2fx   max |diff| / max |C|: %.1e %.1e %.1e %.1e\n", "", "",
                "", xsmm / eigen, oblas / eigen, dnnl_f32 / eigen, dnnl_bf16 / eigen,
                max_rel_diff(cx.data(), ce.data(), s.m * s.n), max_rel_diff(co.data(), ce.data(), s.m * s.n),
                max_rel_diff(cd.data(), ce.data(), s.m * s.n), max_rel_diff(cdb.data(), ce.data(), s.m * s.n));
  }
  return 0;
}
