// Export of an episode as a SUMO .rou.xml: the vTypes with our parameters (IDM), the scenario's routes
// and one explicit <vehicle> per trip (depart time, route, type, speedFactor, departLane="best",
// departSpeed="max"), so that SUMO runs the very same vehicles. Written atomically.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "sim/traffic/demand.hpp"
#include "sim/net/scenario.hpp"
#include "sim/models/vehicle_type.hpp"

namespace fastsim {

void write_rou_xml(const std::string& path, const Scenario& sc, const Network& net,
                   const std::array<VehicleType, kNumVehicleKinds>& types, const std::vector<TripSpec>& trips);

}  // namespace fastsim
