// The staggered meter's phase (stagger.hpp).
#include "control/stagger.hpp"

#include <cmath>
#include <stdexcept>

namespace fastsim::control {

Stagger::Stagger(std::vector<double> offsets, double green_s, double yellow_s)
    : offsets_(std::move(offsets)), green_s_(green_s), yellow_s_(yellow_s) {
  if (offsets_.empty()) throw std::invalid_argument("the stagger needs one offset per link of the light");
  for (double o : offsets_)
    if (!(std::isfinite(o) && o >= 0.0 && o < 1.0))
      throw std::invalid_argument("stagger offsets are fractions of the cycle within [0, 1)");
  if (!(std::isfinite(green_s) && green_s > 0.0)) throw std::invalid_argument("the green must be > 0 s");
  if (!(std::isfinite(yellow_s) && yellow_s >= 0.0)) throw std::invalid_argument("the yellow must be >= 0 s");
}

MeterLight Stagger::light(int link, double cycle_s) const {
  double x = phase_ - offsets_[link];
  x -= std::floor(x);
  // The phase is a sum of dt / cycle: a green due at this step may read as 1 - 1e-16 of the cycle.
  constexpr double kEps = 1e-9;
  if (x > 1.0 - kEps) x = 0.0;
  const double t = x * cycle_s;
  if (t < green_s_ - kEps) return MeterLight::Green;
  if (t < green_s_ + yellow_s_ - kEps) return MeterLight::Yellow;
  return MeterLight::Red;
}

void Stagger::advance(double dt_s, double cycle_s) {
  phase_ += dt_s / cycle_s;
  phase_ -= std::floor(phase_);
}

std::vector<double> default_stagger_offsets(int links) {
  // Bit-reversed order (0, 2, 1, 3 for four links): neighbours that share a zipper are half a cycle
  // apart, and so are the pairs that share the next one.
  if (links == 4) return {0.0, 0.5, 0.25, 0.75};
  std::vector<double> o(static_cast<size_t>(links));
  for (int l = 0; l < links; ++l) o[l] = static_cast<double>(l) / links;
  return o;
}

}  // namespace fastsim::control
