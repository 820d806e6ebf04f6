// Trajectories in SUMO's FCD output format (<fcd-export><timestep><vehicle .../>), written atomically.
#pragma once
#include <memory>
#include <string>

#include "sim/common/atomic_file.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

class FcdWriter {
 public:
  explicit FcdWriter(const std::string& path);
  // Writes the vehicles present after the step that began at `step_time_s` (SUMO's convention).
  void write_step(const World& w, double step_time_s);
  void finish();

 private:
  std::unique_ptr<AtomicFile> file_;
};

}  // namespace fastsim
