# ladder_add_plugin(<name> KIND <controller|world|solver> SOURCES <src>... [LINK <targets>...])
#
# Builds one plugin as a shared library named <name>.so in the plugin folder of the build tree
# (<build>/lib/ladder/plugins), compiled against the SDK headers only. The CMake target is
# ladder_plugin_<name>. Only the entry symbol is exported (hidden visibility), so plugins never
# clash with each other or with the host when loaded with RTLD_LOCAL.
function(ladder_add_plugin name)
  cmake_parse_arguments(ARG "" "KIND;OUTPUT_DIRECTORY" "SOURCES;LINK" ${ARGN})
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "ladder_add_plugin: '${name}' is not an identifier")
  endif()
  if(NOT ARG_KIND MATCHES "^(controller|world|solver)$")
    message(FATAL_ERROR "ladder_add_plugin(${name}): KIND must be controller, world or solver")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "ladder_add_plugin(${name}): SOURCES is required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(DEFINED LADDER_PLUGIN_OUTPUT_DIR)
      set(ARG_OUTPUT_DIRECTORY ${LADDER_PLUGIN_OUTPUT_DIR})
    else()
      set(ARG_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/ladder/plugins)
    endif()
  endif()
  set(target ladder_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET ladder::sdk)
    target_link_libraries(${target} PRIVATE ladder::sdk ${ARG_LINK})
  else()
    target_link_libraries(${target} PRIVATE ladder_sdk ${ARG_LINK})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LADDER_PLUGIN_KIND ${ARG_KIND})
  target_compile_definitions(${target} PRIVATE LADDER_PLUGIN_KIND_NAME="${ARG_KIND}")
endfunction()
