cmake_minimum_required(VERSION 3.25)
project(octosim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTOSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCTOSIM_TSAN "Build with ThreadSanitizer" OFF)
option(OCTOSIM_BENCH "Build the Google Benchmark programs" ON)
option(OCTOSIM_TESTS "Build the tests" ON)
option(OCTOSIM_PYTHON "Build the Python module octosim (python/, pybind11) when pybind11 is installed" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Werror)
# No fused multiply-adds the source did not write: a run gives the same numbers on every CPU and
# on both widths of the vectorised fuzzy passes (control/fuzzy/simd.hpp). No errno from the math
# functions: nothing reads it, and sqrt then compiles to one instruction.
add_compile_options(-ffp-contract=off -fno-math-errno)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict falsely on std::string concatenation (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(OCTOSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # The layers this build compiles at -O0: server/http/http_session.cpp (Boost.Beast) took 92 s
  # of CPU at -O1 with both sanitizers and 42 s at -O0, which checks as much (every access stays
  # instrumented), and http/'s unit tests run for seconds either way. The release build still
  # compiles http/ optimised, with the warnings that need the optimiser.
  set(octosim_unoptimized_layers octosim_http)
endif()
if(OCTOSIM_TSAN)
  # GCC warns that TSan cannot see the fences inside Asio; it still sees the atomics around them.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

# The Python module links the layers into a shared object, so they are compiled position-independent
# then (octosim_layer; the programs keep their flags); -fno-semantic-interposition keeps GCC inlining and calling the libraries' own functions
# directly, as it does without -fPIC (no run's CPU time changes, README "Python"). Not in the
# sanitizer builds: an instrumented module cannot be loaded by an uninstrumented python3.
set(octosim_python OFF)
if(OCTOSIM_PYTHON AND NOT OCTOSIM_SANITIZE AND NOT OCTOSIM_TSAN)
  # Debian's interpreter, whose dist-packages hold python3-numpy and python3-pytest, before any
  # other python3 on PATH (pyenv's, a venv's), unless one is named with -DPython3_EXECUTABLE.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(octosim_python ON)
  else()
    message(STATUS "pybind11-dev or python3-dev not found: the Python module is not built (scripts/install-deps.sh build)")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# The git commit a build came from, recorded with every run.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE OCTOSIM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT OCTOSIM_GIT_COMMIT)
  set(OCTOSIM_GIT_COMMIT "unknown")
endif()

include(cmake/octosim_pch.cmake)

# One library per layer, sources picked up from its folder.
function(octosim_layer name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/${dir}/*.cpp
       ${CMAKE_SOURCE_DIR}/server/${dir}/*/*.cpp)
  if(NOT srcs)  # a layer still being written
    file(WRITE ${CMAKE_BINARY_DIR}/${name}_empty.cpp "")
    set(srcs ${CMAKE_BINARY_DIR}/${name}_empty.cpp)
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/server)
  if(octosim_python)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
  endif()
  if(name IN_LIST octosim_unoptimized_layers)
    target_compile_options(${name} PRIVATE -O0)
    octosim_pch(${name} own)  # the shared PCH, made at -O1, does not fit -O0 (__OPTIMIZE__)
  else()
    octosim_pch(${name} layer)
  endif()
endfunction()

octosim_layer(octosim_core core)

octosim_layer(octosim_sim sim)
target_link_libraries(octosim_sim PUBLIC Eigen3::Eigen)

octosim_layer(octosim_control control)
target_link_libraries(octosim_control PUBLIC Eigen3::Eigen)

# The state estimator (an error-state EKF): Eigen only, like control; the engine wires it to the sensors.
octosim_layer(octosim_estimation estimation)
target_link_libraries(octosim_estimation PUBLIC Eigen3::Eigen)

octosim_layer(octosim_config config)
target_link_libraries(octosim_config PUBLIC octosim_sim octosim_control octosim_estimation nlohmann_json::nlohmann_json)

find_package(Boost 1.81 REQUIRED)
octosim_layer(octosim_engine engine)
target_link_libraries(octosim_engine PUBLIC octosim_core octosim_config octosim_estimation Boost::headers Threads::Threads)
target_compile_definitions(octosim_engine PRIVATE OCTOSIM_VERSION="${PROJECT_VERSION}"
                           OCTOSIM_GIT_COMMIT="${OCTOSIM_GIT_COMMIT}")

find_package(SQLite3 REQUIRED)
octosim_layer(octosim_store store)
target_link_libraries(octosim_store PUBLIC octosim_core SQLite::SQLite3 nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_definitions(octosim_store PRIVATE OCTOSIM_DB_DIR="${CMAKE_SOURCE_DIR}/db")

# The run service: what the API offers, over engine + store, with no HTTP types.
octosim_layer(octosim_service service)
target_link_libraries(octosim_service PUBLIC octosim_engine octosim_store octosim_sweep Boost::headers
                      Threads::Threads)

# Sweeps: many flights from one spec, flown on worker threads into a store file, merged, aggregated.
octosim_layer(octosim_sweep sweep)
target_link_libraries(octosim_sweep PUBLIC octosim_engine octosim_store Threads::Threads)

# The learning environment: episodes of one vehicle and batches of them, over sim, control,
# engine's navigation and the sweep's draws; nothing of Python (python/src/env*.cpp binds it).
octosim_layer(octosim_learning learning)
target_link_libraries(octosim_learning PUBLIC octosim_sweep octosim_engine Threads::Threads)

# Export: a run as an MCAP file (our own writer) of Foxglove-schema JSON messages; no HTTP.
# Chunks are zstd-compressed when Debian's libzstd-dev is present (scripts/install-deps.sh build).
find_package(zstd CONFIG QUIET)
octosim_layer(octosim_export export)
target_link_libraries(octosim_export PUBLIC octosim_engine octosim_store octosim_sim nlohmann_json::nlohmann_json)
if(TARGET zstd::libzstd_shared)
  target_link_libraries(octosim_export PRIVATE zstd::libzstd_shared)
  target_compile_definitions(octosim_export PRIVATE OCTOSIM_HAVE_ZSTD)
else()
  message(STATUS "libzstd not found: MCAP files are written uncompressed only")
endif()
target_compile_definitions(octosim_export PRIVATE OCTOSIM_VERSION="${PROJECT_VERSION}")

# Foxglove: the WebSocket protocol's messages and the per-run live feed (the MCAP export's topic
# messages from the run's stream); nothing of http/, whose FoxgloveSession speaks it.
octosim_layer(octosim_foxglove foxglove)
target_link_libraries(octosim_foxglove PUBLIC octosim_service octosim_export nlohmann_json::nlohmann_json
                      Boost::headers Threads::Threads)

# The students' signed identities (serve --students): HMAC-SHA-256 and random bytes from OpenSSL.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
octosim_layer(octosim_identity identity)
target_link_libraries(octosim_identity PUBLIC OpenSSL::Crypto nlohmann_json::nlohmann_json)

find_package(ZLIB REQUIRED)
octosim_layer(octosim_http http)
target_link_libraries(octosim_http PUBLIC octosim_foxglove octosim_service octosim_export octosim_engine octosim_store octosim_identity ZLIB::ZLIB
                      Boost::headers Threads::Threads)
target_compile_definitions(octosim_http PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW BOOST_ASIO_NO_DEPRECATED)

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/app/*.cpp)
add_executable(octosim ${app_srcs})
target_link_libraries(octosim PRIVATE octosim_http octosim_export octosim_sweep octosim_engine octosim_store CLI11::CLI11)
target_compile_definitions(octosim PRIVATE OCTOSIM_VERSION="${PROJECT_VERSION}"
                           OCTOSIM_GIT_COMMIT="${OCTOSIM_GIT_COMMIT}")

if(octosim_python)
  add_subdirectory(python)
endif()

if(OCTOSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
