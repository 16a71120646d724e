# cairn_add_library(<name> SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
#   The library target cairn_<name> (file libcairn_<name>, alias and exported name cairn::<name>),
#   static or shared as BUILD_SHARED_LIBS says. Its public headers are <dir>/include/ (when the
#   folder exists): used from the source tree while building, installed to include/ and used from
#   there by the exported target. Installed with the export set cairnTargets (cmake/Install.cmake).
function(cairn_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target cairn_${name})
  add_library(${target} ${L_SOURCES})
  add_library(cairn::${name} ALIAS ${target})
  # SONAME libcairn_<name>.so.<major>.<minor>: the API may change with every minor version.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
  endif()
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  install(TARGETS ${target} EXPORT cairnTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
endfunction()

# cairn_internal_target(<target>...): INTERFACE targets that wrap a dependency without an imported
# target of its own (cairn_pcl, cairn_ompl, cairn_bullet_double) and that libraries link PRIVATE.
# A shared library hides them; a static library's users must link them too, so a static build
# exports them (cairnConfig.cmake then finds their packages, see cairnConfig.cmake.in).
function(cairn_internal_target)
  if(NOT BUILD_SHARED_LIBS)
    install(TARGETS ${ARGN} EXPORT cairnTargets)
  endif()
endfunction()
