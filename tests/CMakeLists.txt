find_package(GTest)
if(NOT GTest_FOUND)
  # The run profile (scripts/run.sh) installs no test packages: build the server alone.
  message(STATUS "GoogleTest not found: tests are not built (scripts/install-deps.sh test)")
  return()
endif()
include(GoogleTest)

# One test program per layer: tests/unit/<layer>/*_test.cpp.
function(octosim_unit_tests layer lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${layer}/*_test.cpp)
  if(srcs)
    add_executable(unit_${layer} ${srcs})
    target_link_libraries(unit_${layer} PRIVATE ${lib} GTest::gtest_main)
    target_include_directories(unit_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    octosim_pch(unit_${layer} test)
    gtest_discover_tests(unit_${layer} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS unit)
  endif()
endfunction()

octosim_unit_tests(core octosim_core)
octosim_unit_tests(sim octosim_sim)
octosim_unit_tests(control octosim_control)
octosim_unit_tests(estimation octosim_estimation)
octosim_unit_tests(config octosim_config)
octosim_unit_tests(engine octosim_engine)
octosim_unit_tests(store octosim_store)
octosim_unit_tests(service octosim_service)
octosim_unit_tests(http octosim_http)
octosim_unit_tests(identity octosim_identity)
octosim_unit_tests(sweep octosim_sweep)
octosim_unit_tests(learning octosim_learning)
octosim_unit_tests(export octosim_export)
octosim_unit_tests(foxglove octosim_foxglove)

# The committed .clang-format holds for every C++ file. clang-format comes with the test packages
# (scripts/install-deps.sh test); without it the test fails, saying so.
find_program(CLANG_FORMAT clang-format)
add_test(NAME lint.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/format_test.sh ${CLANG_FORMAT}
                                  ${CMAKE_SOURCE_DIR})
set_tests_properties(lint.format PROPERTIES LABELS lint)
# The repository stands alone: no outside document named, every repository path that the docs,
# the --help texts and the comments name is committed, every cited equation is in docs/model.md.
add_test(NAME lint.repo_paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/repo_paths_test.sh ${CMAKE_SOURCE_DIR}
                                      $<TARGET_FILE:octosim>)
set_tests_properties(lint.repo_paths PROPERTIES LABELS lint)

# Command-line behaviour (exit codes, determinism), driven through the built binary.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME cli.${n} COMMAND bash ${t} $<TARGET_FILE:octosim>)
  set_tests_properties(cli.${n} PROPERTIES LABELS cli)
endforeach()

# REST contract (curl + jq) and WebSocket (Node.js) suites: each starts its own server on a free
# port. Arguments: the octosim binary and the source tree.
file(GLOB api_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*_test.sh)
foreach(t ${api_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME api.${n} COMMAND bash ${t} $<TARGET_FILE:octosim> ${CMAKE_SOURCE_DIR})
  set_tests_properties(api.${n} PROPERTIES LABELS api TIMEOUT 300)
endforeach()
find_program(NODE_PROGRAM node)
file(GLOB node_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*_test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/stream/*_test.mjs
     ${CMAKE_CURRENT_SOURCE_DIR}/node/*_test.mjs
     ${CMAKE_CURRENT_SOURCE_DIR}/web/*_test.mjs)
foreach(t ${node_tests})
  get_filename_component(n ${t} NAME_WE)
  get_filename_component(d ${t} DIRECTORY)
  get_filename_component(kind ${d} NAME)
  add_test(NAME ${kind}.${n} COMMAND ${NODE_PROGRAM} ${t} $<TARGET_FILE:octosim> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${kind}.${n} PROPERTIES LABELS ${kind} TIMEOUT 300)
endforeach()

# Conformance (Node.js): one run in every form (CSV, JSON, stream rows, MCAP from the CLI and the
# server, the live Foxglove feed, metrics, sweep reports, errors) compared value by value. Same
# arguments as the Node suites; each starts its own server and prints the values compared per form.
file(GLOB conformance_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/conformance/*_test.mjs)
foreach(t ${conformance_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME conformance.${n} COMMAND ${NODE_PROGRAM} ${t} $<TARGET_FILE:octosim> ${CMAKE_SOURCE_DIR})
  set_tests_properties(conformance.${n} PROPERTIES LABELS conformance TIMEOUT 300)
endforeach()

# Cluster deployment (deploy/): tests/deploy/*_test.sh (bash) and *_test.py (python3), arguments:
# the source tree and the octosim binary. slurm_test.sh starts a real single-node Slurm cluster of
# its own (20-30 s in all); k8s_manifest_test.py checks the Kubernetes manifest statically.
find_program(PYTHON3_PROGRAM python3)
file(GLOB deploy_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deploy/*_test.sh
     ${CMAKE_CURRENT_SOURCE_DIR}/deploy/*_test.py)
foreach(t ${deploy_tests})
  get_filename_component(n ${t} NAME_WE)
  get_filename_component(ext ${t} EXT)
  if(ext STREQUAL ".py")
    set(runner ${PYTHON3_PROGRAM})
  else()
    set(runner bash)
  endif()
  add_test(NAME deploy.${n} COMMAND ${runner} ${t} ${CMAKE_SOURCE_DIR} $<TARGET_FILE:octosim>)
  set_tests_properties(deploy.${n} PROPERTIES LABELS deploy TIMEOUT 300)
endforeach()

# The Python module (python/, README "Python"): tests/python/test_*.py under pytest, one ctest per
# file, with build/python on PYTHONPATH and the CLI only by its absolute path (none on PATH).
if(octosim_python)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(n ${t} NAME_WE)
    string(REGEX REPLACE "^test_" "" n ${n})
    add_test(NAME python.${n} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    # The notebooks (docs/notebooks/, every one executed) fly studies and train a policy: minutes.
    set(py_timeout 300)
    if(n STREQUAL "notebooks")
      set(py_timeout 900)
    endif()
    set_tests_properties(python.${n} PROPERTIES LABELS python TIMEOUT ${py_timeout} ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OCTOSIM_CLI=$<TARGET_FILE:octosim>;OCTOSIM_SOURCE=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

find_package(benchmark QUIET)
if(OCTOSIM_BENCH AND benchmark_FOUND)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(b ${bench_srcs})
    get_filename_component(n ${b} NAME_WE)
    add_executable(${n} ${b})
    target_link_libraries(${n} PRIVATE octosim_engine benchmark::benchmark_main)
  endforeach()
endif()

# Slow suites, tests/slow/*_test.sh (arguments: the source tree, the octosim binary): the Docker
# image's steps replayed in a Debian 12 tree, a fresh clone serving with the README's run command
# (and its test command being what .ci/run runs), the generated docs against the committed ones. Each prints a SKIP line and passes when
# OCTOSIM_SLOW=0; they run one at a time.
file(GLOB slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow/*_test.sh)
foreach(t ${slow_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME slow.${n} COMMAND bash ${t} ${CMAKE_SOURCE_DIR} $<TARGET_FILE:octosim>)
  set_tests_properties(slow.${n} PROPERTIES LABELS slow TIMEOUT 1800 RUN_SERIAL TRUE
                       SKIP_REGULAR_EXPRESSION "^SKIP ")
endforeach()

# Scheduling: a fresh build tree has no timings yet, and ctest would start the tests in the order
# they are declared, leaving the longest ones for last. COST (seconds on an idle 2-core machine)
# starts the long ones first, so that `ctest -j` packs the short ones around them; once a tree has
# run, ctest's own measured times take over.
set(octosim_test_costs web.classroom_test 90 web.class_test 90 api.class_test 12 web.replay_test 60 web.dashboard_test 55 web.token_test 20
    deploy.slurm_test 25 web.commands_test 20 web.view3d_test 18 api.bad_input_test 15 api.rest_test 9
    stream.ws_test 9 api.crash_test 8 api.concurrency_test 8 cli.sweep_test 7 api.limits_test 7
    api.openapi_contract_test 5 api.kill_download_test 4 api.sweeps_test 40 web.sweeps_test 16 node.mcap_test 15
    node.foxglove_ws_test 26 web.internals_test 60 web.estimation_test 12 conformance.rows_test 40
    conformance.events_metrics_test 38 conformance.live_commands_test 10 conformance.errors_test 5
    conformance.sweeps_test 5 node.classroom_bench_test 12 web.lessons_test 60 api.lessons_test 3
    web.plots_test 35 web.a11y_test 50 web.presentation_test 30 web.backrow_test 40
    web.labels_test 22 web.insides_test 16 api.labels_test 4 web.degrees_test 20)
while(octosim_test_costs)
  list(POP_FRONT octosim_test_costs name cost)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endwhile()
