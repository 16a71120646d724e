#!/bin/sh
# ci_step.sh NAME COMMAND [ARGS...]: runs COMMAND and prints "ci: NAME took S s" (and its exit
# code when it fails), so a CI log shows where the time goes. Exits with COMMAND's exit code.
set -u
name=$1
shift
start=$(date +%s)
"$@"
rc=$?
if [ "$rc" -eq 0 ]; then status=""; else status=" (exit $rc)"; fi
echo "ci: $name took $(( $(date +%s) - start )) s$status" >&2
exit $rc
