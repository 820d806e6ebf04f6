// Reads a SUMO .net.xml (pugixml) into a Network. Rejects what the simulator does not model
// (traffic lights, minor/yield links until priority junctions land, sublane nets) with an InputError.
#pragma once
#include <string>

#include "sim/net/network.hpp"

namespace fastsim {

Network read_net_xml(const std::string& path);
// The same from the text of a .net.xml; `source` names it in errors.
Network parse_net_xml(const std::string& text, const std::string& source);

}  // namespace fastsim
