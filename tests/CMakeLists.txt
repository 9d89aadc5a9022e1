find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tests/test_*.cpp, mirroring the modules of core/.
file(GLOB SWARMFORM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SWARMFORM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE swarmform_core swarmform_agents swarmform_transport GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(${name} PRIVATE
    SWARMFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWARMFORM_CLI="$<TARGET_FILE:swarmform>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(name STREQUAL "test_distributed")  # dozens of processes each: one at a time
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The HTML player in headless Chromium (installed by scripts/setup).
add_test(NAME Browser.PlayerDrawsAndSlides
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_player_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
set_tests_properties(Browser.PlayerDrawsAndSlides PROPERTIES TIMEOUT 300)

# No DDS packet leaves loopback during a mixed-vendor run (needs root and tcpdump).
add_test(NAME Network.NothingLeavesLoopback
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_leak_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/no_leak_test 120)
set_tests_properties(Network.NothingLeavesLoopback PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# The multi-host test: three network namespaces on a private /24 (needs root and iproute2).
add_test(NAME Deploy.ThreeNamespacesMatchSim
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/namespaces_test 121 mixed)
set_tests_properties(Deploy.ThreeNamespacesMatchSim PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# The launch plan reader lives in swarmform_launch, which the other tests do not need.
target_link_libraries(test_launch_plan PRIVATE swarmform_launch)
