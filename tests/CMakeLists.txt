find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per layer: tests/unit/<layer>/*_test.cpp.
function(octosim_unit_tests layer lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${layer}/*_test.cpp)
  if(srcs)
    add_executable(unit_${layer} ${srcs})
    target_link_libraries(unit_${layer} PRIVATE ${lib} GTest::gtest_main)
    target_include_directories(unit_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(unit_${layer} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS unit)
  endif()
endfunction()

octosim_unit_tests(sim octosim_sim)
octosim_unit_tests(control octosim_control)
octosim_unit_tests(config octosim_config)
octosim_unit_tests(engine octosim_engine)
octosim_unit_tests(store octosim_store)

# Command-line behaviour (exit codes, determinism), driven through the built binary.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME cli.${n} COMMAND bash ${t} $<TARGET_FILE:octosim>)
  set_tests_properties(cli.${n} PROPERTIES LABELS cli)
endforeach()

if(OCTOSIM_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(b ${bench_srcs})
    get_filename_component(n ${b} NAME_WE)
    add_executable(${n} ${b})
    target_link_libraries(${n} PRIVATE octosim_engine benchmark::benchmark_main)
  endforeach()
endif()
