# Tests of the benchmarking workflow (scripts/bench.sh, scripts/report.py, scripts/plot_result.py):
# shell scripts run against the built dcgplan. They need bash, GNU parallel and /usr/bin/python3
# with numpy, h5py and matplotlib (scripts/install-deps.sh); a test whose tools are missing is
# reported as skipped (exit 77).
set(DCGPLAN_SCRIPT_TESTS
  bench_usage        # --help, option errors, refusing an existing run folder
  bench_slurm        # the Slurm job-array script: array range, command lines, a task run locally, --submit
  bench_sweep        # a real 2 x 2 sweep: summary.csv, logs, table against the CSV, plots, --resume
  report_synthetic   # table statistics and plots on hand-made CSV rows and result files
  determinism        # one thread, one seed, two runs: the same result file (h5py, all datasets)
  torque_sweep       # scripts/torque_sweep.sh: with and without torque limits, torques.csv, verify, resume
  dynamics_tables    # the measured tables of docs/dynamics.md against the scripts run on their CSV rows
  perfdoc            # docs/performance.md's tables regenerated from docs/performance/*.csv; an edited number fails
  departures         # scripts/departures.sh: --paper and one switch per variant, merged rows, their table
  slurm_roundtrip)   # a real single-node Slurm started here: --slurm --submit, then the same jobs locally

foreach(test IN LISTS DCGPLAN_SCRIPT_TESTS)
  add_test(NAME scripts:${test}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh
            $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${test})
  set_tests_properties(scripts:${test} PROPERTIES
    TIMEOUT 180 SKIP_RETURN_CODE 77 LABELS scripts)
endforeach()
# Two jobs in parallel, one planner thread each; with the benchmarks built, bench_control measures
# the machine's speed before and after the jobs (without them, the sweep says it has no speed).
set_tests_properties(scripts:bench_sweep PROPERTIES PROCESSORS 2)
if(DCGPLAN_BUILD_BENCHMARKS)
  set_tests_properties(scripts:bench_sweep PROPERTIES ENVIRONMENT BENCH_CONTROL=$<TARGET_FILE:bench_control>)
else()
  set_tests_properties(scripts:bench_sweep PROPERTIES ENVIRONMENT BENCH_CONTROL=/nonexistent/bench_control)
endif()
# The node offers both cores to the array; the local run has two jobs at a time.
set_tests_properties(scripts:slurm_roundtrip PROPERTIES PROCESSORS 2 TIMEOUT 400)

# docs/architecture.md's module table names exactly the modules each module links in CMake.
add_test(NAME scripts:architecture_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture_table.py ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts:architecture_table PROPERTIES LABELS scripts)

# Every C++ file as .clang-format has it (the files that are not are listed, with the fix).
add_test(NAME scripts:format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts:format PROPERTIES LABELS scripts SKIP_RETURN_CODE 77)

# The commands of README.md and docs/*.md as a user runs them (the Python module's examples too).
if(DCGPLAN_BUILD_PYTHON)
  add_test(NAME scripts:docs_commands
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands.sh
            $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_commands ${DCGPLAN_PYTHON_MODULE_DIR})
  set_tests_properties(scripts:docs_commands PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77 LABELS scripts PROCESSORS 2)
endif()

# Faults during a run (tests/scripts/faults_test.sh): kill -9 of runs and sweeps, unwritable
# output, a full disk. disk-full and the read-only case mount a tmpfs (root); without it they fail
# under CI=true and are skipped otherwise.
foreach(check kill-run kill-sweep unwritable disk-full)
  add_test(NAME faults:${check}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh ${check}
            $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faults-${check})
  set_tests_properties(faults:${check} PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77 LABELS faults)
endforeach()
# Two jobs in parallel in each killed sweep.
set_tests_properties(faults:kill-sweep PROPERTIES PROCESSORS 2)

# cmake --install into a fresh prefix, and a find_package(dcgplan) project built against it.
add_test(NAME install:consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install ${PROJECT_BINARY_DIR})
set_tests_properties(install:consumer PROPERTIES TIMEOUT 400 LABELS install)

# dcgplan view and export end to end: pages in headless Chromium, the .glb through the Khronos
# glTF validator, the CSV against /trajectory (tests/scripts/viewer_browser.sh). Chromium, the
# validator (npm, into .tools/) and Pillow come from scripts/install-deps.sh; without them the test
# fails under CI=true and is skipped otherwise.
add_test(NAME viewer:browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser.sh
          $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
set_tests_properties(viewer:browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS viewer PROCESSORS 2)
if(DCGPLAN_HAVE_ROBOTS)  # the two Pandas' page, told apart by their tints
  set_tests_properties(viewer:browser PROPERTIES ENVIRONMENT "DCGPLAN_ROBOTS_DIR=${DCGPLAN_ROBOTS_DIR}")
endif()
