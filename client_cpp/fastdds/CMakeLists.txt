# rds-fastdds: rds-server's client on eProsima Fast DDS 2.9 (Debian libfastrtps-dev), its wire types generated
# by fastddsgen (Debian fastddsgen) from the same idl/rds.idl Cyclone's idlc reads: the second DDS vendor on
# the wire (docs/wire.md). Off with -DRDS_FASTDDS=OFF.
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_files ${gen}/rds.cxx ${gen}/rds.h ${gen}/rdsPubSubTypes.cxx ${gen}/rdsPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${FASTDDSGEN} -replace -d ${gen} ${PROJECT_SOURCE_DIR}/idl/rds.idl > ${gen}/fastddsgen.log
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/rds.idl
  COMMENT "fastddsgen: the Fast DDS wire types from idl/rds.idl")
add_library(rds_fastdds_types STATIC ${gen}/rds.cxx ${gen}/rdsPubSubTypes.cxx)
target_compile_options(rds_fastdds_types PRIVATE -w)  # (generated code)
target_include_directories(rds_fastdds_types SYSTEM PUBLIC ${gen})
target_link_libraries(rds_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(rds-fastdds main.cpp fast_client.cpp fast_wire.cpp)
target_link_libraries(rds-fastdds PRIVATE rds_fastdds_types rds_session rds_security_file rds_cli_util)
target_include_directories(rds-fastdds PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(rds-fastdds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
