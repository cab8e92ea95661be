find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE CRUMBLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(crumble_tests ${CRUMBLE_TEST_SOURCES})
target_include_directories(crumble_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crumble_tests PRIVATE crumble_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(crumble_tests PRIVATE
  CRUMBLE_BINARY="$<TARGET_FILE:crumble>"
  CRUMBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(crumble_tests crumble)
gtest_discover_tests(crumble_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
