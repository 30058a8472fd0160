#!/bin/sh
# Runs node with the arguments, or exits 77 (what ctest reports as skipped) with the reason
# when node is not on PATH, so the browser tests skip rather than fail on a machine without it.
if ! command -v node >/dev/null 2>&1; then
    echo "SKIPPED: node is not on PATH (scripts/setup --browser installs it)"
    exit 77
fi
exec node "$@"
