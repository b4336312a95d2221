# Precompiled headers for the sanitizer builds (OCTOSIM_PCH, which scripts/test.sh turns on for
# them). With -O1 and both sanitizers, every translation unit parsed the standard library parts,
# Eigen, nlohmann/json and (in the tests) GoogleTest again; a PCH parses them once. Two PCHs are
# made, one for the layer libraries and one for the unit test programs (GoogleTest's macros stay
# out of the libraries), each by a target of its own that every library or test program reuses:
# one made per target cost more than it saved (a PCH with Beast took 15 s of CPU to make and
# 340 MB to load). Reuse needs the same flags everywhere: GCC refuses a PCH that does not fit a
# file's flags or macros (a layer defining a macro that configures json, say) and reads the
# headers themselves instead, so the build stays the same, only slower, and -Winvalid-pch says
# so in the log (a warning, not an error: a layer added later cannot break the sanitizer builds
# this way). Boost.Asio and Beast stay out: http/ defines macros that configure them
# (BOOST_ASIO_NO_DEPRECATED), the layers below it do not, and few files include them.
#
# The release build takes no PCH: a file that forgets an #include still fails to build there, and
# another tree (tests/slow/docker_steps_test.sh, fresh_clone_test.sh) hits in ccache what the
# release build compiled file by file, even where one header differs, where a PCH would miss as
# a whole.
option(OCTOSIM_PCH "Precompile the heavy headers of the layer libraries and unit test programs" OFF)

set(octosim_pch_headers <algorithm> <array> <atomic> <chrono> <cmath> <cstddef> <cstdint> <cstdio>
    <cstring> <functional> <limits> <map> <memory> <mutex> <optional> <random> <set> <stdexcept>
    <string> <string_view> <thread> <unordered_map> <utility> <vector> <Eigen/Core> <Eigen/Geometry>
    <Eigen/Cholesky> <nlohmann/json.hpp>)

# octosim_pch_donor(NAME [LIBS...]): a target that only makes the PCH (of octosim_pch_headers and
# the headers after HEADERS), with the include directories and definitions of LIBS.
function(octosim_pch_donor name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LIBS;HEADERS")
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/${name}.cpp CONTENT "// the PCH's own target: no code\n")
  add_library(${name} STATIC ${CMAKE_BINARY_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${arg_LIBS})
  target_precompile_headers(${name} PRIVATE ${octosim_pch_headers} ${arg_HEADERS})
endfunction()

# octosim_pch(TARGET layer|test|own): TARGET reuses the PCH of its kind (made on first use), or
# makes one of its own with its own flags (a target compiled with another -O).
function(octosim_pch target kind)
  if(NOT OCTOSIM_PCH)
    return()
  endif()
  target_compile_options(${target} PRIVATE -Wno-error=invalid-pch)
  # Where a PCH is refused, its headers are read from their folders: every target can find them.
  foreach(lib Eigen3::Eigen nlohmann_json::nlohmann_json)
    target_include_directories(${target} SYSTEM PRIVATE $<TARGET_PROPERTY:${lib},INTERFACE_INCLUDE_DIRECTORIES>)
  endforeach()
  if(kind STREQUAL "own")
    target_precompile_headers(${target} PRIVATE ${octosim_pch_headers})
  elseif(kind STREQUAL "test")
    if(NOT TARGET octosim_pch_tests)
      octosim_pch_donor(octosim_pch_tests LIBS GTest::gtest HEADERS <gtest/gtest.h>)
    endif()
    target_precompile_headers(${target} REUSE_FROM octosim_pch_tests)
  else()
    if(NOT TARGET octosim_pch_layers)
      octosim_pch_donor(octosim_pch_layers)
    endif()
    target_precompile_headers(${target} REUSE_FROM octosim_pch_layers)
  endif()
endfunction()
