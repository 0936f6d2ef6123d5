# libtentacle: every core/*.c; the tentacle command: every core/cli/*.c.
file(GLOB TN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(SORT TN_CORE_SOURCES)
add_library(tentacle SHARED ${TN_CORE_SOURCES})
target_include_directories(tentacle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(tentacle SYSTEM PUBLIC $<BUILD_INTERFACE:${GSL_INCLUDE_DIRS}>)
target_link_libraries(tentacle
  PUBLIC m
  PRIVATE tn_gsl PkgConfig::INIH PkgConfig::SQLITE PkgConfig::JANSSON PkgConfig::NLOPT
          PkgConfig::LAPACKE Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(tentacle PRIVATE
  TN_VERSION="${PROJECT_VERSION}"
  TN_BUILD_PLUGIN_DIR="${TN_PLUGIN_BUILD_DIR}"
  TN_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}"
  TN_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/tentacle/plugins")
if(PLPLOT_FOUND)
  target_link_libraries(tentacle PRIVATE PkgConfig::PLPLOT)
  target_compile_definitions(tentacle PRIVATE TN_HAVE_PLPLOT=1)
endif()
if(GIFLIB_FOUND)
  target_link_libraries(tentacle PRIVATE PkgConfig::GIFLIB)
  target_compile_definitions(tentacle PRIVATE TN_HAVE_GIFLIB=1)
endif()
if(TN_HAVE_MPI)
  target_link_libraries(tentacle PRIVATE MPI::MPI_C)
  target_compile_definitions(tentacle PRIVATE TN_HAVE_MPI=1)
endif()
set_target_properties(tentacle PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

file(GLOB TN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
list(SORT TN_CLI_SOURCES)
add_executable(tentacle_cli ${TN_CLI_SOURCES})
set_target_properties(tentacle_cli PROPERTIES OUTPUT_NAME tentacle
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(tentacle_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tentacle_cli PRIVATE tentacle tn_gsl PkgConfig::JANSSON m)

install(TARGETS tentacle EXPORT tentacleTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_target_properties(tentacle_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS tentacle_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
