# The DDS layer: the only place with DDS headers. Code for both vendors is generated from
# idl/swarm.idl at build time (never committed) and both backends are linked in; the vendor
# is chosen at run time.
set(SWARMFORM_IDL ${PROJECT_SOURCE_DIR}/idl/swarm.idl)

# Fast DDS 2.9: fastddsgen. Its own folder, because idlc also writes a swarm.h.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(FAST_GEN ${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen)
set(FAST_GEN_SRCS ${FAST_GEN}/swarm.cxx ${FAST_GEN}/swarmPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${FAST_GEN_SRCS} ${FAST_GEN}/swarm.h ${FAST_GEN}/swarmPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FAST_GEN}
  COMMAND ${FASTDDSGEN} -replace -d ${FAST_GEN} ${SWARMFORM_IDL} > ${FAST_GEN}/fastddsgen.log
  DEPENDS ${SWARMFORM_IDL}
  COMMENT "fastddsgen idl/swarm.idl"
  VERBATIM)
add_library(swarmform_fast_types STATIC ${FAST_GEN_SRCS})
target_include_directories(swarmform_fast_types SYSTEM PUBLIC ${FAST_GEN})
target_link_libraries(swarmform_fast_types PUBLIC fastrtps fastcdr)
target_compile_options(swarmform_fast_types PRIVATE -w)  # generated code

# Cyclone DDS 0.10: idlc, XCDR1-compatible final types.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET swarmform_cyclone_types FILES ${SWARMFORM_IDL} DEFAULT_EXTENSIBILITY final)

# DDS-Security key sets: OpenSSL only, no DDS (the swarmform CLI makes them).
find_package(OpenSSL REQUIRED)
add_library(swarmform_keystore STATIC src/keystore.cpp)
target_include_directories(swarmform_keystore PUBLIC include PRIVATE src)
target_link_libraries(swarmform_keystore PUBLIC swarmform_agents PRIVATE OpenSSL::Crypto fmt::fmt)

add_library(swarmform_transport STATIC src/bus.cpp src/fast_bus.cpp src/cyclone_bus.cpp
                                       src/crypto_cache.cpp)
target_include_directories(swarmform_transport PUBLIC include PRIVATE src)
target_link_libraries(swarmform_transport PUBLIC swarmform_agents swarmform_keystore
                      PRIVATE swarmform_fast_types swarmform_cyclone_types CycloneDDS::ddsc Threads::Threads
                              OpenSSL::Crypto ${CMAKE_DL_LIBS})
# src/crypto_cache.cpp: programs export its OpenSSL functions, so that the DDS libraries'
# calls bind to them (also the Cyclone DDS plugins, which are loaded later).
target_link_options(swarmform_transport INTERFACE
                    "LINKER:--export-dynamic-symbol=EVP_PKEY_new_mac_key"
                    "LINKER:--export-dynamic-symbol=EVP_aes_128_gcm"
                    "LINKER:--export-dynamic-symbol=EVP_aes_256_gcm"
                    "LINKER:--export-dynamic-symbol=EVP_sha256"
                    "LINKER:--export-dynamic-symbol=EVP_DigestSignInit")
