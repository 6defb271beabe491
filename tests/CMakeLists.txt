# ctest suite: unit tests of the SPH pieces, physics checks at coarse resolution, and the
# command-line program's handling of bad input. Long validations are scripts (docs/validation/).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sph_unit_tests
  sph/test_kernels.cc
  sph/test_equation_of_state.cc
  sph/test_neighbour_search.cc
  sph/test_motion.cc
  sph/test_thread_balance.cc
  sph/test_probes.cc)
target_link_libraries(sph_unit_tests PRIVATE hyflume_sph GTest::gtest_main hyflume_fast_flags)
# Two threads here whatever scripts/test.sh sets: the unit tests (neighbour search against brute
# force, kernels) must see the parallel loops; they are short, so oversubscription does not matter.
gtest_discover_tests(sph_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ENVIRONMENT "OMP_NUM_THREADS=2")
# The neighbour search, the hydrostatic tank and the conservation checks once more with the
# portable (non-AVX-512) SPH library, whose candidate filter and neighbour-record copy a build with
# HYFLUME_NATIVE=OFF or another CPU uses.
add_executable(sph_unit_tests_portable sph/test_neighbour_search.cc sph/test_hydrostatic.cc
               sph/test_conservation.cc)
target_compile_options(sph_unit_tests_portable PRIVATE -mno-avx512f -Wall -Wextra)
target_link_libraries(sph_unit_tests_portable PRIVATE hyflume_sph_portable GTest::gtest_main)
gtest_discover_tests(sph_unit_tests_portable TEST_PREFIX "portable." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "portable" ENVIRONMENT "OMP_NUM_THREADS=2")

# Physics checks at coarse resolution against analytic references and conservation laws.
add_executable(sph_physics_tests sph/test_hydrostatic.cc sph/test_conservation.cc sph/test_moving_walls.cc
               sph/test_shifting.cc sph/test_checkpoint.cc)
target_link_libraries(sph_physics_tests PRIVATE hyflume_sph GTest::gtest_main hyflume_fast_flags)
gtest_discover_tests(sph_physics_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "physics")

add_subdirectory(waves)
add_subdirectory(fnpt)

# Bad input: each case file under cli/bad_input is refused with exit code 2 and a message that
# names the offending entry (tests/cli/bad_input_cases.txt: file|text the message must contain).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_cases.txt HYFLUME_BAD_CASES)
# A new line in the list re-runs CMake, so the new case becomes a test without a fresh build tree.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_cases.txt)
foreach(line IN LISTS HYFLUME_BAD_CASES)
  # name|text: split at the first '|' only (the text may hold ';' and '|').
  string(FIND "${line}" "|" bar)
  string(SUBSTRING "${line}" 0 ${bar} name)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${line}" ${after} -1 expected)
  foreach(mode check run)
    add_test(NAME cli.refuses.${mode}.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "${expected}"
                     ${mode} ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input/${name}.prm)
    set_tests_properties(cli.refuses.${mode}.${name} PROPERTIES LABELS "cli")
  endforeach()
endforeach()
set(GOOD_CASE ${CMAKE_CURRENT_SOURCE_DIR}/../cases/hydrostatic.prm)
add_test(NAME cli.refuses.set_unknown_entry
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "SPH/Particle spacingg"
                 run ${GOOD_CASE} --set "SPH/Particle spacingg=0.1")
add_test(NAME cli.refuses.set_bad_value
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "SPH/Kernel"
                 run ${GOOD_CASE} --set "SPH/Kernel=spline")
add_test(NAME cli.refuses.missing_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "no_such_case.prm"
                 run no_such_case.prm)
add_test(NAME cli.refuses.bad_threads
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "--threads"
                 run ${GOOD_CASE} --threads 0)
# A misspelt bundled case name: the nearest bundled name; the solver cannot be switched by --set;
# a value from --set that the checks refuse says it came from --set.
add_test(NAME cli.refuses.misspelt_bundled_case
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "did you mean 'dambreak_zhou'"
                 check dambrek_zhou)
add_test(NAME cli.refuses.set_of_the_solver
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "Case/Solver"
                 check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_flume_regular.prm --set "Case/Solver=sph")
add_test(NAME cli.refuses.set_value_named_as_from_set
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume>
                 "(the value comes from --set 'SPH/Particle spacing=10')"
                 check ${GOOD_CASE} --set "SPH/Particle spacing=10")
set_tests_properties(cli.refuses.set_unknown_entry cli.refuses.set_bad_value cli.refuses.missing_file
                     cli.refuses.bad_threads cli.refuses.misspelt_bundled_case cli.refuses.set_of_the_solver
                     cli.refuses.set_value_named_as_from_set PROPERTIES LABELS "cli")
# Values that pass their entry's pattern but would hang, exhaust the memory, double the water,
# write garbage columns or fail inside a generator: refused by `check` (and so by `run`), naming
# the entry. hyflume_refuses(NAME TEXT ARGS...) adds cli.refuses.NAME.
function(hyflume_refuses name expected)
  add_test(NAME cli.refuses.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refused.sh $<TARGET_FILE:hyflume> "${expected}" ${ARGN})
  set_tests_properties(cli.refuses.${name} PROPERTIES LABELS "cli")
endfunction()
set(FLUME_CASE ${CMAKE_CURRENT_SOURCE_DIR}/../cases/wave_flume_regular.prm)
hyflume_refuses(probe_interval_too_small "entry 'Time/Probe interval' is 1e-20 s" check ${GOOD_CASE} --set "Time/Probe interval=1e-20")
hyflume_refuses(end_time_too_small "entry 'Time/End time' is 1e-100 s" check ${GOOD_CASE} --set "Time/End time=1e-100")
hyflume_refuses(zero_maximum_time_step "SPH/Time stepping/Maximum time step" check ${GOOD_CASE}
                --set "SPH/Time stepping/Maximum time step=0")
hyflume_refuses(particles_beyond_memory "GiB; this machine has" run ${GOOD_CASE} --set "SPH/Particle spacing=1e-5")
hyflume_refuses(run_up_outside_tank "entry 'Probes/Run-up' puts gauge 'r'" check ${GOOD_CASE} --set "Probes/Run-up=r: 7")
hyflume_refuses(force_of_zero_length "gives segment 'f' zero length" check ${GOOD_CASE} --set "Probes/Forces=f: 0, 0.5, 0, 0.5")
hyflume_refuses(force_outside_tank "puts segment 'f' from (0, 0) to (0, 7) m" check ${GOOD_CASE} --set "Probes/Forces=f: 0, 0, 0, 7")
hyflume_refuses(force_column_repeated "whose column 'w_Fx' repeats" check ${GOOD_CASE}
                --set "Probes/Gauges=w_Fx: 1" --set "Probes/Forces=w: 2, 0, 2, 1")
hyflume_refuses(subnormal_number "1e-320 is beyond the range of a double" check ${GOOD_CASE} --set "SPH/Particle spacing=1e-320")
hyflume_refuses(time_series_nan "line 3: 'nan' is not a finite number" check ${GOOD_CASE} --set "Tank motion/Type=time_series"
                --set "Tank motion/Time series quantity=horizontal"
                --set "Tank motion/Time series file=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input/nan_motion.csv")
hyflume_refuses(time_series_times_not_increasing "whose row 3 of numbers (t = 0.5 s) does not come after the one before it"
                check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_flume_regular.prm --set "Wavemaker/Signal=time_series"
                --set "Wavemaker/Time series file=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input/repeated_time.csv")
hyflume_refuses(motion_formula_not_finite_in_the_run "'sqrt(0.005-t)' is not finite at t = 0.01 s" check ${GOOD_CASE}
                --set "Tank motion/Type=formula" --set "Tank motion/Horizontal=sqrt(0.005-t)")
hyflume_refuses(sinusoidal_paddle_zero_frequency "entry 'Wavemaker/Angular frequency' is 0 rad/s" check ${FLUME_CASE}
                --set "Wavemaker/Signal=sinusoidal" --set "Wavemaker/Angular frequency=0")
hyflume_refuses(fnpt_zero_gravity "entry 'Physics/Gravity' is 0" check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_flume_regular.prm
                --set "Physics/Gravity=0")
hyflume_refuses(reference_zero_length "LinearSloshingTank" reference sloshing --length 0)
hyflume_refuses(tank_motion_faster_than_sound
                "entries 'Tank motion/Amplitude' and 'Tank motion/Angular frequency' move the sinusoid tank motion at 2629205 m/s at t = 0 s, faster than the sound speed"
                check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/sloshing_linear.prm --set "Tank motion/Amplitude=1e6")
hyflume_refuses(tank_motion_not_finite "entry 'Tank motion/Horizontal' gives the formula tank motion a velocity that is not finite at t = 0.5 s"
                check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/sloshing_linear.prm --set "Tank motion/Type=formula"
                --set "Tank motion/Horizontal=t < 0.5 ? 0 : 1.7e308")
hyflume_refuses(tank_motion_beyond_any_time_step
                "entry 'Tank motion/Time series file' gives the time_series tank motion an acceleration of 6.000001089e+13 m/s^2 at t = 0.01 s"
                check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/sloshing_linear.prm --set "Tank motion/Type=time_series"
                --set "Tank motion/Time series quantity=horizontal"
                --set "Tank motion/Time series file=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input/spiked_motion.csv")
# A flap turns about its hinge: its lever arm is the paddle's height, not the tank's size (a
# 121 m flume with a 0.5 m stroke is valid).
add_test(NAME cli.check_accepts_a_long_flap_flume
         COMMAND $<TARGET_FILE:hyflume> check ${FLUME_CASE} --set Geometry/Tank/Length=121 --set "Geometry/Fluid/Blocks=1, 0, 121, 1"
                 --set Wavemaker/Position=1 --set "Damping zone/Start=100" --set "Damping zone/Length=19"
                 --set "SPH/Particle spacing=0.1" --set Wavemaker/Type=flap --set "Wavemaker/Hinge height=0.5"
                 --set Wavemaker/Stroke=0.5)
set_tests_properties(cli.check_accepts_a_long_flap_flume PROPERTIES PASS_REGULAR_EXPRESSION "ok: .* is a valid case" LABELS "cli")
hyflume_refuses(solitary_wave_too_high "entry 'Wavemaker/Wave height' is 1 m for a solitary wave in 0.5 m"
                check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/solitary_wall.prm --set "Wavemaker/Wave height=1")
hyflume_refuses(sound_speed_below_long_wave_speed "entry 'SPH/Sound speed' is 1e-10 m/s, below sqrt(g H_fluid)" check ${GOOD_CASE}
                --set "SPH/Sound speed=1e-10")
set(FNPT_SOLITARY_CASE ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_solitary.prm)
hyflume_refuses(fnpt_mapping_length_below_the_stroke "entry 'Wavemaker/Mapping length' is 0.5 m, but the paddle reaches X = 1.09"
                check ${FNPT_SOLITARY_CASE} --set "Wavemaker/Mapping length=0.5")
hyflume_refuses(fnpt_motion_formula_not_finite_in_the_run "'sqrt(1-t)-1' is not finite at t = 1.02 s" check ${FNPT_SOLITARY_CASE}
                --set "Wavemaker/Signal=formula" --set "Wavemaker/Motion=sqrt(1-t)-1")
# `check` builds the initial state as `run` does: the time-step limit of the mesh's own DtN
# eigenvalue (above the reader's estimate) is refused by `check` too.
hyflume_refuses(check_builds_the_fnpt_tank "above the RK4 stability limit of this mesh" check
                ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_standing_wave.prm --set "FNPT/Time stepping/Time step=0.07")
add_test(NAME cli.check_builds_the_initial_state COMMAND $<TARGET_FILE:hyflume> check ${GOOD_CASE})
set_tests_properties(cli.check_builds_the_initial_state PROPERTIES
  PASS_REGULAR_EXPRESSION "initial state: built, [0-9]+ fluid \\+ [0-9]+ wall particles.*ok: " LABELS "cli")
# A case too big for this machine is valid (it may be meant for a bigger one): `check` says so
# instead of building it; `run` refuses it (cli.refuses.particles_beyond_memory).
add_test(NAME cli.check_notes_a_case_beyond_memory COMMAND $<TARGET_FILE:hyflume> check ${GOOD_CASE}
         --set "SPH/Particle spacing=1e-5")
set_tests_properties(cli.check_notes_a_case_beyond_memory PROPERTIES
  PASS_REGULAR_EXPRESSION "note: the initial state was not built: SPH/Particle spacing is 1e-05 m: .* GiB; this machine has .*ok: "
  LABELS "cli")
# A run that cannot write its output stops with exit code 4 and says so in run.json.
add_test(NAME cli.output_failure_stops_the_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_failure.sh $<TARGET_FILE:hyflume> ${GOOD_CASE})
add_test(NAME cli.fnpt_output_failure_stops_the_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_failure.sh $<TARGET_FILE:hyflume>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_flume_regular.prm)
set_tests_properties(cli.output_failure_stops_the_run cli.fnpt_output_failure_stops_the_run PROPERTIES LABELS "cli")
# A time series that ends before the run does is valid, and `check` says what the motion does then.
add_test(NAME cli.check_notes_a_short_time_series
         COMMAND $<TARGET_FILE:hyflume> check ${GOOD_CASE} --set "Tank motion/Type=time_series"
                 --set "Tank motion/Time series quantity=horizontal"
                 --set "Tank motion/Time series file=${CMAKE_CURRENT_SOURCE_DIR}/cli/good/short_motion.csv")
set_tests_properties(cli.check_notes_a_short_time_series PROPERTIES
  PASS_REGULAR_EXPRESSION "note: Tank motion/Time series file '[^']*short_motion.csv' covers t = 0 to 1 s of the run's 0 to 5 s; outside that the motion holds its first or last row.*ok: "
  LABELS "cli")
# Each --set takes one value: the case may come after the options.
add_test(NAME cli.set_before_the_case
         COMMAND $<TARGET_FILE:hyflume> check --set "Time/End time=2" --set "Time/Probe interval=0.02" ${GOOD_CASE})
set_tests_properties(cli.set_before_the_case PROPERTIES
  PASS_REGULAR_EXPRESSION "Time/End time = 2 .*Time/Probe interval = 0.02 .*ok: "
  LABELS "cli")
# The prm syntax deal.II reads is accepted as deal.II reads it (CRLF, upper-case keywords, tabs,
# continued lines, a comment that swallows the next line).
add_test(NAME cli.check_accepts_the_prm_syntax
         COMMAND $<TARGET_FILE:hyflume> check ${CMAKE_CURRENT_SOURCE_DIR}/cli/good/syntax_variants.prm)
set_tests_properties(cli.check_accepts_the_prm_syntax PROPERTIES
  PASS_REGULAR_EXPRESSION "Case/Name = syntax_variants .*Time/End time = 0.5 .*Time/Probe interval = 0.02 .*Time/Snapshot interval = 0.05 .*ok: "
  LABELS "cli")

# The case-file reference in docs/ is generated by the program: it must match.
foreach(solver sph fnpt)
  add_test(NAME docs.case_file_reference_${solver}_is_current
           COMMAND bash -c "diff <(tail -n +5 ${CMAKE_CURRENT_SOURCE_DIR}/../docs/case-file-reference-${solver}.md) <($<TARGET_FILE:hyflume> doc --solver ${solver})")
  set_tests_properties(docs.case_file_reference_${solver}_is_current PROPERTIES LABELS "cli")
endforeach()

# The output contract of a run and of a failing run (exit code 3).
add_test(NAME cli.run_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_outputs.sh $<TARGET_FILE:hyflume> ${CMAKE_CURRENT_SOURCE_DIR}/cli/good)
# Checkpoints and --resume: a resumed run continues bit for bit; refused resumes lose nothing.
add_test(NAME cli.checkpoint_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_resume.sh $<TARGET_FILE:hyflume> ${CMAKE_CURRENT_SOURCE_DIR}/cli/good)
set_tests_properties(cli.checkpoint_resume PROPERTIES LABELS "cli")
# The pictures: render_snapshots.py and plot_probes.py on a short SPH and a short FNPT run.
add_test(NAME cli.pictures_of_both_solvers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/pictures.sh $<TARGET_FILE:hyflume> ${CMAKE_CURRENT_SOURCE_DIR}/../scripts
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/good)
set_tests_properties(cli.pictures_of_both_solvers PROPERTIES LABELS "cli")
# scripts/ensemble.py: runs whose sound speed differs by parts in 1e9, and the spread of the probes.
add_test(NAME cli.ensemble_script
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/ensemble.sh $<TARGET_FILE:hyflume> ${CMAKE_CURRENT_SOURCE_DIR}/../scripts
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/good)
set_tests_properties(cli.ensemble_script PROPERTIES LABELS "cli")
# The validation scripts' --set guard, --analyse-only without runs, and the time-step figure
# redrawn from its committed JSON (nothing is run; without the guard the script would start the
# whole validation, hence the short timeout).
add_test(NAME cli.validation_scripts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/validation_scripts.sh ${CMAKE_CURRENT_SOURCE_DIR}/../scripts
                 ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(cli.validation_scripts PROPERTIES LABELS "cli" TIMEOUT 60)
# The same for FNPT runs: moving paddle, ABM4, the breaking monitor, two MPI ranks, SIGTERM. On two
# deal.II threads, a user's default on this machine (the test has both cores to itself).
add_test(NAME cli.fnpt_checkpoint_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/fnpt_checkpoint_resume.sh $<TARGET_FILE:hyflume>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../cases)
set_tests_properties(cli.fnpt_checkpoint_resume PROPERTIES LABELS "cli;fnpt" TIMEOUT 180 PROCESSORS 2
                     ENVIRONMENT "DEAL_II_NUM_THREADS=2")
# A refusal gives the line that set its entry (in an included file too, and for the runners'
# set-up refusals), or the --set that gave it.
add_test(NAME cli.refusals_say_where_the_value_came_from
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/refusal_lines.sh $<TARGET_FILE:hyflume> ${CMAKE_CURRENT_SOURCE_DIR}/../cases)
set_tests_properties(cli.refusals_say_where_the_value_came_from PROPERTIES LABELS "cli")
# A stroke record (Signal = time_series) drives the FNPT paddle as the analytic signal it samples.
add_test(NAME cli.fnpt_time_series_paddle
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/fnpt_time_series_paddle.sh $<TARGET_FILE:hyflume>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../cases/fnpt_flume_regular.prm)
set_tests_properties(cli.fnpt_time_series_paddle PROPERTIES LABELS "cli;fnpt" TIMEOUT 120)
add_test(NAME cli.list_shows_bundled_cases
         COMMAND $<TARGET_FILE:hyflume> list)
set_tests_properties(cli.list_shows_bundled_cases PROPERTIES
  PASS_REGULAR_EXPRESSION "dambreak_zhou +Zhou et al\\. \\(1999\\)"
  LABELS "cli")
add_test(NAME cli.check_prints_parameters
         COMMAND $<TARGET_FILE:hyflume> check ${CMAKE_CURRENT_SOURCE_DIR}/../cases/dambreak_zhou.prm)
set_tests_properties(cli.check_prints_parameters PROPERTIES
  PASS_REGULAR_EXPRESSION "SPH/Particle spacing = 0.01 .*unit: m.*derived: sound speed c0"
  LABELS "cli")
set_tests_properties(cli.run_outputs PROPERTIES LABELS "cli")

# The sweep benchmark (bench/sweep_ab) runs and prints its table: a smoke test at a coarse spacing
# that keeps it working (it times nothing here and asserts no time).
add_test(NAME bench.sweep_ab_runs
         COMMAND $<TARGET_FILE:sweep_ab> --spacing 0.03 --at 0.05 --reps 2 --threads 2 --reach 1,3)
set_tests_properties(bench.sweep_ab_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "\n1 +[0-9.]+ / [0-9.]+ +[0-9.]+ / [0-9.]+ +[0-9.]+ / [0-9.]+ +[0-9.]+\n3 +[0-9.]+ / [0-9.]+"
  LABELS "cli")
