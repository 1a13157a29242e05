#!/usr/bin/env bash
# bench.sh --slurm: the job-array script has the expected array range, resources and exactly the
# expected dcgplan command lines (checked word by word, run folder with a space in its name); an
# array task run by hand produces its result and --collect collects it; --resume leaves jobs with a
# result out of the array; --submit calls sbatch for the array and a dependent collect job.
# Slurm itself is not needed (sbatch is a stand-in that records its arguments).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
B1=$SRC/scenarios/benchmark1.yaml
B2=$SRC/scenarios/benchmark2.yaml
run="$WORK/slurm run"

expect_rc 0 "$BENCH" --slurm --scenarios "$B1 $B2" --seeds 3-5 --strategies "informed uniform" \
  --threads 2 --time-limit 1 --out "$run" -- --targets uniform
script=$run/slurm.sh
[[ -x $script ]] || fail "no executable $script"
grep -q "sbatch $run/slurm.sh" "$WORK/last.out" || fail "no hint how to submit"
grep -q -- "--collect $run" "$WORK/last.out" || fail "no hint how to collect"
grep -qx '#SBATCH --array=1-12' "$script" || fail "array range is not 1-12"
grep -qx '#SBATCH --cpus-per-task=2' "$script" || fail "cpus-per-task is not 2"
grep -qx '#SBATCH --ntasks=1' "$script" || fail "ntasks is not 1"
grep -qxF "#SBATCH --output=\"$run/slurm-%A_%a.out\"" "$script" || fail "no output pattern in the run folder"
grep -qE '^#SBATCH --time=[0-9]+$' "$script" || fail "no time limit"
bash -n "$script" || fail "slurm.sh is not valid bash"

# The expected jobs, in order: scenario, strategy, seed.
expected=()
for scen in "$B1" "$B2"; do
  for strategy in informed uniform; do
    for seed in 3 4 5; do
      name=$(basename "$scen" .yaml)-$strategy-t2-s$seed
      expected+=("$name|$run/run-job.sh|$name|$DCGPLAN|run|$scen|-o|$run/$name.h5|--seed|$seed|--threads|2|--time-limit|1|--strategy|$strategy|--targets|uniform")
    done
  done
done
# The array tasks: "  I) exec COMMAND ;;", split into words the way bash does.
n=0
while IFS= read -r line; do
  [[ $line =~ ^\ \ ([0-9]+)\)\ exec\ (.*)\ \;\;$ ]] || continue
  index=${BASH_REMATCH[1]}
  eval "words=(${BASH_REMATCH[2]})"
  [[ $index -eq $((n + 1)) ]] || fail "array task $index out of order"
  name=${expected[n]%%|*}
  got="$name|$(IFS='|'; echo "${words[*]}")"
  [[ $got == "${expected[n]}" ]] || fail "task $index: $got, expected ${expected[n]}"
  n=$((n + 1))
done <"$script"
[[ $n -eq 12 ]] || fail "$n array tasks, expected 12"
# jobs.txt has the same commands.
[[ $(wc -l <"$run/jobs.txt") -eq 12 ]] || fail "jobs.txt has not 12 lines"
diff <(sed -n 's/^  [0-9]*) exec \(.*\) ;;$/\1/p' "$script") "$run/jobs.txt" >/dev/null ||
  fail "slurm.sh and jobs.txt differ"
[[ ! -e $run/summary.csv ]] || fail "--slurm collected before anything ran"

# Run array task 1 by hand as Slurm would; other task ids are refused.
first=benchmark1-informed-t2-s3
expect_rc 2 env SLURM_ARRAY_TASK_ID=13 bash "$script"
expect_rc 0 env SLURM_ARRAY_TASK_ID=1 bash "$script"
[[ -f $run/$first.h5 && -f $run/$first.log ]] || fail "task 1 left no result and log"
[[ $(cat "$run/$first.rc") =~ ^[01]$ ]] || fail "task 1: dcgplan exit code $(cat "$run/$first.rc")"
grep -q "benchmark1" "$run/$first.log" || fail "task 1: dcgplan's log is not in $first.log"

# Collect what is there: one row, 11 jobs without a result (exit 1).
need_info_csv
expect_rc 1 "$BENCH" --collect "$run"
[[ $(wc -l <"$run/summary.csv") -eq 2 ]] || fail "summary.csv has not one row"
grep -q ",informed,$first,[01],dcg,,$" "$run/summary.csv" || fail "the row lacks strategy, job, exit code, planner (and a machine speed: none with --slurm)"

# --resume: the array holds only the 11 jobs without a result.
expect_rc 0 "$BENCH" --slurm --resume --scenarios "$B1 $B2" --seeds 3-5 \
  --strategies "informed uniform" --threads 2 --time-limit 1 --out "$run" -- --targets uniform
grep -q "12 jobs, 1 already have a result, 11 to run" "$WORK/last.out" || fail "resume count"
grep -qx '#SBATCH --array=1-11' "$script" || fail "resumed array range is not 1-11"
! grep -q "exec .*$first " "$script" || fail "the job with a result is in the resumed array"
[[ $(wc -l <"$run/jobs.txt") -eq 12 ]] || fail "jobs.txt lost jobs on resume"

# --submit with a stand-in sbatch.
mkdir -p "$WORK/bin"
cat >"$WORK/bin/sbatch" <<'SB'
#!/usr/bin/env bash
n=$(($(cat "$SBATCH_LOG.n" 2>/dev/null || echo 0) + 1))
echo "$n" >"$SBATCH_LOG.n"
printf '%s\n' "$@" >"$SBATCH_LOG.$n"
echo "$((4241 + n))"
SB
chmod +x "$WORK/bin/sbatch"
export SBATCH_LOG=$WORK/sbatch
PATH=$WORK/bin:$PATH expect_rc 0 "$BENCH" --slurm --submit --sbatch-args "--partition=short" \
  --scenarios "$B1" --seeds 1-2 --time-limit 1 --out "$WORK/submitted"
[[ $(cat "$SBATCH_LOG.n") -eq 2 ]] || fail "sbatch not called twice"
grep -qx -- "--partition=short" "$SBATCH_LOG.1" || fail "--sbatch-args not passed to the array"
grep -qx -- "$WORK/submitted/slurm.sh" "$SBATCH_LOG.1" || fail "slurm.sh not submitted"
grep -qx -- "--dependency=afterany:4242" "$SBATCH_LOG.2" || fail "collect job does not depend on the array"
grep -q -- "--collect $WORK/submitted" "$SBATCH_LOG.2" || fail "second job does not collect"
grep -q "submitted job array 4242" "$WORK/last.out" || fail "array id not reported"
echo "PASS"
