cmake_minimum_required(VERSION 3.25)
project(swarmdds_proto LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 11)

set(SWARM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl)

# ---------------- Fast DDS 2.9 (fastddsgen 2.3.0) ----------------
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# Own sub-directory: both generators emit a file called swarm.h.
set(FAST_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen)
set(FAST_GEN_SRCS ${FAST_GEN_DIR}/swarm.cxx ${FAST_GEN_DIR}/swarmPubSubTypes.cxx)
set(FAST_GEN_HDRS ${FAST_GEN_DIR}/swarm.h ${FAST_GEN_DIR}/swarmPubSubTypes.h)
add_custom_command(
  OUTPUT ${FAST_GEN_SRCS} ${FAST_GEN_HDRS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FAST_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${FAST_GEN_DIR} ${SWARM_IDL}
  DEPENDS ${SWARM_IDL}
  COMMENT "fastddsgen swarm.idl"
  VERBATIM)
add_library(swarm_fast_types STATIC ${FAST_GEN_SRCS} ${FAST_GEN_HDRS})
target_include_directories(swarm_fast_types PUBLIC ${FAST_GEN_DIR})
target_link_libraries(swarm_fast_types PUBLIC fastrtps fastcdr)

foreach(p fast_pub fast_sub fast_disc)
  add_executable(${p} ${p}.cpp)
  target_link_libraries(${p} PRIVATE swarm_fast_types)
endforeach()

# ---------------- Cyclone DDS 0.10 (idlc, C API) ----------------
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET swarm_cyclone_types FILES swarm.idl DEFAULT_EXTENSIBILITY final)

foreach(p cyc_pub cyc_sub cyc_disc)
  add_executable(${p} ${p}.c)
  target_link_libraries(${p} PRIVATE swarm_cyclone_types CycloneDDS::ddsc)
endforeach()
