# Interface types: DDS types (IDL -> fastddsgen) and protobuf messages (scenario files, records).
# Generated sources live in the build tree only.

# --- DDS types ----------------------------------------------------------------------------------
set(ARMLOOP_IDL_FILES armloop)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(idl_sources "")
set(idl_headers "")
foreach(idl ${ARMLOOP_IDL_FILES})
  set(outs ${gen_dir}/idl/${idl}.cxx ${gen_dir}/idl/${idl}PubSubTypes.cxx)
  set(hdrs ${gen_dir}/idl/${idl}.h ${gen_dir}/idl/${idl}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${outs} ${hdrs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/idl
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${gen_dir}/idl ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
    COMMENT "fastddsgen ${idl}.idl"
    VERBATIM)
  list(APPEND idl_sources ${outs})
  list(APPEND idl_headers ${hdrs})
endforeach()

# No -typeobject: with TypeObjects registered, Fast DDS 2.9 announces TYPE_INFORMATION that Cyclone
# DDS 0.10 rejects (it then matches no armloop endpoint). They were for an SQL content filter on
# joint, which partitions replaced, and for introspection, which no armloop tool uses; types are
# matched by name, as every vendor can (docs/interfaces.md, "Other vendors").
# Generated code is not ours: no -Werror on it, and its headers are SYSTEM for consumers.
add_library(dds_types ${idl_sources})
add_library(armloop::dds_types ALIAS dds_types)
set_target_properties(dds_types PROPERTIES EXPORT_NAME dds_types POSITION_INDEPENDENT_CODE ON)
target_include_directories(dds_types SYSTEM PUBLIC
  $<BUILD_INTERFACE:${gen_dir}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/armloop>)
target_link_libraries(dds_types PUBLIC fastrtps fastcdr)
install(TARGETS dds_types EXPORT armloopTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${idl_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armloop/idl)

# --- protobuf messages --------------------------------------------------------------------------
set(ARMLOOP_PROTO_FILES scenario record sweep summary)
set(proto_sources "")
set(proto_headers "")
foreach(proto ${ARMLOOP_PROTO_FILES})
  set(src ${gen_dir}/idl/${proto}.pb.cc)
  set(hdr ${gen_dir}/idl/${proto}.pb.h)
  add_custom_command(
    OUTPUT ${src} ${hdr}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/idl
    COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR} --cpp_out=${gen_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto protobuf::protoc
    COMMENT "protoc ${proto}.proto"
    VERBATIM)
  list(APPEND proto_sources ${src})
  list(APPEND proto_headers ${hdr})
endforeach()

add_library(proto_types ${proto_sources})
add_library(armloop::proto_types ALIAS proto_types)
set_target_properties(proto_types PROPERTIES EXPORT_NAME proto_types POSITION_INDEPENDENT_CODE ON)
target_include_directories(proto_types SYSTEM PUBLIC
  $<BUILD_INTERFACE:${gen_dir}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/armloop>)
target_link_libraries(proto_types PUBLIC protobuf::libprotobuf)
install(TARGETS proto_types EXPORT armloopTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${proto_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armloop/idl)
install(FILES armloop.idl scenario.proto record.proto sweep.proto summary.proto
        DESTINATION ${CMAKE_INSTALL_DATADIR}/armloop/idl)
