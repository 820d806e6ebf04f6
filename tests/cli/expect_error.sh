#!/usr/bin/env bash
# usage: expect_error.sh PATTERN COMMAND...   passes when COMMAND exits non-zero and prints exactly one
# line on stderr that contains PATTERN (a fixed string).
set -u
pattern=$1; shift
err=$("$@" 2>&1 >/dev/null); status=$?
if [ "$status" -eq 0 ]; then echo "expected a non-zero exit from: $*"; exit 1; fi
if [ "$status" -ge 128 ]; then echo "crashed (status $status): $*"; exit 1; fi
lines=$(printf '%s\n' "$err" | grep -c .)
if [ "$lines" -ne 1 ]; then echo "expected one line of error, got $lines:"; printf '%s\n' "$err"; exit 1; fi
if ! printf '%s' "$err" | grep -qF -- "$pattern"; then echo "error does not mention '$pattern': $err"; exit 1; fi
echo "ok: $err"
