# The C mutation campaign (tools/mutate/README.md): which folders, which
# goals each mutant rebuilds and which fast suites it must fail.
# `run` entries are test binaries ("{build}" is the scratch tree's build
# folder) or "pytest FILES"; a test source glob stands for the binaries
# built from it, "!" drops some.  `make` lists extra goals rebuilt before the suites run (the
# FMU binaries the FMI suites dlopen; the physics FMU, the one whose
# instances read their resources folder).
seed: 34
per_folder: 20          # counted mutants per folder, drawn in a seeded order (MUTATE_ALL=1: every site)
goal: 0.85              # the share of non-equivalent mutants to kill in each folder
timeout_factor: 4       # a suite's limit: 4x its unmutated time + timeout_extra_s
timeout_extra_s: 10
criterion_args: ["--jobs", "2", "--fail-fast", "--quiet"]
folders:
  controller_fmu/learner:
    make: []
    run: ["tests/unit/test_*.c", "!tests/unit/test_fmi*.c"]
  controller_fmu/fmi:
    make: ["{build}/stage/atron_basic/binaries/linux64/atron_basic.so",
           "{build}/tests/test_state_corpus_atron_basic",
           "{build}/stage/atron_gait_table/binaries/linux64/atron_gait_table.so",
           "{build}/stage/atron_gait_table/modelDescription.xml", "{build}/fmus/atron_basic.fmu",
           "{build}/fmus/atron_gait_table.fmu", "{build}/physics-fmus/atron-crawler.fmu"]
    run: ["tests/unit/test_fmi*.c", "{build}/tests/test_state_corpus_atron_basic",
          "pytest tests/python/fmu/test_fmu_interface.py tests/python/fmu/test_fmu_archives.py -k '(atron_basic or metadata or enumerations or (initial_unknowns and atron_gait_table)) and not shipped_sources'",
          "pytest tests/python/fmu/test_fmu_stop_time.py tests/python/fmu/test_resource_uris.py",
          "pytest tests/python/cosim/test_run_leaks.py -k generator"]
    build_runs: false   # test_fmi* dlopen the .so files above: not relinked (their rule would rebuild every FMU)
  sim_host/cosim:
    make: ["{build}/bin/sim_host", "{build}/fmus/atron_basic.fmu", "{build}/test-fmus/fault_injector.fmu", "lcm-types"]
    # quick ones first: a mutant stops at its first failing suite
    run: ["tests/cosim/test_*.c", "!tests/cosim/test_falls.c", "pytest tests/python/cosim/test_reward.py tests/python/cosim/test_pose_log.py tests/python/cosim/test_run_log.py tests/python/cosim/test_replay_commands.py tests/python/cosim/test_run_guards.py",
          "pytest tests/python/cosim/test_bad_inputs.py", "tests/cosim/test_falls.c", "pytest tests/python/cosim/test_run_leaks.py"]
  # The FMU importer (part of sim_host/cosim when issue 34 named five folders).
  sim_host/fmu:
    make: ["{build}/bin/sim_host", "{build}/fmus/atron_basic.fmu", "{build}/test-fmus/fault_injector.fmu"]
    run: ["tests/cosim/test_fmu_import.c", "pytest tests/python/cosim/test_run_log.py",
          "pytest tests/python/cosim/test_bad_inputs.py -k 'tampered_fmu or fmu_fault'"]
  # test_physics without its long suites (robots: 85 s, gaits; cli is sim_host/'s).
  sim_host/robot:
    make: ["{build}/bin/sim_host"]
    run: ["{build}/tests/test_physics --filter @(model|robot_ranges|overlap_depth|fit|actuators|connectors|profiles|reconf|ussr_quirks)/*", "{build}/tests/test_fall_rules",
          "pytest tests/python/cosim/test_bad_inputs.py -k bad_robot_file"]
  sim_host/physics:
    make: []
    run: ["{build}/tests/test_fall_rules", "{build}/tests/test_physics --filter !(robots|gaits|cli)/*"]
# The Python campaign (cosmic-ray): a target is a module and the functions
# of it that hold logic; each mutant of them must fail the target's tests.
python:
  per_target: 30        # mutants sampled (about 10 s each under load); MUTATE_ALL=1: every one
  targets:
    tools/sweep:
      modules:
        tools/sweep/stats.py: [verdict, sign_verdict, comparison, versus, versus_falls]
        tools/sweep/records.py: [window_of, final_velocity, time_to_90]
        tools/sweep/experiments/fig4.py: [converged_at, divergences]
      tests: [tests/python/sweep/test_analysis_rules.py]
      timeout_s: 60
