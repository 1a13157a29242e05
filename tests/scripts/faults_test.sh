#!/usr/bin/env bash
# faults_test.sh CHECK DCGPLAN SOURCE_DIR WORK_DIR: faults during a run (docs/reliability.md).
#   kill-run     kill -9 of `dcgplan run` at random moments, and as soon as its temporary result
#                file appears (while it writes): never a partial file under the final name
#   kill-sweep   kill -9 of a whole scripts/bench.sh sweep at random moments: every result present
#                is complete, and --resume completes the sweep
#   unwritable   an output folder that cannot be written: exit 2 before planning starts
#   disk-full    a full file system (a 64 KiB tmpfs): a clear error, no file left, an older result
#                under the same name kept as it was
# Mounting needs root (or an unprivileged user namespace); when neither works, disk-full and the
# read-only case fail under CI=true and are reported as skipped (77) otherwise.
# FAULTS_TRIALS overrides the number of kill trials (default 24 runs killed at random moments plus
# 24 while writing, and 20 sweeps).
set -euo pipefail
check=$1
shift
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
trials=${FAULTS_TRIALS:-24}
sweep_trials=${FAULTS_TRIALS:-20}
ONE_ARM=$SRC/tests/data/scenarios/one_arm.yaml   # solves in 0.2-1.5 s on one thread
ENCLOSED=$SRC/tests/data/scenarios/enclosed_goal.yaml  # never solves: runs to its time limit
# Runs stopped by a short time limit: the same load, plan and write as any run, in about a second
# even in a sanitizer build, however fast the machine (a result without a trajectory).
SHORT=(run "$ENCLOSED" --threads 1 --seed 1 --time-limit 0.5)

# A missing prerequisite: a failure in CI, a skip elsewhere (never a pass).
missing() {
  if [[ ${CI:-} == true ]]; then fail "$* (CI=true: a test that cannot run fails)"; fi
  skip "$*"
}

# complete FILE: a result file that dcgplan reads (exit 0).
complete() {
  "$DCGPLAN" info "$1" >"$WORK/info.out" 2>"$WORK/info.err" ||
    { cat "$WORK/info.err" >&2; fail "$1 is under its final name but dcgplan info refuses it"; }
}

# kill_sessions SID...: SIGKILL to every process of the sessions led by these PIDs (started with
# setsid): bench.sh, GNU parallel, the job wrappers and each dcgplan, all at once.
kill_sessions() {
  local pids round
  # Again until none is left: a process forked after one listing (GNU parallel forks placeholder
  # `sleep` processes at its start) is not in it and would live on.
  for round in $(seq 20); do
    pids=$(ps -eo pid=,sid=,stat= | awk -v s=" $* " 'index(s, " " $2 " ") && $3 !~ /^Z/ { print $1 }')
    [[ -n $pids ]] || return 0
    kill -KILL $pids 2>/dev/null || true
    sleep 0.05
  done
}

# A random delay in [0, MAX_MS) milliseconds, as seconds for sleep.
random_delay() { awk -v ms="$((RANDOM * 32768 + RANDOM))" -v max="$1" 'BEGIN { printf "%.3f", (ms % max) / 1000 }'; }

# mount_tmpfs DIR OPTIONS: a small tmpfs at DIR, as root; 1 if mounting is impossible here.
MOUNTED=()
cleanup_mounts() {
  local m
  for m in "${MOUNTED[@]}"; do umount "$m" 2>/dev/null || true; done
}
trap cleanup_mounts EXIT
mount_tmpfs() {
  mkdir -p "$1"
  [[ $(id -u) -eq 0 ]] || return 1
  mount -t tmpfs -o "$2" dcgplan-faults "$1" 2>"$WORK/mount.err" || return 1
  MOUNTED+=("$1")
}

case $check in
kill-run)
  out=$WORK/kill-run
  mkdir -p "$out"
  # One run to its end first: the kills are spread over its duration and a little beyond.
  start=$(date +%s%N)
  expect_rc 1 "$DCGPLAN" "${SHORT[@]}" -o "$out/r.h5"
  complete "$out/r.h5"
  window=$((($(date +%s%N) - start) * 11 / 10000000))
  absent=0 whole=0 temps=0 kills=0
  # kill_once early|writing: one run killed after a random delay, or as soon as its temporary
  # file appears (during the write); then what is left must be a complete result or nothing.
  kill_once() {
    rm -rf "$out" && mkdir -p "$out"
    "$DCGPLAN" "${SHORT[@]}" -o "$out/r.h5" >/dev/null 2>&1 &
    pid=$!
    if [[ $1 == early ]]; then
      sleep "$(random_delay "$window")"  # anywhere from loading to after the write
    else
      # Polled with builtins only (no sleep process between two looks): the write is short.
      local deadline=$((SECONDS + 10))
      until compgen -G "$out/.r.h5.tmp-*" >/dev/null; do
        kill -0 "$pid" 2>/dev/null || break
        ((SECONDS < deadline)) || break
      done
    fi
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    kills=$((kills + 1))
    if [[ -e $out/r.h5 ]]; then
      complete "$out/r.h5"
      whole=$((whole + 1))
    else
      absent=$((absent + 1))
    fi
    # A temporary left by a kill while writing has another name (.r.h5.tmp-PID-...) and is
    # never read as a result.
    if compgen -G "$out/.r.h5.tmp-*" >/dev/null; then temps=$((temps + 1)); fi
    leftovers=$(find "$out" -mindepth 1 ! -name r.h5 ! -name '.r.h5.tmp-*' | tr '\n' ' ')
    [[ -z $leftovers ]] || fail "unexpected files after a kill: $leftovers"
  }
  for ((i = 0; i < trials; i++)); do kill_once early; done
  for ((i = 0; i < trials; i++)); do kill_once writing; done
  # The write takes a few milliseconds: on a busy machine the poll may miss it every time, so
  # go on (up to three times as many) until one kill has landed inside it.
  for ((i = 0; i < 3 * trials && temps == 0; i++)); do kill_once writing; done
  echo "kill-run: $kills kills (the first $trials within $window ms, the others once writing began): $absent without a result, $whole with a complete result," \
    "$temps killed while writing (a temporary left, never under the final name)"
  ((temps > 0)) || fail "no kill happened while the result was written: the write path was not tested"
  ;;

kill-sweep)
  need_parallel
  run=$WORK/sweep
  # --no-speed: the kills are to land in the jobs, not in bench_control's measurement of the machine.
  args=(--scenarios "$ONE_ARM" --seeds 1-2 --threads 1 --jobs 2 --time-limit 0.5 --no-speed --out "$run")
  # One sweep to its end first: how long it takes is the window the kills are spread over.
  start=$(date +%s%N)
  expect_rc 0 "$BENCH" "${args[@]}"
  window=$((($(date +%s%N) - start) / 1000000))
  results=0 before=0
  for ((i = 0; i < sweep_trials; i++)); do
    rm -rf "$run"
    setsid "$BENCH" "${args[@]}" >"$WORK/sweep.out" 2>&1 &
    sid=$!
    # Until setsid() has run in the child (a few ms), the sweep is still in our session.
    for _ in $(seq 100); do
      [[ $(ps -o sid= -p "$sid" | tr -d ' ') == "$sid" ]] && break
      kill -0 "$sid" 2>/dev/null || break
      sleep 0.01
    done
    if kill -0 "$sid" 2>/dev/null; then
      [[ $(ps -o sid= -p "$sid" | tr -d ' ') == "$sid" ]] || fail "setsid did not make the sweep a session of its own"
    fi
    sleep "$(random_delay "$window")"
    kill_sessions "$sid"
    wait "$sid" 2>/dev/null || true
    # Nothing of the sweep may live on (an orphaned job would race with --resume).
    # (Zombies do not count: killed processes the container's init has not reaped yet.)
    alive() { ps -eo sid=,stat= | awk -v s="$sid" '$1 == s && $2 !~ /^Z/'; }
    for _ in $(seq 50); do
      [[ -z $(alive) ]] && break
      sleep 0.1
    done
    [[ -z $(alive) ]] || fail "processes of the killed sweep are still running: $(ps -eo pid=,sid=,stat=,args= | awk -v s="$sid" '$2 == s')"
    for f in "$run"/*.h5; do
      [[ -e $f ]] || continue
      complete "$f"
      results=$((results + 1))
    done
    [[ ! -e $run/summary.csv ]] || [[ $(head -1 "$run/summary.csv") == scenario,* ]] || fail "a partial summary.csv"
    [[ -e $run/summary.csv ]] && before=$((before + 1))
    expect_rc 0 "$BENCH" "${args[@]}" --resume
    grep -q "2 results collected into" "$WORK/last.out" || { cat "$WORK/last.out" >&2; fail "--resume did not complete the sweep"; }
    [[ $(wc -l <"$run/summary.csv") -eq 3 ]] || fail "summary.csv has not 2 rows after --resume"
    for j in one_arm-t1-s1 one_arm-t1-s2; do complete "$run/$j.h5"; done
    ! compgen -G "$run/.*.tmp*" >/dev/null || fail "--resume left temporaries: $(ls -A "$run" | grep tmp | tr '\n' ' ')"
  done
  echo "kill-sweep: $sweep_trials sweeps (of $window ms) killed at random moments ($results complete results found" \
    "after the kills, $before with a summary already), every one completed by --resume"
  ;;

unwritable)
  # expect_refused OUT: dcgplan run refuses OUT with exit 2, fast, before the planner starts (the
  # scenario never solves: a planning run would take its whole 30 s).
  expect_refused() {
    local start=$SECONDS
    expect_rc 2 "$DCGPLAN" run "$ENCLOSED" --threads 1 --time-limit 30 -o "$1"
    ((SECONDS - start < 15)) || fail "-o $1: refused only after $((SECONDS - start)) s"
    grep -q "cannot write result file" "$WORK/last.err" || { cat "$WORK/last.err" >&2; fail "-o $1: no clear message"; }
    ! grep -q "planning enclosed_goal with" "$WORK/last.err" || fail "-o $1: planning started"
    [[ ! -f $1 ]] || fail "-o $1: a file was written"
  }
  printf 'a regular file\n' >"$WORK/file"
  expect_refused "$WORK/file/out.h5"                   # the "folder" is a regular file
  grep -qF "$WORK/file/out.h5" "$WORK/last.err" || fail "the message does not name the file"
  expect_refused "$WORK/no/such/folder/out.h5"
  mkdir -p "$WORK/taken.h5"
  expect_refused "$WORK/taken.h5"                      # the output name is a folder
  [[ -z $(ls -A "$WORK/taken.h5") ]] || fail "something was written into the folder taken.h5"
  long=$(printf 'x%.0s' {1..250})
  expect_refused "$WORK/$long.h5"                      # a name the file system cannot hold (with the temporary's additions)
  grep -q "its name has 253 characters" "$WORK/last.err" || { cat "$WORK/last.err" >&2; fail "too long a name: no message saying so"; }
  # A scenario named so long that NAME.h5 could not be written: refused when it is read.
  sed "s/^name: enclosed_goal/name: $long/" "$ENCLOSED" >"$WORK/long_name.yaml"
  expect_rc 2 "$DCGPLAN" run "$WORK/long_name.yaml" --threads 1 --time-limit 30
  grep -q "long_name.yaml:3:7: name: " "$WORK/last.err" || { cat "$WORK/last.err" >&2; fail "a scenario name of 250 characters accepted"; }
  if [[ $(id -u) -ne 0 ]]; then
    mkdir -p "$WORK/locked" && chmod 555 "$WORK/locked"
    expect_refused "$WORK/locked/out.h5"
    chmod 755 "$WORK/locked"
    echo "unwritable: a folder without write permission refused"
  else
    echo "unwritable: running as root, which ignores permissions: a read-only file system instead"
  fi
  if mount_tmpfs "$WORK/ro" ro,size=64k; then
    expect_refused "$WORK/ro/out.h5"
    grep -q "not writable" "$WORK/last.err" || fail "read-only: the message does not say 'not writable'"
    echo "unwritable: a read-only file system refused"
  else
    missing "cannot mount a read-only tmpfs (needs root): $(cat "$WORK/mount.err" 2>/dev/null)"
  fi
  echo "unwritable: every unwritable output refused with exit 2 before planning"
  ;;

disk-full)
  full=$WORK/full
  mount_tmpfs "$full" size=64k || missing "cannot mount a 64 KiB tmpfs (needs root): $(cat "$WORK/mount.err" 2>/dev/null)"
  # An older result fits and must survive; a second one does not fit next to it (the old file is
  # only replaced once the new one is complete).
  expect_rc 1 "$DCGPLAN" "${SHORT[@]}" -o "$full/out.h5"
  complete "$full/out.h5"
  old=$(md5sum <"$full/out.h5")
  # Whatever the first result's size (it depends on how far 0.5 s got), fill what is left.
  head -c 1M /dev/zero >"$full/filler" 2>/dev/null || true
  rc=0
  "$DCGPLAN" "${SHORT[@]}" -o "$full/out.h5" >"$WORK/last.out" 2>"$WORK/last.err" || rc=$?
  [[ $rc -ne 0 ]] || fail "disk full: dcgplan run exited 0"
  [[ $rc -ne 1 ]] || grep -q "cannot write" "$WORK/last.err" || fail "disk full: exit 1 without an error"
  grep -q "cannot write" "$WORK/last.err" || { cat "$WORK/last.err" >&2; fail "disk full: no clear error (exit $rc)"; }
  grep -qi "no space left on device" "$WORK/last.err" || { cat "$WORK/last.err" >&2; fail "disk full: the error does not say the disk is full"; }
  [[ $(md5sum <"$full/out.h5") == "$old" ]] || fail "disk full: the older result was changed"
  [[ $(ls -A "$full" | grep -vx filler) == out.h5 ]] || fail "disk full: files left behind: $(ls -A "$full")"
  rm -f "$(sed -n 's/.*the result was written to \(.*\) instead$/\1/p' "$WORK/last.err")"  # kept elsewhere: checked below
  # Without an older file, the disk filled by something else: nothing at all is left.
  rm "$full/out.h5" "$full/filler"
  head -c 1M /dev/zero >"$full/filler" 2>/dev/null || true
  rc2=0
  "$DCGPLAN" "${SHORT[@]}" -o "$full/new.h5" >"$WORK/last.out" 2>"$WORK/last.err" || rc2=$?
  [[ $rc2 -eq $rc ]] || { cat "$WORK/last.err" >&2; fail "disk full: exit codes $rc and $rc2 differ"; }
  [[ $(ls -A "$full") == filler ]] || fail "disk full: files left behind: $(ls -A "$full")"
  # ... and the plan is not lost: written under a fallback name elsewhere, and the log says where.
  kept=$(sed -n 's/.*the result was written to \(.*\) instead$/\1/p' "$WORK/last.err")
  [[ -n $kept && -f $kept && $kept != "$full"/* ]] || { cat "$WORK/last.err" >&2; fail "disk full: the result was not kept elsewhere"; }
  complete "$kept"
  rm -f "$kept"
  echo "disk-full: exit $rc, '$(grep -m1 "cannot write" "$WORK/last.err" | sed 's/^\[[^]]*\] //')', nothing partial left, the result kept elsewhere"
  ;;

*) fail "unknown check $check" ;;
esac
echo "PASS"
