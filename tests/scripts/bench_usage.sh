#!/usr/bin/env bash
# bench.sh: --help documents every option; bad options, seeds, thread counts, strategies and
# scenarios are refused with exit 2 before anything runs; an existing run folder is refused
# without --resume; the default run folder is results/<date>-<label>; without $DCGPLAN the
# dcgplan on PATH is used.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
B1=$SRC/scenarios/benchmark1.yaml

expect_rc 0 "$BENCH" --help
for opt in --scenarios --seeds --strategies --threads --jobs --time-limit --label --out --resume \
  --slurm --submit --collect --help '-- FLAGS'; do
  grep -q -e "$opt" "$WORK/last.out" || fail "--help does not document $opt"
done

expect_rc 2 "$BENCH" --bogus
grep -q "unknown option '--bogus'" "$WORK/last.err" || fail "no message for an unknown option"
expect_rc 2 "$BENCH" --seeds
grep -q -- "--seeds needs a value" "$WORK/last.err" || fail "no message for a missing value"
for args in "--seeds 5-3" "--seeds x" "--threads 0" "--threads two" "--jobs 0" \
  "--strategies best" "--time-limit soon" "--submit" "--label a/b"; do
  # shellcheck disable=SC2086 # split on purpose
  expect_rc 2 "$BENCH" --scenarios "$B1" --out "$WORK/never" $args
done
expect_rc 2 "$BENCH" --scenarios "$B1" --out "$WORK/never" -- --seed 3
grep -q "the sweep sets --seed itself" "$WORK/last.err" || fail "-- --seed not refused"
expect_rc 2 "$BENCH" --scenarios "$B1" --strategies uniform --out "$WORK/never" -- --strategy informed
expect_rc 2 "$BENCH" --scenarios "$WORK/missing.yaml" --out "$WORK/never"
grep -q "no scenario file" "$WORK/last.err" || fail "no message for a missing scenario"
printf 'name: broken\nrobots: 3\n' >"$WORK/broken.yaml"
expect_rc 2 "$BENCH" --scenarios "$B1 $WORK/broken.yaml" --out "$WORK/never"
grep -q "broken.yaml" "$WORK/last.err" || fail "the scenario diagnostics are not shown"
[[ ! -e $WORK/never ]] || fail "a refused sweep created its run folder"

# An existing run folder (with a space in its name) is refused without --resume, untouched.
mkdir "$WORK/old run"
echo keep >"$WORK/old run/marker"
expect_rc 2 "$BENCH" --scenarios "$B1" --seeds 1 --out "$WORK/old run" --dry-run
grep -q "already exists: use --resume" "$WORK/last.err" || fail "no clear message for an existing folder"
[[ $(ls "$WORK/old run") == marker ]] || fail "the refused run folder was modified"
# With --resume it is used (dry run: the job list, nothing runs).
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1 --out "$WORK/old run" --resume --dry-run
[[ -f "$WORK/old run/jobs.tsv" ]] || fail "--resume --dry-run wrote no jobs.tsv"
[[ $(grep -c -- "--seed 1 --threads 1" "$WORK/last.out") -eq 1 ]] || fail "dry run does not print the job"

# The default run folder: results/<date>-<label> in the current folder.
(cd "$WORK" && expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 2-3 --label tiny --dry-run)
run=$WORK/results/$(date +%Y-%m-%d)-tiny
[[ -f $run/jobs.tsv ]] || fail "no default run folder $run"
[[ $(wc -l <"$run/jobs.tsv") -eq 3 ]] || fail "jobs.tsv of 2 jobs has not 3 lines"
(cd "$WORK" && expect_rc 2 "$BENCH" --scenarios "$B1" --seeds 2-3 --label tiny --dry-run)
# Without $DCGPLAN, the dcgplan on PATH is used.
mkdir -p "$WORK/bin"
printf '#!/bin/sh\nexec %q "$@"\n' "$DCGPLAN" >"$WORK/bin/dcgplan"
chmod +x "$WORK/bin/dcgplan"
(unset DCGPLAN; PATH=$WORK/bin:$PATH expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1 --out "$WORK/on-path" --dry-run)
grep -qF " $WORK/bin/dcgplan run " "$WORK/on-path/jobs.txt" || fail "the dcgplan on PATH is not used"
echo "PASS"
