# Sourced by the SUMO tests: sets SUMO_HOME, a temporary $out removed on exit, and exits 77 (CTest's
# skip) when validate-against-sumo ($bin) was built without SUMO.
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
if "$bin" --map lane_drop --episodes 1 --duration 1 --out "$out/probe" --no-plots 2>&1 | grep -q "SUMO is not available"; then
  echo "skipped: this build has no SUMO (install the Debian package sumo and re-run cmake)"; exit 77
fi
