# The Python module stochspec._stochspec, linked against the very stochspec_core and stochspec_app the binary uses.
# In the main build it lands in build/python/stochspec/ beside copies of the package's .py files, so that
# PYTHONPATH=build/python imports it (the `python` test label); under scikit-build-core it is installed into the
# wheel, whose .py files come from python/stochspec/ (pyproject.toml).
pybind11_add_module(_stochspec MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_stochspec PRIVATE stochspec_app)
stochspec_warnings(_stochspec)
set(package_dir ${CMAKE_BINARY_DIR}/python/stochspec)
set_target_properties(_stochspec PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stochspec/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${package_dir}/${name}
                     DEPENDS ${source})
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(stochspec_python_package ALL DEPENDS ${package_copies})
add_dependencies(_stochspec stochspec_python_package)

if(SKBUILD)
  install(TARGETS _stochspec LIBRARY DESTINATION stochspec COMPONENT python)
endif()
