find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE CRUMBLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER CRUMBLE_TEST_SOURCES EXCLUDE REGEX ".*/tests/lammps/.*")  # their own executable, below
add_executable(crumble_tests ${CRUMBLE_TEST_SOURCES})
target_include_directories(crumble_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crumble_tests PRIVATE crumble_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(crumble_tests PRIVATE
  CRUMBLE_BINARY="$<TARGET_FILE:crumble>" CRUMBLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CRUMBLE_NATIVE_BUILD=$<BOOL:${CRUMBLE_NATIVE}>)
add_dependencies(crumble_tests crumble)
# One OpenMP thread each (ctest -j runs them side by side; tests of 2 threads ask for them).
gtest_discover_tests(crumble_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
# A portable build's wide pair-loop copies share no function with the rest (isa_symbols.sh).
if(NOT CRUMBLE_NATIVE)
  add_test(NAME IsaSymbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/isa_symbols.sh
           $<TARGET_OBJECTS:crumble_lib>)
endif()
add_test(NAME IsaSymbolsSelftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/isa_symbols_selftest.sh)
add_test(NAME FiguresSelftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/figures_selftest.sh)
# A case's out-of-range messages and its default stages, from the command line.
add_test(NAME CaseMessages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/case_messages_test.sh $<TARGET_FILE:crumble>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(CaseMessages PROPERTIES TIMEOUT 600)
# One writer per run directory, with real processes.
add_test(NAME RunDirLock COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_lock_test.sh $<TARGET_FILE:crumble>
         ${PROJECT_SOURCE_DIR}/examples/quick.toml)
set_tests_properties(RunDirLock PROPERTIES TIMEOUT 600)
# Installing and packaging (after a full build: they install what it made). Exit 77 =
# skipped, with the missing tool named.
add_test(NAME InstallPrefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_test.sh ${CMAKE_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} $<IF:$<BOOL:${CRUMBLE_PYMODULE}>,ON,OFF>)
add_test(NAME DebPackage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/deb_test.sh ${CMAKE_BINARY_DIR}
         $<IF:$<BOOL:${CRUMBLE_PYMODULE}>,ON,OFF>)
set_tests_properties(InstallPrefix DebPackage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK crumble_install)

# pytest tests (tests/python) with Debian's python3. A test whose package is missing is
# reported as skipped by ctest (exit 77) and named at configure time; the build goes on.
function(crumble_pytest name file)
  cmake_parse_arguments(PT "CRUMBLE_MODULE" "" "MODULES;PROGRAMS" ${ARGN})
  set(missing "")
  if(PT_CRUMBLE_MODULE AND NOT CRUMBLE_PYTHON_MODULE)
    list(APPEND missing "the crumble Python module (CRUMBLE_PYTHON_MODULE=OFF in this build)")
  elseif(PT_CRUMBLE_MODULE AND NOT CRUMBLE_PYMODULE)
    list(APPEND missing "the crumble Python module (pybind11-dev, python3-dev)")
  endif()
  foreach(m pytest numpy ${PT_MODULES})
    execute_process(COMMAND ${CRUMBLE_PYTHON} -c "import ${m}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      list(APPEND missing "python module ${m}")
    endif()
  endforeach()
  foreach(p ${PT_PROGRAMS})
    find_program(CRUMBLE_HAVE_${p} ${p})
    if(NOT CRUMBLE_HAVE_${p})
      list(APPEND missing "program ${p}")
    endif()
  endforeach()
  if(missing)
    string(REPLACE ";" ", " missing "${missing}")
    message(WARNING "test ${name} will be SKIPPED: missing ${missing} (tools/install-deps.sh installs them)")
    add_test(NAME ${name} COMMAND sh -c "echo 'SKIPPED: ${name} needs ${missing}'; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
    return()
  endif()
  add_test(NAME ${name}
           COMMAND ${CRUMBLE_PYTHON} -m pytest -q -rs -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_${name} ${CMAKE_CURRENT_SOURCE_DIR}/python/${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
                       ENVIRONMENT "CRUMBLE_BINARY=$<TARGET_FILE:crumble>;OMP_NUM_THREADS=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endfunction()
crumble_pytest(PyVtkReader test_vtk_reader.py MODULES vtk)
crumble_pytest(PyLammpsReader test_lammps_reader.py PROGRAMS lmp)
crumble_pytest(PyModule test_module.py CRUMBLE_MODULE)
crumble_pytest(PyDocs test_docs.py CRUMBLE_MODULE)
crumble_pytest(PyExamples test_examples.py CRUMBLE_MODULE MODULES matplotlib)
crumble_pytest(PySweepReport test_sweep_report.py)
crumble_pytest(PyTransitionReport test_transition_report.py MODULES matplotlib)
crumble_pytest(PyFieldMaps test_field_maps.py CRUMBLE_MODULE MODULES matplotlib)
crumble_pytest(PyCompareReport test_compare_report.py)
crumble_pytest(PySideBySide test_side_by_side.py MODULES matplotlib)
crumble_pytest(PyWindowReport test_window_report.py)
crumble_pytest(PyDensityProfile test_density_profile.py)
crumble_pytest(PyPaperReport test_paper_report.py)
crumble_pytest(PyBoxWindow test_box_window.py MODULES matplotlib)
crumble_pytest(PyReanalyze test_reanalyze.py)
crumble_pytest(PyScreeningReport test_screening_report.py)

# pair_style crumble in LAMMPS (tests/lammps): only where liblammps-dev was found.
if(CRUMBLE_HAVE_LAMMPS)
  add_subdirectory(lammps)
else()
  message(WARNING "tests LammpsTwoBody, LammpsPacking.np1, LammpsPacking.np2, LammpsDriver will be SKIPPED: "
                  "missing liblammps-dev (tools/install-deps.sh installs it)")
  foreach(name LammpsTwoBody LammpsPacking.np1 LammpsPacking.np2 LammpsDriver)
    add_test(NAME ${name} COMMAND sh -c "echo 'SKIPPED: ${name} needs liblammps-dev'; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()
