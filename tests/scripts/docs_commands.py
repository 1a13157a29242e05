#!/usr/bin/python3
"""docs_commands.py SOURCE_DIR ROOT: runs the commands that README.md and docs/*.md show a user,
in ROOT (a folder laid out like the source tree, with the build's program at build/app/dcgplan and
the Python module in build/python), so that a changed doc is tested as it is.

What is run, file by file in order (README.md, then docs/*.md by name), in one folder (a later
command may use what an earlier one wrote, as a reader following the docs would):
- ```sh, ```bash and ```console blocks: their lines starting with "$ " when they have any (the
  rest is output), else every line (comments and blank lines left out, "\\" continues a line);
  a command made of parts joined by " && " runs part by part, so that an excluded part (an
  install) does not hide the others;
- lines starting with "$ " in blocks without a language (examples with their output);
- ```python blocks, each as one program.
Every command must exit 0, or with the code EXPECTED_EXIT gives it; a command of EXACT_OUTPUT must
print exactly the lines the docs show after it. A command that cannot run in
a test is in EXCLUDED with the reason; an exclusion that matches nothing in the docs fails the
test, so the list stays honest.
"""
import os
import pathlib
import re
import subprocess
import sys
import time

# (pattern of the command, reason)
EXCLUDED = [
    (r"^scripts/install-deps\.sh", "installs Debian packages (root, network)"),
    (r"^scripts/build\.sh", "builds the source tree; this test runs on that build"),
    (r"^scripts/test\.sh", "the whole test suite (about 25 minutes), of which this test is a part"),
    (r"^cmake -S \. -B build", "configures the source tree's build; this test runs on that build"),
    (r"^cmake --build build", "builds the source tree; this test runs on that build"),
    (r"^ctest --test-dir build", "the whole test suite, of which this test is a part"),
    (r"^scripts/bench\.sh --seeds 1-10 --threads 2 --time-limit 60 --label paper$",
     "50 runs of up to 60 s; the small sweep of the same page runs the same script"),
    (r"^scripts/report\.py results/2026-12-12-paper$", "the report of the 50-run sweep above, on the day it ran"),
    (r"^scripts/bench\.sh --seeds 1-3 --threads 2 --jobs 1 --time-limit 30 --label docs$",
     "the 15 runs behind the page's table (about a minute on two cores); the small sweep runs the same script"),
    (r"^scripts/report\.py results/<date>-docs", "the report of that sweep, named by its date"),
    (r"^scripts/bench\.sh --slurm --seeds 1-100 ",
     "writes the job array of 500 runs (about a minute of bash); scripts:bench_slurm checks such an array"),
    (r"^sbatch ", "submits to a Slurm cluster (scripts:slurm_roundtrip submits to a real one)"),
    (r"^scripts/execution_stretch\.py results/execution-1001$",
     "the larger differences of docs/execution.md on the plans of the sweep above (about 6 minutes on two cores)"),
    (r"^scripts/execution_sweep\.sh --seeds 1001-1010 ",
     "the measurement behind docs/execution.md: 50 plans executed 300 times each (about 3 minutes on two cores); "
     "scripts:bench_sweep runs bench.sh --execute, which it uses"),
    (r"^scripts/bench\.sh --collect results/2026-12-12-big$",
     "collects a Slurm array's results once it has run (scripts:slurm_roundtrip does)"),
]
# Commands the docs show failing, with the exit code they document.
EXPECTED_EXIT = {
    "dcgplan validate tests/data/invalid/several-errors.yaml": 2,
}
# "$ " commands whose output the docs show exactly (the others show timings or elide with "..."):
# the lines shown must be the lines printed (stdout, then stderr).
EXACT_OUTPUT = {
    "dcgplan validate tests/data/invalid/several-errors.yaml",
}
TIMEOUT_S = 300

FENCE = re.compile(r"^```\s*([\w+-]*)")


def blocks(path):
    """(language, first line number, lines) of every fenced block of a Markdown file."""
    language, start, lines = None, 0, []
    for number, line in enumerate(path.read_text().splitlines(), 1):
        fence = FENCE.match(line)
        if fence and language is None:
            language, start, lines = fence.group(1).lower(), number + 1, []
        elif line.startswith("```") and language is not None:
            yield language, start, lines
            language = None
        elif language is not None:
            lines.append((number, line))


def prompted_commands(lines):
    """(line number, command, the output lines shown after it) of the "$ " lines of a block."""
    found = []
    for n, line in lines:
        if line.startswith("$ "):
            found.append((n, line[2:], []))
        elif found:
            found[-1][2].append(line)
    return found


def commands(path):
    """(line number, kind, text, shown output or None) of every command a user is shown to run."""
    for language, start, lines in blocks(path):
        if language == "python":
            yield start, "python", "\n".join(line for _, line in lines) + "\n", None
            continue
        prompted = prompted_commands(lines)
        if prompted or language not in ("sh", "bash", "console", "shell"):
            for n, command, shown in prompted:
                for part in command.split(" && "):
                    yield n, "sh", part.strip(), shown
            continue
        chosen, pending = [], None
        for n, line in lines:
            if pending is not None:
                pending = (pending[0], pending[1] + " " + line.strip())
            elif line.strip() and not line.lstrip().startswith("#"):
                pending = (n, line.strip())
            else:
                continue
            if pending[1].endswith("\\"):
                pending = (pending[0], pending[1][:-1].rstrip())
            else:
                chosen.append(pending)
                pending = None
        for n, command in chosen:
            for part in command.split(" && "):
                yield n, "sh", part.strip(), None


def exclusion(command):
    for index, (pattern, reason) in enumerate(EXCLUDED):
        if re.search(pattern, command):
            return index, reason
    return None, None


def main():
    source, root = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    docs = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    used_exclusions, used_outputs, failures, ran = set(), set(), [], 0
    started = time.monotonic()
    for doc in docs:
        where = doc.relative_to(source)
        for number, kind, text, shown_output in commands(doc):
            label = f"{where}:{number}"
            if kind == "sh":
                index, reason = exclusion(text)
                if index is not None:
                    used_exclusions.add(index)
                    print(f"excluded {label}: {text}  ({reason})", flush=True)
                    continue
                argv = ["bash", "-o", "pipefail", "-c", text]
                shown = text
            else:
                program = root / f"doc-block-{where.stem}-{number}.py"
                program.write_text(text)
                argv = ["/usr/bin/python3", str(program)]
                shown = f"python block ({len(text.splitlines())} lines)"
            command = re.sub(r"^build/app/", "", text)
            want = EXPECTED_EXIT.get(command, 0) if kind == "sh" else 0
            t0 = time.monotonic()
            try:
                run = subprocess.run(argv, cwd=root, capture_output=True, text=True, timeout=TIMEOUT_S)
                code, out, err = run.returncode, run.stdout, run.stderr
            except subprocess.TimeoutExpired as e:
                code, out, err = f"timeout after {TIMEOUT_S} s", str(e.stdout or ""), str(e.stderr or "")
            ran += 1
            print(f"ran {label} in {time.monotonic() - t0:.1f} s, exit {code}: {shown}", flush=True)
            if code != want:
                failures.append(label)
                print(f"FAIL {label}: exit {code}, expected {want}: {text}\n--- stdout\n{out[-3000:]}\n--- stderr\n{err[-3000:]}",
                      file=sys.stderr, flush=True)
            elif kind == "sh" and command in EXACT_OUTPUT:
                used_outputs.add(command)
                printed = (out + err).splitlines()
                if printed != shown_output:
                    failures.append(label)
                    print(f"FAIL {label}: the docs show\n" + "\n".join(shown_output or []) + "\n--- it printed\n" +
                          "\n".join(printed), file=sys.stderr, flush=True)
    stale = [EXCLUDED[i][0] for i in range(len(EXCLUDED)) if i not in used_exclusions]
    stale += sorted(EXACT_OUTPUT - used_outputs)
    for pattern in stale:
        print(f"FAIL: {pattern!r} (EXCLUDED or EXACT_OUTPUT) matches no command of the docs any more: remove it",
              file=sys.stderr)
    print(f"docs: {ran} commands and programs run, {len(used_exclusions)} excluded, {len(failures)} failed, "
          f"{time.monotonic() - started:.0f} s")
    if ran == 0:
        print("FAIL: no command found in the docs", file=sys.stderr)
    return 1 if failures or stale or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
