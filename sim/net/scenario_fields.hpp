// Checked reads of a scenario.json's fields: every failure is an InputError naming the file and the field.
// Shared by the simulator's part of the file (sim/net/scenario.cpp) and the RL part (rl/rl_scenario.cpp).
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/common/error.hpp"
#include "sim/net/network.hpp"

namespace fastsim {

struct ScenarioFields {
  std::string path;
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

  const nlohmann::json& need(const nlohmann::json& obj, const char* key, const std::string& ctx) const {
    if (!obj.is_object() || !obj.contains(key)) fail(ctx + ": missing field '" + key + "'");
    return obj.at(key);
  }
  double num(const nlohmann::json& obj, const char* key, const std::string& ctx) const {
    const nlohmann::json& v = need(obj, key, ctx);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(ctx + ": field '" + key + "' must be a number");
    return v.get<double>();
  }
  std::string str(const nlohmann::json& obj, const char* key, const std::string& ctx) const {
    const nlohmann::json& v = need(obj, key, ctx);
    if (!v.is_string()) fail(ctx + ": field '" + key + "' must be a string");
    return v.get<std::string>();
  }
  // A normal (not junction-internal) edge of the network.
  int edge(const Network& net, const std::string& id, const std::string& ctx) const {
    const int e = net.edge_index(id);
    if (e < 0 || net.edges[e].internal) fail(ctx + ": unknown edge '" + id + "'");
    return e;
  }
};

// The parsed text of a scenario file; `source` names it in errors (malformed JSON, or a number beyond double).
nlohmann::json parse_scenario_json(const std::string& text, const std::string& source);
// The same, read from `path`.
nlohmann::json read_scenario_json(const std::string& path);

}  // namespace fastsim
