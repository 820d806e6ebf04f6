// The two sides of a validation case. Each runs the episode's trips on the map and fills a CaseResult.
// run_sumo_case is the only function of the project that talks to SUMO (sumo_side.cpp includes libsumo);
// it must run in its own process (libsumo holds one simulation per process).
#pragma once
#include <string>
#include <vector>

#include "sim/net/route_table.hpp"
#include "rl/rl_scenario.hpp"
#include "sim/net/scenario.hpp"
#include "validation/case.hpp"

namespace fastsim::validation {

CaseResult run_fastsim_case(const CaseSpec& c, const rl::RlMap& map, const RouteTable& routes,
                            const std::vector<TripSpec>& trips);

// False when this build has no libsumo (the SUMO package was not installed at configure time).
bool sumo_available();
// SUMO's version string, or why it is unavailable.
std::string sumo_version();
CaseResult run_sumo_case(const CaseSpec& c, const rl::RlMap& map, const std::vector<TripSpec>& trips);

}  // namespace fastsim::validation
