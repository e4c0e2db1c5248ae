find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB HFX_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
# The fuzz targets' one-input functions (fuzz/), run on their seeds and on every finding
# (fuzz/regressions/) by fuzz_regressions_test.cpp; fuzz_mesh.cpp is hfx_mesh_tests'.
set(HFX_FUZZ_CHECKS model_check.cpp fuzz_parse.cpp fuzz_eval.cpp fuzz_vm.cpp fuzz_capi.cpp fuzz_pov.cpp)
list(TRANSFORM HFX_FUZZ_CHECKS PREPEND ${CMAKE_SOURCE_DIR}/fuzz/)
add_executable(hfx_tests ${HFX_TEST_SOURCES} ${HFX_FUZZ_CHECKS})
set_source_files_properties(${HFX_FUZZ_CHECKS} PROPERTIES COMPILE_DEFINITIONS HFX_FUZZ_NO_MAIN=1)
target_include_directories(hfx_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_link_libraries(hfx_tests PRIVATE hfx_core GTest::gtest GTest::gtest_main)
target_link_libraries(hfx_tests PRIVATE hfx_color hfx_povray)
target_include_directories(hfx_tests PRIVATE ${CMAKE_SOURCE_DIR}/core/src ${CMAKE_SOURCE_DIR}/plugins/povray/src)
target_compile_options(hfx_tests PRIVATE ${HFX_WARNINGS})
target_compile_definitions(hfx_tests PRIVATE
  HFX_SHARED_DIR="${HFX_SHARED_DIR}"
  HFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HFX_CLI="$<TARGET_FILE:hfx_cli>")
add_dependencies(hfx_tests hfx_cli)
gtest_discover_tests(hfx_tests DISCOVERY_TIMEOUT 60)
# The sanitizer builds (scripts/sanitize.sh) run the tests that need only the core from a
# binary of their own (ctest names core.*), so they do not build the hosts' libraries
# (OpenVDB, OpenMesh, OCIO: most of a sanitized build's time) for them.
if(HFX_SANITIZE)
  set(HFX_CORE_TEST_SOURCES ${HFX_TEST_SOURCES})
  list(FILTER HFX_CORE_TEST_SOURCES EXCLUDE REGEX "/(capi_host|capi|color|color_model|povray|fuzz_regressions)_test\\.cpp$")
  add_executable(hfx_core_tests ${HFX_CORE_TEST_SOURCES})
  target_link_libraries(hfx_core_tests PRIVATE hfx_core GTest::gtest GTest::gtest_main)
  target_include_directories(hfx_core_tests PRIVATE ${CMAKE_SOURCE_DIR}/core/src)
  target_compile_options(hfx_core_tests PRIVATE ${HFX_WARNINGS})
  target_compile_definitions(hfx_core_tests PRIVATE HFX_SHARED_DIR="${HFX_SHARED_DIR}" HFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(hfx_core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 120)
  # The rest of tests/ (ctest names host.*): the C API (libhfx.so, as its users call it), the
  # colour module, the POV-Ray translator and the fuzz targets' checks on their findings.
  set(HFX_HOST_TEST_SOURCES ${HFX_TEST_SOURCES})
  list(FILTER HFX_HOST_TEST_SOURCES INCLUDE REGEX "/(capi_host|capi|color|color_model|povray|fuzz_regressions)_test\\.cpp$")
  add_executable(hfx_host_tests ${HFX_HOST_TEST_SOURCES} ${HFX_FUZZ_CHECKS})
  target_include_directories(hfx_host_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz ${CMAKE_SOURCE_DIR}/core/src
                             ${CMAKE_SOURCE_DIR}/plugins/povray/src)
  target_link_libraries(hfx_host_tests PRIVATE hfx hfx_core hfx_color hfx_povray GTest::gtest GTest::gtest_main)
  target_compile_options(hfx_host_tests PRIVATE ${HFX_WARNINGS})
  target_compile_definitions(hfx_host_tests PRIVATE HFX_SHARED_DIR="${HFX_SHARED_DIR}" HFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(hfx_host_tests TEST_PREFIX "host." DISCOVERY_TIMEOUT 120)
endif()
# The TSan build runs the threaded samplers' tests from a smaller binary still.
if(HFX_SANITIZE STREQUAL "thread")
  add_executable(hfx_thread_tests box_sampler_test.cpp bounds_test.cpp region_test.cpp interval_test.cpp)
  target_link_libraries(hfx_thread_tests PRIVATE hfx_core GTest::gtest GTest::gtest_main)
  target_compile_options(hfx_thread_tests PRIVATE ${HFX_WARNINGS})
  target_compile_definitions(hfx_thread_tests PRIVATE HFX_SHARED_DIR="${HFX_SHARED_DIR}" HFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(hfx_thread_tests TEST_PREFIX "threads." DISCOVERY_TIMEOUT 60)
  # That TSan sees both a race in a task body and oneTBB's hand-offs (tsan/tsan_canary.cpp).
  add_executable(hfx_tsan_canary tsan/tsan_canary.cpp)
  target_link_libraries(hfx_tsan_canary PRIVATE hfx_core)
  target_compile_options(hfx_tsan_canary PRIVATE ${HFX_WARNINGS})
  add_dependencies(hfx_thread_tests hfx_tsan_canary)
  add_test(NAME threads.tsan_reports_a_race_in_a_task_body COMMAND hfx_tsan_canary race)
  set_tests_properties(threads.tsan_reports_a_race_in_a_task_body PROPERTIES
                       PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race")
  add_test(NAME threads.tsan_sees_onetbbs_hand_offs COMMAND hfx_tsan_canary handoff)
  set_tests_properties(threads.tsan_sees_onetbbs_hand_offs PROPERTIES FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
endif()

# Command-line tests (shell scripts: tests/cli/*.sh), each a ctest case.
file(GLOB HFX_CLI_TESTS CONFIGURE_DEPENDS cli/*.sh)
foreach(script ${HFX_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:hfx_cli> ${CMAKE_SOURCE_DIR} ${HFX_SHARED_DIR})
endforeach()
# The full-disk test mounts a small tmpfs (root): skipped, exit 77, where it cannot.
set_tests_properties(cli.cli_full_disk PROPERTIES SKIP_RETURN_CODE 77)
# hfx farm slurm on a real single-node Slurm the test starts and stops itself (root and the
# slurm packages of scripts/setup.sh; skipped, exit 77, where it cannot start one). It holds
# the machine's two CPUs for its job arrays.
add_test(NAME farm.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/farm_test.sh $<TARGET_FILE:hfx_cli>
         ${CMAKE_SOURCE_DIR} ${HFX_SHARED_DIR} $<TARGET_FILE:hfx>)
set_tests_properties(farm.slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL ON)
# The C API tests call libhfx.so itself, as its users do.
target_link_libraries(hfx_tests PRIVATE hfx)

# POV-Ray tests (tests/pov/*.sh, real POV-Ray 3.7 headless): each a ctest case `pov.NAME`.
add_executable(hfx_pov_mask pov/pov_mask.cpp)
target_link_libraries(hfx_pov_mask PRIVATE hfx_core)
target_compile_options(hfx_pov_mask PRIVATE ${HFX_WARNINGS})
file(GLOB HFX_POV_TESTS CONFIGURE_DEPENDS pov/*.sh)
foreach(script ${HFX_POV_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME pov.${name} COMMAND bash ${script} $<TARGET_FILE:hfx_cli> ${CMAKE_SOURCE_DIR} ${HFX_SHARED_DIR}
           $<TARGET_FILE:hfx_pov_mask>)
endforeach()

# The per-level batch objects share no code with the rest of the program (see the script).
add_test(NAME simd.level_objects_share_no_code
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_symbols.sh "$<TARGET_OBJECTS:hfx_core>")

# The Python package (python/hfx over libhfx.so) with Debian's python3-pytest.
# No function over 100 lines in the project's C++ (scripts/long_functions.py).
add_test(NAME lint.function_length COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/long_functions.py --check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME python.pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
                     "HFX_LIBRARY=$<TARGET_FILE:hfx>;HFX_CLI=$<TARGET_FILE:hfx_cli>;HFX_BINARY=$<TARGET_FILE:hfx_cli>")
add_dependencies(hfx_tests hfx)

# The Blender add-on in headless Blender (tests/blender/addon.sh): blender.addon.
add_test(NAME blender.addon COMMAND bash ${CMAKE_SOURCE_DIR}/tests/blender/addon.sh $<TARGET_FILE:hfx_cli>
         ${CMAKE_SOURCE_DIR} ${HFX_SHARED_DIR} ${CMAKE_BINARY_DIR}/hfx_blender.zip)
set_tests_properties(blender.addon PROPERTIES SKIP_RETURN_CODE 77)

# The gallery (docs/gallery.md) at 160 x 120 against tests/gallery/ref by ΔE in Lab; a
# failing image's difference goes to build/gallery_diff.
add_test(NAME gallery.figures COMMAND bash ${CMAKE_SOURCE_DIR}/tests/gallery/gallery_test.sh $<TARGET_FILE:hfx_cli>
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/hfx_blender.zip ${CMAKE_BINARY_DIR}/gallery_diff)
set_tests_properties(gallery.figures PROPERTIES SKIP_RETURN_CODE 77)

# The install tree (tests/install): cmake --install into a temporary prefix, then the
# installed hfx, a C program over pkg-config, a C++ program over find_package(hfx) and the
# Python package from there.
add_test(NAME install.tree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                                   ${CMAKE_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_C_COMPILER})
# The Debian package (cpack -G DEB): its Depends, its files, the unpacked tree running.
find_program(HFX_CPACK cpack HINTS ${CMAKE_COMMAND}/..)
add_test(NAME install.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${CMAKE_BINARY_DIR}
                                  ${CMAKE_SOURCE_DIR} ${HFX_CPACK})

# The core's folders include only the layers below them (tests/layers.sh).
add_test(NAME tidy.layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${CMAKE_SOURCE_DIR})
