# pair_style crumble in LAMMPS against crumble (closed forms, the reference kernel).
# Built with the style and crumble's reference kernel only, not the whole library.
add_executable(crumble_lammps_tests
  main.cpp two_body_test.cpp packing_test.cpp
  ${PROJECT_SOURCE_DIR}/src/contact/reference_kernel.cpp ${PROJECT_SOURCE_DIR}/src/core/particles.cpp)
target_include_directories(crumble_lammps_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_options(crumble_lammps_tests PRIVATE -Wall -Wextra ${CRUMBLE_FAST_FLAGS})
target_link_libraries(crumble_lammps_tests PRIVATE crumble_pair_lammps GTest::gtest OpenMP::OpenMP_CXX)
set(run ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME LammpsTwoBody COMMAND crumble_lammps_tests --gtest_filter=LammpsTwoBody.* WORKING_DIRECTORY ${run})
add_test(NAME LammpsPacking.np1 COMMAND crumble_lammps_tests --gtest_filter=LammpsPacking.* WORKING_DIRECTORY ${run})
add_test(NAME LammpsPacking.np2
         COMMAND mpirun --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:crumble_lammps_tests>
                 --gtest_filter=LammpsPacking.*:LammpsRanks.* WORKING_DIRECTORY ${run})
set_tests_properties(LammpsTwoBody LammpsPacking.np1 PROPERTIES TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
# The rank waiting for rank 0's reference run yields the core instead of spinning.
set_tests_properties(LammpsPacking.np2 PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_MCA_mpi_yield_when_idle=1")
# The driver as lmp: -in, -var, -log, under mpirun (the pair across the two ranks' boundary).
add_test(NAME LammpsDriver
         COMMAND mpirun --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:crumble-lmp>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/head_on.in -var v 1 -var chi 0.1 -log ${run}/log_driver.lammps
         WORKING_DIRECTORY ${run})
set_tests_properties(LammpsDriver PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "crumble-lmp check passed"
                     FAIL_REGULAR_EXPRESSION "FAILED;ERROR")
# Under AddressSanitizer: no leak check (liblammps and Open MPI keep what they allocate until exit).
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set_tests_properties(LammpsTwoBody LammpsPacking.np1 LammpsPacking.np2 LammpsDriver PROPERTIES
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_MCA_mpi_yield_when_idle=1;ASAN_OPTIONS=detect_leaks=0:detect_stack_use_after_return=1")
endif()
