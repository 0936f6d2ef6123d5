# test_nsga3 checks the nsga3 plugin's reference directions, normalisation, association and
# niching directly, so it compiles those sources (and links GSL for the intercepts' LU solve);
# the whole optimizer it loads as a plugin.
if(TARGET test_nsga3)
  add_dependencies(test_nsga3 tn_plugin_nsga3)
  set(d ${CMAKE_SOURCE_DIR}/plugins/optimizer/nsga3)
  target_sources(test_nsga3 PRIVATE ${d}/refdirs.c ${d}/niching.c)
  target_include_directories(test_nsga3 PRIVATE ${d})
  target_link_libraries(test_nsga3 PRIVATE tn_gsl_cblas)
endif()
