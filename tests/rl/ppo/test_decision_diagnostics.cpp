// diagnostics.csv's rows on a hand-built rollout: action shares per edge and the stop-vs-drive
// advantages, split by what the reference rule would do.
#include <catch2/catch.hpp>
#include <sstream>

#include "rl/env_config.hpp"
#include "rl/ppo/decision_diagnostics.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {
std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> f;
  std::stringstream s(row);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  if (!row.empty() && row.back() == ',') f.push_back("");
  return f;
}
}  // namespace

TEST_CASE("decision diagnostics: per-edge shares and stop-vs-drive advantages by hand", "[unit][ppo]") {
  Network net;
  net.edges.resize(2);
  net.edges[0].id = "3";
  net.edges[1].id = "4";
  constexpr int S = kFirstSpeedAction, F = kFullSpeedAction;
  // Edge 3: stops with advantages 1 (rule stops) and 3 (rule drives), drives with -1 (rule stops) and 2
  // (rule drives); edge 4: one drive; one empty slot. One slot per sample, so that each decision has an
  // advantage of its own.
  const std::vector<int32_t> actions = {S, F, S, F, F, -1};
  const std::vector<int32_t> edges = {0, 0, 0, 0, 1, -1};
  const std::vector<int8_t> rule = {1, 1, 0, 0, 0, -1};
  const std::vector<double> adv = {1.0, -1.0, 3.0, 2.0, 0.5, 0.0};
  const RolloutDecisions d{6, 1, actions.data(), edges.data(), rule.data(), adv.data()};
  const std::vector<std::string> rows = diagnostic_rows(7, 2400, net, d);
  REQUIRE(rows.size() == 2);
  const auto header = fields(kDiagnosticsCsvHeader);
  const auto e3 = fields(rows[0]), e4 = fields(rows[1]);
  REQUIRE(e3.size() == header.size());
  REQUIRE(e4.size() == header.size());
  auto at = [&](const std::vector<std::string>& r, const std::string& col) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == col) return std::stod(r[i]);
    FAIL("no column " << col);
    return 0.0;
  };
  constexpr double kTol = 1e-4;  // printed with 4-5 decimals
  CHECK(e3[2] == "3");
  CHECK(at(e3, "iteration") == 7);
  CHECK(at(e3, "env_steps") == 2400);
  CHECK(at(e3, "decisions") == 4);
  CHECK(at(e3, "share_v0") == Approx(0.5).margin(kTol));
  CHECK(at(e3, "share_v1") == Approx(0.5).margin(kTol));
  CHECK(at(e3, "stop_n") == 2);
  CHECK(at(e3, "stop_adv") == Approx(2.0).margin(kTol));  // (1 + 3) / 2
  CHECK(at(e3, "stop_adv_se") == Approx(1.0).margin(kTol));  // sd sqrt(2) / sqrt(2)
  CHECK(at(e3, "drive_adv") == Approx(0.5).margin(kTol));  // (-1 + 2) / 2
  CHECK(at(e3, "rule_stop_share") == Approx(0.5).margin(kTol));
  CHECK(at(e3, "rule_stop_stop_adv") == Approx(1.0).margin(kTol));
  CHECK(at(e3, "rule_stop_drive_adv") == Approx(-1.0).margin(kTol));
  CHECK(e4[2] == "4");
  CHECK(at(e4, "decisions") == 1);
  CHECK(at(e4, "drive_n") == 1);
  CHECK(at(e4, "stop_n") == 0);
  // Without a reference rule the rule's columns stay empty.
  const RolloutDecisions no_rule{6, 1, actions.data(), edges.data(), nullptr, adv.data()};
  const auto plain = fields(diagnostic_rows(7, 2400, net, no_rule)[0]);
  REQUIRE(plain.size() == header.size());
  CHECK(plain.back().empty());
}
