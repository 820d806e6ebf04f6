// Built instead of sumo_side.cpp when CMake found no SUMO: validate-against-sumo says so and stops.
#include "sim/common/error.hpp"
#include "validation/simulators.hpp"

namespace fastsim::validation {

bool sumo_available() { return false; }

std::string sumo_version() {
  return "not available: this build found no SUMO (install the Debian package 'sumo', e.g. WITH_SUMO=1 "
         "bash scripts/install_deps.sh, then re-run cmake)";
}

CaseResult run_sumo_case(const CaseSpec&, const rl::RlMap&, const std::vector<TripSpec>&) { throw InputError("SUMO is " + sumo_version()); }

}  // namespace fastsim::validation
