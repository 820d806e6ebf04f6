// Recording an episode for the browser replay (sim/io/replay_html.hpp). Each frame keeps the vehicles
// present, quantised so that a 1200 s episode of a congested map stays a few megabytes, the state of
// every stop line's traffic and virtual signals, and the counters the page's time series plot.
//
// What a vehicle's colour means is the caller's: a frame takes one tag byte per world slot and the
// replay carries the legend that names the tags. Without tags a vehicle is tagged by its kind (human,
// AV); a controller layer outside the simulator passes its own (the RL side marks activated AVs and
// their actions), so the simulator never learns what an action is.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/net/network.hpp"
#include "sim/step/world.hpp"
#include "sim/traffic/episode.hpp"

namespace fastsim {

struct ReplayLegendEntry {
  std::string name;
  std::string colour;  // CSS colour
};

// The default tags: a vehicle's kind.
constexpr uint8_t kReplayTagHuman = 0, kReplayTagAv = 1;
std::vector<ReplayLegendEntry> replay_kind_legend();

// How positions are quantised: int16 steps of quantum_m around the centre of the network's box.
struct ReplayGrid {
  double centre_x = 0.0, centre_y = 0.0;
  double quantum_m = 0.1;
};
ReplayGrid replay_grid(const Network& net);

// The links whose signals a frame records: every link out of a normal lane (a stop line).
std::vector<int> replay_signal_links(const Network& net);

// Bits of a link's byte per frame: the real light's SignalState in the low two bits, and whether the
// AVs' virtual signal shows stop.
constexpr uint8_t kReplaySignalMask = 0x3, kReplayAvStopBit = 0x4;

// One recorded run: per frame its time and counters; the vehicles of all frames concatenated.
struct ReplayRun {
  std::string label;
  std::vector<double> time_s;
  std::vector<uint16_t> count;                  // vehicles in each frame
  std::vector<uint32_t> scheduled, left, present, waiting;  // per frame, cumulative where it says so
  std::vector<int16_t> x, y;                    // front bumper, grid steps
  std::vector<uint8_t> heading;                 // 256 steps per turn, mathematical (0 = +x, counter-clockwise)
  std::vector<uint8_t> speed;                   // 0.25 m/s steps; 0 only when stopped (<= 0.1 m/s)
  std::vector<uint8_t> length;                  // decimetres
  std::vector<uint8_t> tag;
  std::vector<uint32_t> id;                     // trip index
  std::vector<uint8_t> signals;                 // per frame, per replay_signal_links() entry
};

class ReplayRecorder {
 public:
  ReplayRecorder(const Network& net, std::string label);
  // Appends the world as it is now. tags: one per world slot (nullptr: by kind). Throws InputError when
  // a frame holds more vehicles than the encoding allows.
  void record(const World& w, const uint8_t* tags = nullptr);
  const ReplayRun& run() const { return run_; }

 private:
  ReplayGrid grid_;
  std::vector<int> signal_links_;
  ReplayRun run_;
};

// Records the world at the start of an episode run by run_trips and after every step that ends on a
// whole decision interval, around another controller's hooks.
class ReplayHooks : public StepHooks {
 public:
  ReplayHooks(ReplayRecorder& recorder, StepHooks* inner, double interval_s = 1.0)
      : recorder_(recorder), inner_(inner), interval_s_(interval_s) {}
  void reset() override;
  void before_step(World& w) override;
  void after_step(const World& w) override;

 private:
  ReplayRecorder& recorder_;
  StepHooks* inner_;
  double interval_s_;
  bool starting_ = true;  // reset() has no world: the first frame is taken before the first step
};

}  // namespace fastsim
