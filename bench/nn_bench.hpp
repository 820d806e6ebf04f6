// Actor-critic speed rows of fastsim-bench: forward and forward+backward time per sample and GFLOP/s,
// next to the machine's Eigen matrix-multiply rate measured in the same run.
#pragma once
#include <string>
#include <vector>

namespace fastsim::bench {

struct NnRow {
  int C = 0, N = 0;
  int critic_d = 0, critic_ff = 0;  // the critic's width and feed-forward size
  double forward_us = 0.0, forward_backward_us = 0.0;
  double forward_gflops = 0.0, forward_backward_gflops = 0.0;
};

struct NnReport {
  double matmul_gflops = 0.0;  // Eigen float GEMM 256 x 256 x 256, one thread
  std::vector<NnRow> rows;
};

NnReport bench_actor_critic(double seconds_per_row);

}  // namespace fastsim::bench
