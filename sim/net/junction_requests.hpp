// The junction request tables of a .net.xml (SUMO's <junction><request index foes response cont>), read
// with the junctions, and the link rules they give once the connections are known: request indices,
// chains through internal junctions, foes, who yields to whom, and the waiting points inside. Internal
// to the net reader (sim/net/net_reader.cpp).
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sim/net/network.hpp"

namespace fastsim {

struct JunctionRequests {
  std::unordered_map<std::string, int> junction_by_id;
  std::unordered_map<int, std::pair<int, int>> request_of_via;  // via lane -> (junction, request index)
  std::vector<std::vector<std::string>> foes_of;                // per junction, per request: foes bitstring
  std::vector<std::vector<std::string>> response_of;            // per junction, per request: response bitstring
  std::vector<std::vector<uint8_t>> cont_of;                    // per junction, per request: may enter to wait inside
  std::vector<std::vector<int>> int_lanes_of, inc_lanes_of;     // per junction
};

// Fills every link's junction, request index, target edge and lane, foes, responses, must-yield and
// blocking lanes from the tables. Throws InputError naming nw.source_file.
void apply_junction_requests(Network& nw, const JunctionRequests& t);

}  // namespace fastsim
