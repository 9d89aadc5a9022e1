find_package(GTest REQUIRED)
find_package(OpenSSL REQUIRED)  # test_crypto_cache computes its expectations with libcrypto
include(GoogleTest)

# One executable per tests/test_*.cpp, mirroring the modules; each links only the library it
# tests (core by default) and includes only public headers. The CLI and distributed tests run
# the programs, so they link no library of ours.
set(SWARMFORM_TEST_LIBS_test_agents swarmform_agents)
set(SWARMFORM_TEST_LIBS_test_transport swarmform_transport)
set(SWARMFORM_TEST_LIBS_test_crypto_cache swarmform_transport OpenSSL::Crypto)
set(SWARMFORM_TEST_LIBS_test_launch_plan swarmform_launch)
set(SWARMFORM_TEST_LIBS_test_layout swarmform_launch)
set(SWARMFORM_TEST_LIBS_test_node swarmform_node)
set(SWARMFORM_TEST_LIBS_test_cli nlohmann_json::nlohmann_json)
set(SWARMFORM_TEST_LIBS_test_distributed nlohmann_json::nlohmann_json)
set(SWARMFORM_TEST_LIBS_test_realtime nlohmann_json::nlohmann_json)
set(SWARMFORM_TEST_LIBS_test_security swarmform_keystore nlohmann_json::nlohmann_json)
set(SWARMFORM_TEST_LIBS_test_watch swarmform_watch PkgConfig::HTTPLIB)
file(GLOB SWARMFORM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SWARMFORM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(DEFINED SWARMFORM_TEST_LIBS_${name})
    set(libs ${SWARMFORM_TEST_LIBS_${name}})
  else()
    set(libs swarmform_core)
  endif()
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SWARMFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWARMFORM_CLI="$<TARGET_FILE:swarmform>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(name STREQUAL "test_distributed" OR name STREQUAL "test_realtime" OR name STREQUAL "test_security"
     OR name STREQUAL "test_watch")  # dozens of processes
                                                                            # each: one at a time
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()
# The CLI and distributed tests run the programs: build them first.
add_dependencies(test_cli swarmform)
add_dependencies(test_distributed swarmform)
add_dependencies(test_realtime swarmform)
add_dependencies(test_watch swarmform)

# The HTML player in headless Chromium (installed by scripts/setup).
add_test(NAME Browser.PlayerDrawsAndSlides
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_player_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
# 10,000 robots (swarm10000.yaml stopped after 150 steps, so the trajectory keeps every 2nd
# step by size): the player must draw at 30 frames per second or more. Not in the sanitizer
# build: planning 10,000 robots there takes minutes, and the page is the same.
if(NOT SWARMFORM_SANITIZE)
  add_test(NAME Browser.Player10000RobotsAt30Fps
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_player_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/browser_test_10000 ${PROJECT_SOURCE_DIR}/scenarios/swarm10000.yaml 150 30)
  set_tests_properties(Browser.Player10000RobotsAt30Fps PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
set_tests_properties(Browser.PlayerDrawsAndSlides PROPERTIES TIMEOUT 300)

# The live view in headless Chromium during a realtime ZZU run (swarmform run --watch, in a
# network namespace of its own; chromedriver): the step rises, 32 robots and 36 processes are
# shown, two screenshots differ, the end is said. At 10,000 robots (swarm10000.yaml stopped
# after 150 steps, lock step) the page must draw at 30 frames a second or more by its own timer.
add_test(NAME Browser.LiveViewDuringARealtimeRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_live_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser_live_test 152)
set_tests_properties(Browser.LiveViewDuringARealtimeRun PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
if(NOT SWARMFORM_SANITIZE)
  add_test(NAME Browser.LiveView10000RobotsAt30Fps
           COMMAND ${CMAKE_COMMAND} -E env MAX_STEPS=150
                   ${CMAKE_CURRENT_SOURCE_DIR}/browser_live_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/browser_live_test_10000 154
                   ${PROJECT_SOURCE_DIR}/scenarios/swarm10000.yaml 10000 auto 30 --clock lockstep)
  set_tests_properties(Browser.LiveView10000RobotsAt30Fps PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()

# No DDS packet leaves loopback during a mixed-vendor run (needs root and tcpdump).
add_test(NAME Network.NothingLeavesLoopback
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_leak_test.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/no_leak_test 120)
set_tests_properties(Network.NothingLeavesLoopback PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# The multi-host test: three network namespaces on a private /24 (needs root and iproute2).
add_test(NAME Deploy.ThreeNamespacesMatchSim
         COMMAND ${CMAKE_COMMAND} -E env WATCH=1 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/namespaces_test 121 mixed)
set_tests_properties(Deploy.ThreeNamespacesMatchSim PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# Lossy links (nftables drops a share of every namespace's outgoing UDP) and partitions of a
# robot host: the lock step still forms with exit 0 and sim's trajectory; a partition longer
# than --lost-after is exit 1 naming the lost agent, with nothing left running.
set(SWARMFORM_NS_DOMAIN 130)
foreach(loss 50 200)
  foreach(dds cyclonedds fastdds mixed)
    math(EXPR percent "${loss} / 10")
    set(test_name Deploy.Loss${percent}Percent_${dds})
    add_test(NAME ${test_name}
             COMMAND ${CMAKE_COMMAND} -E env LOSS=${loss}
                     ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/loss_${loss}_${dds}
                     ${SWARMFORM_NS_DOMAIN} ${dds})
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
    math(EXPR SWARMFORM_NS_DOMAIN "${SWARMFORM_NS_DOMAIN} + 1")
  endforeach()
endforeach()
# `twins: off` (docs/dds-notes.md 9c): one copy of each sample, and still sim's run at 5 % loss.
add_test(NAME Deploy.Loss5PercentWithoutTwins_cyclonedds
         COMMAND ${CMAKE_COMMAND} -E env LOSS=50 TWINS=off
                 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/loss_50_no_twins 128 cyclonedds)
set_tests_properties(Deploy.Loss5PercentWithoutTwins_cyclonedds PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
add_test(NAME Deploy.PartitionOfOneSecondHeals
         COMMAND ${CMAKE_COMMAND} -E env PARTITION=1
                 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/partition_heals 136 cyclonedds
                 ${PROJECT_SOURCE_DIR}/scenarios/tests/uncc600_short.yaml 2)
add_test(NAME Deploy.PartitionLongerThanLostAfterIsExit1
         COMMAND ${CMAKE_COMMAND} -E env PARTITION=4 LOST=1
                 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/partition_lost 137 cyclonedds
                 ${PROJECT_SOURCE_DIR}/scenarios/tests/uncc600_slow.yaml 2)
# DDS-Security across hosts, for each vendor: a key set for the plan, sim's trajectory, the
# wire between the hosts without scenario text; with Cyclone DDS a secured watcher on host a
# (a secured Fast DDS watcher misses about one ZZU run in three across hosts: the run is over
# in about a second, before its handshakes are; docs/watch.md).
add_test(NAME Deploy.SecureThreeNamespacesMatchSim_cyclonedds
         COMMAND ${CMAKE_COMMAND} -E env SECURE=1 WATCH=1
                 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/namespaces_secure_cyc 138 cyclonedds)
add_test(NAME Deploy.SecureThreeNamespacesMatchSim_fastdds
         COMMAND ${CMAKE_COMMAND} -E env SECURE=1
                 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/namespaces_secure_fast 139 fastdds)
set_tests_properties(Deploy.SecureThreeNamespacesMatchSim_cyclonedds Deploy.SecureThreeNamespacesMatchSim_fastdds
                     Deploy.PartitionOfOneSecondHeals Deploy.PartitionLongerThanLostAfterIsExit1
                     PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# The same at swarm scale: 2,000 robots of 20 groups on four namespaces (the coordinator and the
# group agents on one, whole groups on each of three robot hosts), the whole formation: dealt
# out as `swarmform plan --robot-hosts` does, and in turn (every host's robots everywhere, the
# most neighbours across hosts). About 10 s each here; not in the sanitizer build, whose
# ManyCells test runs the same protocol at 600.
if(NOT SWARMFORM_SANITIZE)
  add_test(NAME Deploy.FourNamespaces2000RobotsMatchSim
           COMMAND ${CMAKE_COMMAND} -E env WATCH=1 ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/namespaces4_test 123 cyclonedds
                   ${PROJECT_SOURCE_DIR}/scenarios/swarm2000.yaml 3)
  add_test(NAME Deploy.FourNamespaces2000RobotsDealtInTurnMatchSim
           COMMAND ${CMAKE_COMMAND} -E env DEAL=turns ${PROJECT_SOURCE_DIR}/deploy/test_namespaces.sh $<TARGET_FILE:swarmform> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/namespaces4_turns_test 124 cyclonedds
                   ${PROJECT_SOURCE_DIR}/scenarios/swarm2000.yaml 3)
  set_tests_properties(Deploy.FourNamespaces2000RobotsMatchSim
                       Deploy.FourNamespaces2000RobotsDealtInTurnMatchSim
                       PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()

# DDS-Security: key sets (unit), secure runs of each vendor against sim, intruders, the wire.
add_executable(intruder intruder.cpp)
target_link_libraries(intruder PRIVATE swarmform_transport CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
set_target_properties(intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(test_security swarmform intruder)
target_compile_definitions(test_security PRIVATE SWARMFORM_INTRUDER="$<TARGET_FILE:intruder>")
