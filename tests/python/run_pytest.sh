#!/usr/bin/env bash
# usage: run_pytest.sh PYTHONPATH_DIR SOURCE_DIR — the Python tests (pytest) of the fastsim module, as a
# ctest. Exits 77 (ctest: skipped) with the reason when the module was not built (no pybind11) or the
# system Python lacks numpy, pytest or torch.
set -u
py=/usr/bin/python3
export PYTHONPATH="$1${PYTHONPATH:+:$PYTHONPATH}"
src=$2
if [ ! -x "$py" ]; then echo "SKIP: no $py"; exit 77; fi
for m in numpy pytest torch; do
  if ! "$py" -c "import $m" 2>/dev/null; then
    echo "SKIP: $py cannot import $m (apt-get install python3-numpy python3-pytest python3-torch)"; exit 77
  fi
done
if ! "$py" -c "import fastsim._core" 2>/dev/null; then
  echo "SKIP: the fastsim module is not built in $1 (apt-get install pybind11-dev, then build again)"; exit 77
fi
# pytest's temporary directories in a fresh one of ours, removed afterwards (hermetic: nothing left in /tmp).
scratch=$(mktemp -d); trap 'rm -rf "$scratch"' EXIT
cd "$src" && "$py" -m pytest -q -rs -p no:cacheprovider --basetemp="$scratch/pytest" tests/python
