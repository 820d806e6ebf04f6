// Replay frames: the world's vehicles, signals and counters, quantised as the page decodes them.
#include "sim/io/replay_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/common/error.hpp"

namespace fastsim {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kSpeedStepMps = 0.25;
constexpr double kStoppedMps = 0.1;  // SUMO's waiting threshold: a vehicle this slow counts as stopped
constexpr double kGridSteps = 32000.0;  // int16 with room for a vehicle a little outside the box
constexpr double kFinestQuantumM = 0.1;  // a tenth of a metre: well below a pixel at any sensible zoom

uint8_t clamp_byte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

int16_t grid_step(double v, double centre, double quantum) {
  return static_cast<int16_t>(std::clamp(std::lround((v - centre) / quantum), -32767L, 32767L));
}

}  // namespace

std::vector<ReplayLegendEntry> replay_kind_legend() { return {{"human driver", "#e8eaed"}, {"AV", "#4c8df6"}}; }

ReplayGrid replay_grid(const Network& net) {
  ReplayGrid g;
  g.centre_x = 0.5 * (net.min_x + net.max_x);
  g.centre_y = 0.5 * (net.min_y + net.max_y);
  const double half_extent = 0.5 * std::max(net.max_x - net.min_x, net.max_y - net.min_y);
  g.quantum_m = std::max(kFinestQuantumM, half_extent / kGridSteps);
  return g;
}

std::vector<int> replay_signal_links(const Network& net) {
  std::vector<int> out;
  for (size_t l = 0; l < net.links.size(); ++l)
    if (!net.lanes[net.links[l].from_lane].internal) out.push_back(static_cast<int>(l));
  return out;
}

ReplayRecorder::ReplayRecorder(const Network& net, std::string label)
    : grid_(replay_grid(net)), signal_links_(replay_signal_links(net)) {
  run_.label = std::move(label);
}

void ReplayRecorder::record(const World& w, const uint8_t* tags) {
  ReplayRun& r = run_;
  r.time_s.push_back(w.time_s);
  size_t n = 0;
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    ++n;
    double heading = 0.0;
    const Point p = w.net.position_at(w.lane[i], w.pos_m[i], &heading);
    r.x.push_back(grid_step(p.x, grid_.centre_x, grid_.quantum_m));
    r.y.push_back(grid_step(p.y, grid_.centre_y, grid_.quantum_m));
    double turn = heading / kTwoPi;
    turn -= std::floor(turn);
    r.heading.push_back(static_cast<uint8_t>(std::lround(turn * 256.0) & 0xff));
    const double v = w.speed_mps[i];
    r.speed.push_back(v <= kStoppedMps ? 0 : std::max<uint8_t>(1, clamp_byte(v / kSpeedStepMps)));
    r.length.push_back(clamp_byte(w.length_m[i] * 10.0));
    r.tag.push_back(tags ? tags[i] : (w.type_of(i).is_av() ? kReplayTagAv : kReplayTagHuman));
    r.id.push_back(static_cast<uint32_t>(w.trip[i]));
  }
  if (n > std::numeric_limits<uint16_t>::max())
    throw InputError("replay: " + std::to_string(n) + " vehicles in one frame, more than a replay holds (65535)");
  r.count.push_back(static_cast<uint16_t>(n));
  for (int l : signal_links_) {
    uint8_t b = static_cast<uint8_t>(w.link_signal[l]) & kReplaySignalMask;
    if (w.link_av_stop[l]) b |= kReplayAvStopBit;
    r.signals.push_back(b);
  }
  // Trips are sorted by scheduled time (World::reset), so those due by now are a prefix.
  const auto& spec = w.trips.spec;
  const auto due = std::upper_bound(spec.begin(), spec.end(), w.time_s + 1e-9,
                                    [](double t, const TripSpec& s) { return t < s.scheduled_s; });
  r.scheduled.push_back(static_cast<uint32_t>(due - spec.begin()));
  r.left.push_back(static_cast<uint32_t>(w.stats.left));
  r.present.push_back(static_cast<uint32_t>(w.num_present()));
  r.waiting.push_back(static_cast<uint32_t>(w.num_waiting()));
}

void ReplayHooks::reset() {
  starting_ = true;
  if (inner_) inner_->reset();
}

void ReplayHooks::before_step(World& w) {
  if (starting_) recorder_.record(w);
  starting_ = false;
  if (inner_) inner_->before_step(w);
}

void ReplayHooks::after_step(const World& w) {
  if (inner_) inner_->after_step(w);
  const double k = w.time_s / interval_s_;
  if (std::abs(k - std::round(k)) < 1e-6) recorder_.record(w);
}

}  // namespace fastsim
