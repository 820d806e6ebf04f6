// libFuzzer harness: the .net.xml reader. Any input must give a Network or an InputError; anything
// else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/common/error.hpp"
#include "sim/net/net_reader.hpp"
#include "sim/net/route_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fastsim::Network net = fastsim::parse_net_xml(text, "fuzz.net.xml");
    (void)net;
  } catch (const fastsim::InputError&) {
  }
  return 0;
}
