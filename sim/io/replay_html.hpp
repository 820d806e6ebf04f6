// The replay page: one self-contained HTML file (the player's script and the data inline, nothing
// fetched) that draws the network from its .net.xml shapes and plays one or more recorded runs of the
// same episode, synchronised, one above the other.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "sim/io/replay_recorder.hpp"
#include "sim/net/network.hpp"

namespace fastsim {

struct ReplayDocument {
  std::string title;
  std::vector<ReplayLegendEntry> legend;  // by tag
  std::vector<const ReplayRun*> runs;     // recorded on the same network
};

// Writes the page. Throws InputError when the runs hold no frame.
void write_replay_html(std::ostream& out, const Network& net, const ReplayDocument& doc);

// Standard base64 (RFC 4648, with padding): how the page carries the binary columns.
std::string base64_encode(const void* data, size_t bytes);

}  // namespace fastsim
