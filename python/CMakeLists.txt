# The Python module `ladder` (docs/python.md): the package folder <build>/python/ladder/ holds the
# pure-Python parts (copied from python/ladder/) and the compiled extension _ladder, so that
# PYTHONPATH=<build>/python imports it from the build tree. `cmake --install` puts the same
# package under <prefix>/${LADDER_PYTHON_INSTALL_DIR}.

set(LADDER_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ladder)
set(LADDER_PYTHON_SOURCES __init__.py _convert.py results.py)
foreach(file IN LISTS LADDER_PYTHON_SOURCES)
  configure_file(ladder/${file} ${LADDER_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# Where the module finds the plugins when no plugin_path or LADDER_PLUGIN_PATH says otherwise:
# relative to the package folder, in the build tree and in the install (_paths.py).
file(RELATIVE_PATH LADDER_PYTHON_PLUGIN_DIR ${LADDER_PYTHON_PACKAGE_DIR} ${LADDER_PLUGIN_OUTPUT_DIR})
configure_file(ladder/_paths.py.in ${LADDER_PYTHON_PACKAGE_DIR}/_paths.py @ONLY)
if(IS_ABSOLUTE "${LADDER_PYTHON_INSTALL_DIR}")
  set(_install_package_dir ${LADDER_PYTHON_INSTALL_DIR}/ladder)
else()
  set(_install_package_dir ${CMAKE_INSTALL_PREFIX}/${LADDER_PYTHON_INSTALL_DIR}/ladder)
endif()
file(RELATIVE_PATH LADDER_PYTHON_PLUGIN_DIR ${_install_package_dir}
     ${CMAKE_INSTALL_PREFIX}/lib/ladder/plugins)
configure_file(ladder/_paths.py.in ${PROJECT_BINARY_DIR}/python/install/_paths.py @ONLY)

# NO_EXTRAS: no link-time optimisation (the engine is not built with it) and no stripping.
pybind11_add_module(ladder_python MODULE NO_EXTRAS ladder_module.cc)
set_target_properties(ladder_python PROPERTIES
  OUTPUT_NAME _ladder
  LIBRARY_OUTPUT_DIRECTORY ${LADDER_PYTHON_PACKAGE_DIR})
target_link_libraries(ladder_python PRIVATE ladder_engine)
# The plugins are built with the module, so that the build tree's module finds them.
function(ladder_python_depend_on_plugins dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    if(target MATCHES "^ladder_plugin_")
      add_dependencies(ladder_python ${target})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    ladder_python_depend_on_plugins(${subdir})
  endforeach()
endfunction()
ladder_python_depend_on_plugins(${PROJECT_SOURCE_DIR}/plugins)

install(TARGETS ladder_python LIBRARY DESTINATION ${LADDER_PYTHON_INSTALL_DIR}/ladder)
install(FILES ${LADDER_PYTHON_PACKAGE_DIR}/__init__.py ${LADDER_PYTHON_PACKAGE_DIR}/_convert.py
              ${LADDER_PYTHON_PACKAGE_DIR}/results.py ${PROJECT_BINARY_DIR}/python/install/_paths.py
        DESTINATION ${LADDER_PYTHON_INSTALL_DIR}/ladder)

if(LADDER_BUILD_TESTS)
  # One ctest test per file of python/tests (python.<name>), run with the build tree's package.
  set(_tests plugins run sweep interrupt results errors install)
  foreach(name IN LISTS _tests)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CMAKE_COMMAND=${CMAKE_COMMAND};LADDER_BUILD_DIR=${PROJECT_BINARY_DIR};LADDER_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 300)
  endforeach()
  # The notebook of docs/python.md, executed as the documentation shows it (nbconvert, ipykernel).
  add_test(NAME python.notebook
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_notebook.py
                   ${PROJECT_SOURCE_DIR}/docs/python.ipynb)
  set_tests_properties(python.notebook PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
