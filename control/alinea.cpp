// ALINEA's update and its realisation as green, yellow and a red of the length the rate needs.
#include "control/alinea.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fastsim::control {

const char* alinea_params_problem(const AlineaParams& p) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(p.gain_vph) && p.gain_vph >= 0)) return "the gain K_R must be a finite number >= 0";
  if (!(finite(p.target_occupancy_pct) && p.target_occupancy_pct > 0 && p.target_occupancy_pct < 100))
    return "the target occupancy must lie within (0, 100) %";
  if (!(finite(p.green_s) && p.green_s > 0)) return "the green must be > 0 s";
  if (!(finite(p.yellow_s) && p.yellow_s >= 0)) return "the yellow must be >= 0 s";
  if (!(finite(p.released_per_green) && p.released_per_green > 0))
    return "the vehicles released per green must be > 0";
  if (!(finite(p.min_cycle_s) && finite(p.max_cycle_s) && p.min_cycle_s >= p.green_s + p.yellow_s &&
        p.max_cycle_s >= p.min_cycle_s && p.max_cycle_s <= 600))
    return "the cycle bounds must satisfy green + yellow <= min cycle <= max cycle <= 600 s";
  if (!(finite(p.initial_rate_vph) && p.initial_rate_vph > 0)) return "the initial rate must be > 0 veh/h";
  return "";
}

Alinea::Alinea(const AlineaParams& p) : p_(p) {
  if (*alinea_params_problem(p)) throw std::invalid_argument(alinea_params_problem(p));
  reset();
}

double Alinea::min_rate_vph() const { return p_.released_per_green * 3600.0 / p_.max_cycle_s; }
double Alinea::max_rate_vph() const { return p_.released_per_green * 3600.0 / p_.min_cycle_s; }

void Alinea::reset() {
  rate_ = std::clamp(p_.initial_rate_vph, min_rate_vph(), max_rate_vph());
  cycle_ = cycle_for(rate_);
  cycle_start_s_ = elapsed_s_ = 0.0;
  occ_sum_ = occ_time_ = last_occ_ = 0.0;
  cycles_.clear();
}

double Alinea::cycle_for(double rate) const {
  return std::clamp(p_.released_per_green * 3600.0 / rate, p_.min_cycle_s, p_.max_cycle_s);
}

MeterLight Alinea::light(double t) const {
  const double in_cycle = t - cycle_start_s_;
  constexpr double kEps = 1e-9;  // step times are multiples of the step; compare with a margin
  if (in_cycle < p_.green_s - kEps) return MeterLight::Green;
  if (in_cycle < p_.green_s + p_.yellow_s - kEps) return MeterLight::Yellow;
  return MeterLight::Red;
}

void Alinea::observe(double occupancy_pct, double dt_s) {
  occ_sum_ += occupancy_pct * dt_s;
  occ_time_ += dt_s;
  elapsed_s_ += dt_s;
  // The cycle ends at the step nearest to its length.
  if (elapsed_s_ - cycle_start_s_ < cycle_ - 0.5 * dt_s) return;
  last_occ_ = occ_sum_ / occ_time_;
  rate_ = std::clamp(rate_ + p_.gain_vph * (p_.target_occupancy_pct - last_occ_), min_rate_vph(), max_rate_vph());
  cycle_ = cycle_for(rate_);
  cycle_start_s_ = elapsed_s_;
  cycles_.push_back({elapsed_s_, last_occ_, rate_, cycle_});
  occ_sum_ = occ_time_ = 0.0;
}

}  // namespace fastsim::control
