# Two libraries and the command, from explicit source lists (add a new core file here):
# - libtentacle (target tentacle): the plugin runtime that plugins link: errors, logging and
#   the context, options, status codes, random streams, the kinds' contracts, Pareto tools
#   (constrained domination too), the evolutionary variation operators, the optimizer result
#   and the surrogate save/load helpers;
# - libtentacle-host (target tentacle_host, from the objects tentacle_host_objects that the
#   command links too, below): what the command uses to run a study: the loader
#   and registry, instances, configuration and runtime, simulations, the evaluator and MPI, the
#   store, the surrogate wrapper, the report and plots, with four modules of its own that it
#   loads only when needed (lib/tentacle/): tentacle-store.so (the sample store: SQLite),
#   tentacle-plot.so (the figures: PLplot, giflib), tentacle-nlopt.so (NLopt, for the
#   acquisition's local search and the refinement on the model) and tentacle-mpi.so (every MPI
#   call: libmpi, under an MPI launcher only);
# - the tentacle command (target tentacle_cli).
set(TN_RUNTIME_SOURCES
  context.c
  kind.c
  options.c
  optresult.c
  pareto.c
  pareto_constrained.c
  pareto_hv.c
  rng.c
  status.c
  surr_io.c
  text_width.c
  variation.c)
set(TN_HOST_SOURCES
  acq_batch.c
  acq_ehvi2d.c
  acq_mc.c
  acq_parego.c
  anim_opts.c
  backend_mpi.c
  backend_threads.c
  config.c
  constraints.c
  doe.c
  evaluator.c
  fileguard.c
  host_module.c
  instance.c
  jobqueue.c
  json_lazy.c
  model_problem.c
  mpi_world.c
  nlopt_module.c
  objectives.c
  outdir.c
  output_names.c
  plot_module.c
  plugin_cache.c
  plugin_snapshot.c
  progress.c
  registry.c
  report.c
  report_csv.c
  runtime.c
  runtime_tables.c
  si_units.c
  sim.c
  space_problem.c
  store_module.c
  study.c
  study_con.c
  study_final.c
  study_refine.c
  front_gaps.c
  refine_search.c
  study_select.c
  study_warm.c
  surr.c
  surr_features.c)
# the plot module (tentacle-plot.so): the figures, with PLplot and giflib
set(TN_PLOT_MODULE_SOURCES
  gif.c
  plot.c
  plot_best.c
  plot_hvcurve.c
  plot_io.c
  plot_panels.c
  plot_sim.c
  plot_wp.c)
# the store module (tentacle-store.so): the sample store, with SQLite
set(TN_STORE_MODULE_SOURCES
  store.c)
# the NLopt module (tentacle-nlopt.so): NLopt's functions for the host's own searches
set(TN_NLOPT_MODULE_SOURCES
  nlopt_fns.c)
# the MPI module (tentacle-mpi.so), built when MPI is found
set(TN_MPI_MODULE_SOURCES
  mpi_module.c)
set(TN_CLI_SOURCES
  cli/bench_csv.c
  cli/bench_curve.c
  cli/bench_designs.c
  cli/bench_fronts.c
  cli/cmd_bench.c
  cli/cmd_bench_integrators.c
  cli/cmd_bench_optimizers.c
  cli/cmd_bench_studies.c
  cli/cmd_check_plugin.c
  cli/cmd_config.c
  cli/cmd_doe.c
  cli/cmd_fit.c
  cli/fit_folds.c
  cli/cmd_plot.c
  cli/cmd_plugins.c
  cli/cmd_report.c
  cli/cmd_run.c
  cli/cmd_simulate.c
  cli/common.c
  cli/main.c
  cli/prefault.c)

add_library(tentacle SHARED ${TN_RUNTIME_SOURCES})
target_include_directories(tentacle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tentacle PUBLIC m PRIVATE tn_gsl)
target_compile_definitions(tentacle PRIVATE TN_VERSION="${PROJECT_VERSION}")
set_target_properties(tentacle PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The host's objects are compiled once and linked twice: into libtentacle-host (for the tests,
# the fuzzers and programs that embed tentacle) and into the command itself, so that a start of
# the command maps one shared object fewer (issue 17). No process has both: the command does not
# link libtentacle-host, and the host's modules (tentacle-store.so, tentacle-plot.so) do not
# NEED it; they take the host's functions from the program that loads them (the command, which
# exports them, or a program linked with libtentacle-host).
add_library(tentacle_host_objects OBJECT ${TN_HOST_SOURCES})
target_include_directories(tentacle_host_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(tentacle_host_objects SYSTEM PUBLIC $<BUILD_INTERFACE:${GSL_INCLUDE_DIRS}>)
# NLopt's header only: its library is linked by the module tentacle-nlopt.so (below)
target_include_directories(tentacle_host_objects SYSTEM PRIVATE ${NLOPT_INCLUDE_DIRS})
target_compile_definitions(tentacle_host_objects PRIVATE
  TN_VERSION="${PROJECT_VERSION}"
  TN_BUILD_PLUGIN_DIR="${TN_PLUGIN_BUILD_DIR}"
  TN_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}"
  TN_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/tentacle/plugins")
# jansson: its header only; libjansson is loaded on the first JSON call (json_lazy.c)
set(TN_JANSSON_SONAME "libjansson.so.4" CACHE STRING "the file name that jansson's library is loaded by")
target_include_directories(tentacle_host_objects SYSTEM PRIVATE ${JANSSON_INCLUDE_DIRS})
target_compile_definitions(tentacle_host_objects PRIVATE TN_JANSSON_SONAME="${TN_JANSSON_SONAME}")
# what the host's objects link, wherever they are linked
set(TN_HOST_LINK tn_gsl tn_csv tn_inih Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(tentacle_host_objects PUBLIC tentacle m PRIVATE ${TN_HOST_LINK})

add_library(tentacle_host SHARED $<TARGET_OBJECTS:tentacle_host_objects>)
target_include_directories(tentacle_host SYSTEM PUBLIC $<BUILD_INTERFACE:${GSL_INCLUDE_DIRS}>)
target_link_libraries(tentacle_host PUBLIC tentacle m PRIVATE ${TN_HOST_LINK})
# The figures: in the module tentacle-plot.so (lib/tentacle/), which plot_module.c loads on the
# first figure, so that only the commands that draw load PLplot and giflib. -Bsymbolic: the
# module's functions call their own definitions, not the host's forwarders. The host's
# functions it calls are left undefined (no --no-undefined), taken from the program that loads
# it: linking libtentacle-host here would load a second copy of the host into the command.
add_library(tentacle_plot MODULE ${TN_PLOT_MODULE_SOURCES})
target_include_directories(tentacle_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(tentacle_plot SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
target_link_libraries(tentacle_plot PRIVATE tentacle tn_gsl PkgConfig::JANSSON Threads::Threads m)
target_link_options(tentacle_plot PRIVATE -Wl,-Bsymbolic)
set_target_properties(tentacle_plot PROPERTIES PREFIX "" OUTPUT_NAME tentacle-plot
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tentacle INSTALL_RPATH "$ORIGIN/..")
install(TARGETS tentacle_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tentacle)
if(PLPLOT_FOUND)
  target_link_libraries(tentacle_plot PRIVATE PkgConfig::PLPLOT)
  target_compile_definitions(tentacle_plot PRIVATE TN_HAVE_PLPLOT=1)
endif()
if(GIFLIB_FOUND)
  target_link_libraries(tentacle_plot PRIVATE PkgConfig::GIFLIB)
  target_compile_definitions(tentacle_plot PRIVATE TN_HAVE_GIFLIB=1)
endif()
# The sample store: in the module tentacle-store.so (lib/tentacle/), which store_module.c loads on
# the first tn_store_ call, so that the commands that open no store do not load SQLite (whose
# 1,600 symbolic relocations were most of the dynamic loader's work at each start). As the plot
# module, it takes the host's functions from the program that loads it.
add_library(tentacle_store MODULE ${TN_STORE_MODULE_SOURCES})
target_include_directories(tentacle_store PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(tentacle_store SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
target_link_libraries(tentacle_store PRIVATE tentacle PkgConfig::SQLITE m)
target_link_options(tentacle_store PRIVATE -Wl,-Bsymbolic)
set_target_properties(tentacle_store PROPERTIES PREFIX "" OUTPUT_NAME tentacle-store
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tentacle INSTALL_RPATH "$ORIGIN/..")
install(TARGETS tentacle_store LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tentacle)
# NLopt: the host's own searches (the acquisition's local search, the refinement on the model)
# reach NLopt through the module tentacle-nlopt.so (lib/tentacle/), which nlopt_module.c loads on
# the first search, so that the commands that run none do not load libnlopt. The nlopt optimizer
# plugin links NLopt itself.
add_library(tentacle_nlopt MODULE ${TN_NLOPT_MODULE_SOURCES})
target_include_directories(tentacle_nlopt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(tentacle_nlopt PRIVATE PkgConfig::NLOPT)
if(NOT TN_FUZZ)
  target_link_options(tentacle_nlopt PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(tentacle_nlopt PROPERTIES PREFIX "" OUTPUT_NAME tentacle-nlopt
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tentacle)
install(TARGETS tentacle_nlopt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tentacle)
# MPI: every MPI call is in the module tentacle-mpi.so (lib/tentacle/), which mpi_world.c loads
# only under an MPI launcher, so that no other start of the command loads libmpi.
if(TN_HAVE_MPI)
  target_compile_definitions(tentacle_host_objects PRIVATE TN_HAVE_MPI=1)
  add_library(tentacle_mpi MODULE ${TN_MPI_MODULE_SOURCES})
  target_include_directories(tentacle_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include)
  target_include_directories(tentacle_mpi SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
  target_link_libraries(tentacle_mpi PRIVATE MPI::MPI_C Threads::Threads)
  set_target_properties(tentacle_mpi PROPERTIES PREFIX "" OUTPUT_NAME tentacle-mpi
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tentacle)
  install(TARGETS tentacle_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tentacle)
endif()
set_target_properties(tentacle_host PROPERTIES OUTPUT_NAME tentacle-host VERSION ${PROJECT_VERSION}
  SOVERSION 0 LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_executable(tentacle_cli ${TN_CLI_SOURCES})
set_target_properties(tentacle_cli PROPERTIES OUTPUT_NAME tentacle
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(tentacle_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the host's objects linked in (above), their functions exported for the host's modules
target_link_libraries(tentacle_cli PRIVATE tentacle_host_objects tentacle ${TN_HOST_LINK} m)
target_include_directories(tentacle_cli SYSTEM PRIVATE ${JANSSON_INCLUDE_DIRS})
target_link_options(tentacle_cli PRIVATE "LINKER:--export-dynamic")
# No CBLAS in the command or its libraries (GSL is linked statically, cmake/TentacleDeps.cmake):
# OpenBLAS is loaded (with its threads) only with a plugin that links it, such as mlp or gp.
add_dependencies(tentacle_cli tentacle_plot tentacle_store tentacle_nlopt)
if(TN_HAVE_MPI)
  add_dependencies(tentacle_cli tentacle_mpi)
endif()

install(TARGETS tentacle EXPORT tentacleTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_target_properties(tentacle_host PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS tentacle_host LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set_target_properties(tentacle_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS tentacle_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Where the build tree's layout is the install's (bin/ and lib/), the command and libtentacle-host
# are built with their install RUNPATHs ($ORIGIN-relative): a build RUNPATH that install edits in
# place gets an empty entry from CMake (".../build/lib:", room for the edit), which makes the
# loader look for each library in the current folder too, 48 failed openat calls at each start
# of the command (issue 17).
if(CMAKE_INSTALL_LIBDIR STREQUAL "lib" AND CMAKE_INSTALL_BINDIR STREQUAL "bin")
  set_target_properties(tentacle_cli tentacle_host PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
endif()
