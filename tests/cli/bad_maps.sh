#!/usr/bin/env bash
# usage: bad_maps.sh FASTSIM_RUN MAPS_DIR — damaged copies of a map must give one-line errors naming
# the file, never a crash.
set -u
run=$1; maps=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
make_map() { mkdir -p "$tmp/$1"; cp "$maps/lane_drop/scenario.json" "$maps/lane_drop/lane_drop.net.xml" "$tmp/$1/"; }
expect() { "$here/expect_error.sh" "$2" "$run" --maps-dir "$tmp" --map "$1" --demand 1000 --duration 10 || fail=1; }

make_map truncated_xml
head -c 2000 "$maps/lane_drop/lane_drop.net.xml" > "$tmp/truncated_xml/lane_drop.net.xml"
expect truncated_xml "lane_drop.net.xml: malformed XML"

make_map actuated_light
sed -i 's/type="static"/type="actuated"/' "$tmp/actuated_light/lane_drop.net.xml"
expect actuated_light "only static programs are modelled"

make_map yielding_green
sed -i 's/state="GGGG"/state="GGgG"/' "$tmp/yielding_green/lane_drop.net.xml"
expect yielding_green "signal state letter 'g' is not modelled"

make_map right_on_red
sed -i 's/type="traffic_light"/type="traffic_light_right_on_red"/' "$tmp/right_on_red/lane_drop.net.xml"
expect right_on_red "only 'traffic_light'"

make_map unknown_light
sed -i 's/tl="3" linkIndex="2"/tl="9" linkIndex="2"/' "$tmp/unknown_light/lane_drop.net.xml"
expect unknown_light "names traffic light '9', which has no <tlLogic>"

make_map unknown_meter_light
sed -i 's/"traffic_light": "3"/"traffic_light": "9"/' "$tmp/unknown_meter_light/scenario.json"
expect unknown_meter_light "meter: the network has no traffic light '9'"

make_map lane_changes_not_bool
sed -i 's/"own_lane_changes": false/"own_lane_changes": "no"/' "$tmp/lane_changes_not_bool/scenario.json"
expect lane_changes_not_bool "field 'own_lane_changes' must be true or false"

make_map empty_levels
sed -i 's/"demand_vph": \[1500, 2000, 2500, 3000\]/"demand_vph": []/' "$tmp/empty_levels/scenario.json"
expect empty_levels "'demand_vph' must be a non-empty array"

make_map duplicate_route
sed -i 's/"share": 1.0}/"share": 0.5}, {"id": "through", "group": "main", "edges": ["1", "2", "3", "4", "5"], "share": 0.5}/' "$tmp/duplicate_route/scenario.json"
expect duplicate_route "duplicate route id 'through'"

# A number beyond double (nlohmann's out_of_range, not a parse_error: found by fuzz/scenario_json).
make_map huge_number
sed -i 's/"demand_vph": \[1500,/"demand_vph": [1e99999,/' "$tmp/huge_number/scenario.json"
expect huge_number "malformed JSON"

make_map bad_number
sed -i 's/length="280.00"/length="abc"/' "$tmp/bad_number/lane_drop.net.xml"
expect bad_number "is not a number"

make_map bad_json
printf '{"map": "x", "net_file": "lane_drop.net.xml", "routes": [' > "$tmp/bad_json/scenario.json"
expect bad_json "scenario.json: malformed JSON"

make_map unknown_edge
sed -i 's/"3", "4", "5"/"3", "9", "5"/' "$tmp/unknown_edge/scenario.json"
expect unknown_edge "unknown edge '9'"

make_map missing_net
rm "$tmp/missing_net/lane_drop.net.xml"
expect missing_net "cannot open network file"
make_map net_is_directory
rm "$tmp/net_is_directory/lane_drop.net.xml" && mkdir "$tmp/net_is_directory/lane_drop.net.xml"
expect net_is_directory "lane_drop.net.xml: is a directory, not a network file"

# A route is a simple path: over a loop a vehicle would drive forever.
make_map route_loop
sed -i 's/"edges": \["1", "2", "3", "4", "5"\]/"edges": ["1", "2", "3", "2", "3", "4", "5"]/' "$tmp/route_loop/scenario.json"
expect route_loop "route 'through': edge '2' appears twice; a route must be a simple path"

# A misspelt key is an error, not a default left in place.
make_map unknown_key
sed -i 's/"own_lane_changes": false/"own_lane_change": false/' "$tmp/unknown_key/scenario.json"
expect unknown_key "scenario.json: scenario: unknown key 'own_lane_change'"
make_map unknown_route_key
sed -i 's/"share": 1.0}/"share": 1.0, "weight": 2}/' "$tmp/unknown_route_key/scenario.json"
expect unknown_route_key "route 0: unknown key 'weight'"

# The RL part, read by the programs that drive AVs.
if [ -n "${3:-}" ]; then
  eval_bin=$3
  expect_rl() { "$here/expect_error.sh" "$2" "$eval_bin" --maps-dir "$tmp" --map "$1" --controller nc --episodes 1 || fail=1; }
  make_map no_zones
  python3 - "$tmp/no_zones/scenario.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["activation_zones"] = []; json.dump(j, open(sys.argv[1], "w"))
PY
  expect_rl no_zones "'activation_zones' must be a non-empty array"
  make_map huge_c
  sed -i 's/"max_vehicles_C": 400/"max_vehicles_C": 1e8/' "$tmp/huge_c/scenario.json"
  expect_rl huge_c "max_vehicles_C must be at most 4096"
fi
exit $fail
