// The staggered meter's phase and its controller (stagger.hpp).
#include "control/stagger.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

StaggerParams stagger_recipe() {
  constexpr double kRecipeRate_vph = 2057.14;  // 4 vehicles per 7 s cycle
  StaggerParams p;
  p.rate.gain_vph = 0.0;
  p.rate.initial_rate_vph = kRecipeRate_vph;
  p.rate.min_cycle_s = 5.0;
  p.pair_choice = true;
  p.spare_slots = true;
  p.guard_speed_mps = 14.0;
  p.guard_release_mps = 17.0;
  p.guard_cycle_s = 10.0;
  return p;
}

namespace {

Alinea checked_rate(const StaggerParams& p) {
  if (*alinea_params_problem(p.rate)) throw std::invalid_argument(alinea_params_problem(p.rate));
  return Alinea(p.rate);
}

Stagger checked_stagger(const StaggerParams& p, int links) {
  std::vector<double> o = p.offsets.empty() ? default_stagger_offsets(links) : p.offsets;
  if (static_cast<int>(o.size()) != links)
    throw std::invalid_argument(std::to_string(o.size()) + " offsets for a light of " + std::to_string(links) +
                                " links");
  return Stagger(o, p.rate.green_s, p.rate.yellow_s);
}

}  // namespace

StaggerController::StaggerController(const StaggerParams& p, std::vector<int> partners)
    : alinea_(checked_rate(p)),
      stagger_(checked_stagger(p, static_cast<int>(partners.size()))),
      partners_(std::move(partners)),
      pair_choice_(p.pair_choice),
      spare_slots_(p.spare_slots),
      green_s_(p.rate.green_s),
      yellow_s_(p.rate.yellow_s),
      guard_speed_(p.guard_speed_mps),
      guard_release_(std::max(p.guard_release_mps, p.guard_speed_mps)),
      guard_cycle_(p.guard_cycle_s) {
  for (int q : partners_)
    if (q < -1 || q >= links()) throw std::invalid_argument("a stagger partner must be a link of the light or -1");
  if (p.spare_slots && !p.pair_choice) throw std::invalid_argument("the spare slots need the pair choice");
  if (!(std::isfinite(p.queue_zone_m) && p.queue_zone_m > 0.0))
    throw std::invalid_argument("the pair choice's queue zone must be > 0 m");
  if (!(std::isfinite(guard_speed_) && guard_speed_ >= 0.0 && std::isfinite(guard_release_)))
    throw std::invalid_argument("the guard's speeds must be finite and >= 0 m/s");
  if (guard_speed_ > 0.0 && !(guard_cycle_ >= p.rate.green_s + p.rate.yellow_s && guard_cycle_ <= 600.0))
    throw std::invalid_argument("the guard's cycle must hold the green and the yellow");
  state_.assign(partners_.size(), 'r');
  reset();
}

void StaggerController::reset() {
  alinea_.reset();
  stagger_.reset();
  was_green_.assign(partners_.size(), 0);
  since_green_s_.assign(partners_.size(), 1e9);
  guarding_ = false;
  step_cycle_s_ = alinea_.cycle_s();
}

void StaggerController::set_state_from_greens() {
  constexpr double kEps = 1e-9;  // times are sums of the step
  for (int l = 0; l < links(); ++l)
    state_[l] = since_green_s_[l] < green_s_ - kEps             ? 'G'
                : since_green_s_[l] < green_s_ + yellow_s_ - kEps ? 'y'
                                                                  : 'r';
}

void StaggerController::after_step(double occupancy_pct, double guard_speed_sum_mps, int guard_vehicles,
                                   double dt_s) {
  alinea_.observe(occupancy_pct, dt_s);
  stagger_.advance(dt_s, step_cycle_s_);
  for (double& t : since_green_s_) t += dt_s;
  if (guard_speed_ > 0.0) {
    const double v = guard_vehicles > 0 ? guard_speed_sum_mps / guard_vehicles : 1e9;  // nobody there: nothing slowed
    if (v < guard_speed_) guarding_ = true;
    if (v > guard_release_) guarding_ = false;
  }
}

}  // namespace fastsim::control
