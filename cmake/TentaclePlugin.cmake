# tn_add_plugin(NAME SOURCES a.c b.c [LIBS lib...] [NOINSTALL])
# A plugin: a MODULE library named NAME.so in build/plugins, hidden visibility, linked to
# libtentacle, installed into <libdir>/tentacle/plugins.
function(tn_add_plugin name)
  cmake_parse_arguments(P "NOINSTALL" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  set(target tn_plugin_${name})
  string(REPLACE "-" "_" target ${target})
  add_library(${target} MODULE ${P_SOURCES})
  set(out ${TN_PLUGIN_BUILD_DIR})
  if(P_OUTPUT_DIR)
    set(out ${P_OUTPUT_DIR})
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${out} C_VISIBILITY_PRESET hidden)
  target_link_libraries(${target} PRIVATE tentacle ${P_LIBS})
  if(NOT P_NOINSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${TN_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
