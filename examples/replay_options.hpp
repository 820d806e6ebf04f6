// --replay (and fastsim-eval's --replay-compare): the options and the writing of the HTML replay
// (sim/io/replay_html.hpp) shared by fastsim-run and fastsim-eval.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/common/atomic_file.hpp"
#include "sim/io/replay_html.hpp"

namespace fastsim {

struct ReplayOptions {
  std::string path;     // empty: no replay
  std::string compare;  // fastsim-eval: a second controller on the same episode, empty: none
};

inline void add_replay_options(CLI::App& app, ReplayOptions& o, const std::string& which_episode, bool compare) {
  app.add_option("--replay", o.path,
                 "Write " + which_episode +
                     " as one self-contained HTML file that plays it in a browser (lanes, vehicles by kind and, where "
                     "a controller drives the AVs, by their actions, signals, throughput / outflow / vehicles over "
                     "time; no network needed)");
  if (compare)
    app.add_option("--replay-compare", o.compare,
                   "Also run the replayed episode under this controller, nc (no control) or alinea (the map's meter "
                   "light), and show both runs in the replay, synchronised, one above the other (needs --replay)")
        ->check(CLI::IsMember({"nc", "alinea"}));
}

// "lane_drop, 3000 veh/h, evaluation episode 0, 20 % AVs"
inline std::string replay_title(const std::string& map, double demand_vph, const std::string& episode,
                                double av_share) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s, %.0f veh/h, %s, %.0f %% AVs", map.c_str(), demand_vph, episode.c_str(),
                av_share * 100.0);
  return buf;
}

// Writes the page into a file opened before the runs (so that an unwritable path fails first) and
// renames it into place.
inline void write_replay_file(AtomicFile& file, const Network& net, const ReplayDocument& doc) {
  write_replay_html(file.stream(), net, doc);
  file.commit();
}

}  // namespace fastsim
