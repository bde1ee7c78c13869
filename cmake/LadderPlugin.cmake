# ladder_add_plugin(<name> KIND <controller|world|solver> SOURCES <src>... [LINK <targets>...]
#                   [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds one plugin as a shared library named <name>.so in the plugin folder of the build tree
# (<build>/lib/ladder/plugins unless OUTPUT_DIRECTORY is given), compiled against the SDK headers
# only, and installs it into <prefix>/lib/ladder/plugins (unless NO_INSTALL). The CMake target is
# ladder_plugin_<name>. Only the entry symbol is exported (hidden visibility), so plugins never
# clash with each other or with the host when loaded with RTLD_LOCAL. The same function serves the
# ladder tree and, through find_package(Ladder), a user's own project.
function(ladder_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "KIND;OUTPUT_DIRECTORY" "SOURCES;LINK" ${ARGN})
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
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    # CMake's empty build type passes no -O at all: the plugin would run many times slower, and
    # ladder would say so at every run.
    message(WARNING "ladder_add_plugin(${name}): no CMAKE_BUILD_TYPE is set, so the plugin is "
                    "built without optimisation; configure with -DCMAKE_BUILD_TYPE=Release")
  endif()
  set(target ladder_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Ladder::sdk ${ARG_LINK})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LADDER_PLUGIN_KIND ${ARG_KIND})
  target_compile_definitions(${target} PRIVATE LADDER_PLUGIN_KIND_NAME="${ARG_KIND}")
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION lib/ladder/plugins COMPONENT plugins)
  endif()
endfunction()
