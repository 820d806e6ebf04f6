#!/usr/bin/env bash
# scripts/sumo_noise_floor.py on two hand-made figures.csv: each tolerance form judged as the report
# does (points, % of SUMO, % with a floor in s, veh or veh/h: the sampling floor), n/a rows and untoleranced rows skipped, counts as expected.
set -eu
script=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
head='map,demand_vph,figure,fastsim,sumo,tolerance,verdict,note'
cat > "$dir/a.csv" <<CSV
$head
m,1000,throughput_pct,90,94,abs diff <= 5 pts,PASS,
m,1000,travel_time_median_s[A_B],120,100,abs diff <= 15 % of SUMO,FAIL,
m,1000,t_wait_s,50,30,abs diff <= 25 % of SUMO or 30 s,PASS,
m,1000,"discharge_vph[junction C, east exit]",400,300,abs diff <= 10 % of SUMO,FAIL,
m,1000,"discharge_vph[node 4]",0,1440,abs diff <= 10 % of SUMO,n/a,too few intervals
m,1000,"discharge_vph[node 5]",1400,1600,abs diff <= 10 % of SUMO or 250.5 veh/h,PASS,the floor is 2 standard errors
m,1000,collisions,0,0,must be 0 in both,PASS,
CSV
cat > "$dir/b.csv" <<CSV
$head
m,1000,throughput_pct,90,88,abs diff <= 5 pts,PASS,
m,1000,travel_time_median_s[A_B],120,112,abs diff <= 15 % of SUMO,PASS,
m,1000,t_wait_s,50,70,abs diff <= 25 % of SUMO or 30 s,PASS,
m,1000,"discharge_vph[junction C, east exit]",400,340,abs diff <= 10 % of SUMO,PASS,
m,1000,"discharge_vph[node 4]",0,1400,abs diff <= 10 % of SUMO,PASS,
m,1000,"discharge_vph[node 5]",1400,1900,abs diff <= 10 % of SUMO or 120 veh/h,PASS,
m,1000,collisions,0,0,must be 0 in both,PASS,
CSV
out=$(/usr/bin/python3 "$script" "$dir/a.csv" "$dir/b.csv" 2>"$dir/err")
summary=$(cat "$dir/err")
expect() { printf '%s\n' "$out" | grep -qF -- "$1" || { echo "missing line: $1"; printf '%s\n' "$out"; exit 1; }; }
expect 'm,1000,throughput_pct,90,94,88,abs diff <= 5 pts,PASS,FAIL'
expect 'm,1000,travel_time_median_s[A_B],120,100,112,abs diff <= 15 % of SUMO,FAIL,PASS'
expect 'm,1000,t_wait_s,50,30,70,abs diff <= 25 % of SUMO or 30 s,PASS,FAIL'
expect '"discharge_vph[junction C, east exit]",400,300,340,abs diff <= 10 % of SUMO,FAIL,FAIL'
expect 'discharge_vph[node 5],1400,1600,1900,abs diff <= 10 % of SUMO or 250.5 veh/h,PASS,FAIL'
if printf '%s\n' "$out" | grep -qF 'node 4'; then echo "an n/a figure was compared"; exit 1; fi
if printf '%s\n' "$out" | grep -qF 'collisions'; then echo "a figure without a numeric tolerance was compared"; exit 1; fi
[ "$summary" = "# 5 figures: fastsim FAILs against SUMO 2, SUMO FAILs against itself 4, both 1" ] ||
  { echo "summary: $summary"; exit 1; }
# Not a figures.csv: one line naming the file.
echo 'a,b' > "$dir/bad.csv"; echo '1,2' >> "$dir/bad.csv"
if err=$(/usr/bin/python3 "$script" "$dir/bad.csv" "$dir/b.csv" 2>&1 >/dev/null); then echo "accepted a bad file"; exit 1; fi
printf '%s' "$err" | grep -qF "$dir/bad.csv" || { echo "error does not name the file: $err"; exit 1; }
echo ok
