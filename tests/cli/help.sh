#!/usr/bin/env bash
# `graspsim help`, `graspsim --help` and `graspsim` list the commands with their summaries;
# `graspsim help COMMAND` shows that command's comment block; `--version` prints the version.
set -u
exe=$1 out=$2
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$exe" help >"$out/help.txt" 2>"$out/stderr" || fail "help: exit $?"
grep -q "^  help .*list the commands" "$out/help.txt" || fail "help not listed with summary: $(cat "$out/help.txt")"
grep -q "^  run " "$out/help.txt" || fail "run not listed"
grep -q "exit codes: 0 ok, 1 script error, 2 usage or bad input" "$out/help.txt" || fail "no exit codes"
# every shipped command appears
for f in "$(dirname "$0")"/../../lua/commands/*.lua; do
  name=$(basename "$f" .lua)
  grep -q "^  $name " "$out/help.txt" || fail "command $name not listed"
done

"$exe" --help >"$out/help2.txt" || fail "--help: exit $?"
cmp -s "$out/help.txt" "$out/help2.txt" || fail "--help differs from help"
"$exe" >"$out/help3.txt" || fail "no args: exit $?"
cmp -s "$out/help.txt" "$out/help3.txt" || fail "no-argument output differs from help"

"$exe" help help >"$out/help_help.txt" || fail "help help: exit $?"
grep -q "^usage: graspsim help \[COMMAND\]" "$out/help_help.txt" || fail "help help: $(cat "$out/help_help.txt")"
"$exe" help run >"$out/help_run.txt" || fail "help run: exit $?"
grep -q "^usage: graspsim run \[--timeout SECONDS\] \[--sandbox" "$out/help_run.txt" || fail "help run: $(cat "$out/help_run.txt")"

# run --help (and -h) is run's help, not a script named --help
for flag in --help -h; do
  "$exe" run "$flag" >"$out/run_help.txt" 2>&1 || fail "run $flag: exit $?: $(cat "$out/run_help.txt")"
  cmp -s "$out/help_run.txt" "$out/run_help.txt" || fail "run $flag differs from help run: $(cat "$out/run_help.txt")"
done

"$exe" help nope >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "help nope: exit $rc, expected 2"
grep -q "unknown command 'nope'" "$out/stderr" || fail "help nope: $(cat "$out/stderr")"

# COMMAND --help (and -h) prints that command's usage line on stdout and exits 0
for f in "$(dirname "$0")"/../../lua/commands/*.lua; do
  name=$(basename "$f" .lua)
  [ "$name" = help ] && continue
  for flag in --help -h; do
    "$exe" "$name" "$flag" >"$out/cmd_help.txt" 2>"$out/stderr" || fail "$name $flag: exit $?: $(cat "$out/stderr")"
    grep -q "^usage: graspsim $name" "$out/cmd_help.txt" || fail "$name $flag: $(cat "$out/cmd_help.txt")"
  done
done

"$exe" --version | grep -q "^graspsim [0-9]" || fail "--version"
echo "ok"
