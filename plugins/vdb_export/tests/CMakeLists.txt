# The OpenVDB tests: their own binary, so that tests/hfx_tests never compiles OpenVDB.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB HFX_VDB_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
add_executable(hfx_vdb_tests ${HFX_VDB_TEST_SOURCES})
target_link_libraries(hfx_vdb_tests PRIVATE hfx_vdb hfx_core hfx_color OpenVDB::openvdb GTest::gtest GTest::gtest_main)
target_include_directories(hfx_vdb_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_compile_options(hfx_vdb_tests PRIVATE ${HFX_WARNINGS})
target_compile_definitions(hfx_vdb_tests PRIVATE
  HFX_SHARED_DIR="${HFX_SHARED_DIR}"
  HFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(hfx_vdb_tests TEST_PREFIX "vdb." DISCOVERY_TIMEOUT 60)
