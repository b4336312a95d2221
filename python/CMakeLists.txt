# The Python module `octosim` (README "Python"): build/python/octosim/ is the package, its .py
# files copied from python/octosim/ and the compiled part, _octosim, next to them. The layers it
# links are position-independent in this build (the top CMakeLists.txt).
file(GLOB octosim_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO and no strip. The engine's code comes from the layer libraries, compiled
# without LTO, so LTO would only re-optimise the binding's glue, and it doubled the link time.
pybind11_add_module(_octosim MODULE NO_EXTRAS ${octosim_py_sources})
target_link_libraries(_octosim PRIVATE octosim_learning octosim_sweep octosim_engine octosim_store)
target_include_directories(_octosim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(_octosim PRIVATE OCTOSIM_VERSION="${PROJECT_VERSION}"
                           OCTOSIM_GIT_COMMIT="${OCTOSIM_GIT_COMMIT}")
set(octosim_py_package ${CMAKE_BINARY_DIR}/python/octosim)
set_target_properties(_octosim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${octosim_py_package})

# configure_file reruns CMake when a source .py changes, so the copy stays current.
file(GLOB octosim_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/octosim/*.py)
foreach(f ${octosim_py_files})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${octosim_py_package}/${n} COPYONLY)
endforeach()
