# The surrogate suites need the plugins built; test_gp also checks the gp plugin's
# log-likelihood gradient directly, so it compiles the plugin's likelihood source and links
# what that source needs (LAPACKE).
foreach(t test_mlp test_gp test_surr)
  if(TARGET ${t})
    add_dependencies(${t} tn_plugin_mlp tn_plugin_gp)
  endif()
endforeach()
if(TARGET test_gp)
  target_sources(test_gp PRIVATE ${CMAKE_SOURCE_DIR}/plugins/surrogate/gp/gp_lik.c)
  target_include_directories(test_gp PRIVATE ${CMAKE_SOURCE_DIR}/plugins/surrogate/gp)
  target_link_libraries(test_gp PRIVATE PkgConfig::LAPACKE PkgConfig::OPENBLAS)
endif()
