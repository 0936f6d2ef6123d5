# The dependencies, as imported targets. scripts/install-deps installs them on Debian.
find_package(PkgConfig REQUIRED)
option(TN_SHARED_DEPS "link GSL, inih and libcsv as shared libraries even where their archives exist" OFF)
find_package(Threads REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
pkg_check_modules(GIFLIB IMPORTED_TARGET libgif)
pkg_check_modules(CHECK IMPORTED_TARGET check)

# Small libraries that every start of the command would load (inih, libcsv) are linked statically
# where the distribution ships the archive: one shared object fewer each to open, map and
# relocate at each start (issue 17; docs/benchmarks.md, "Start-up"). The target that links one
# (libtentacle-host) has a hidden copy (--exclude-libs), and no ini or csv handle crosses its
# API. (Debian's libjansson.a is not PIC, so jansson stays shared; the host and the command load
# it on their first JSON call, core/json_lazy.c.) -DTN_SHARED_DEPS=ON links the shared libraries
# instead.
# tn_prefer_static(TARGET ARCHIVE SHARED_TARGET_OR_LIB INCLUDE_DIRS)
function(tn_prefer_static target archive shared incdirs)
  string(MAKE_C_IDENTIFIER "TN_STATIC_${archive}" var)
  find_library(${var} NAMES ${archive})
  add_library(${target} INTERFACE)
  target_include_directories(${target} SYSTEM INTERFACE ${incdirs})
  if(${var} AND NOT TN_SHARED_DEPS)
    target_link_libraries(${target} INTERFACE ${${var}})
    target_link_options(${target} INTERFACE "LINKER:--exclude-libs,${archive}")
  else()
    target_link_libraries(${target} INTERFACE ${shared})
  endif()
endfunction()

# libcsv (the output folder's CSV reader, core/report_csv.c) has no pkg-config file.
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIB csv REQUIRED)
tn_prefer_static(tn_csv libcsv.a ${CSV_LIB} "${CSV_INCLUDE_DIR}")
tn_prefer_static(tn_inih libinih.a PkgConfig::INIH "${INIH_INCLUDE_DIRS}")

# GSL, for what each target uses of it (random streams, Sobol and Halton sequences, odeiv2, LU).
# Linked statically where the distribution ships libgsl.a (Debian's is PIC), each library, module
# and program with its own hidden copy (--exclude-libs) of the few objects it calls: none of them
# then NEEDs libgsl.so, whose undefined CBLAS symbols would make every start load a CBLAS
# (OpenBLAS: 5 ms). No GSL object crosses a module boundary (the runtime's tn_rng is opaque), and
# what needs GSL's CBLAS (its linear algebra: the gsl integrator, nsga3) links tn_gsl_cblas,
# OpenBLAS, as it bound before. Without libgsl.a (or with TN_SHARED_DEPS, below): the shared
# library with OpenBLAS, as before.
# (GSL's pkg-config links gslcblas; the surrogates use OpenBLAS's CBLAS instead.)
find_library(GSL_STATIC_LIB NAMES libgsl.a)
find_library(GSL_ONLY_LIB gsl REQUIRED)
add_library(tn_gsl INTERFACE)
target_include_directories(tn_gsl INTERFACE ${GSL_INCLUDE_DIRS})
add_library(tn_gsl_cblas INTERFACE)
target_link_libraries(tn_gsl_cblas INTERFACE tn_gsl PkgConfig::OPENBLAS)
if(GSL_STATIC_LIB AND NOT TN_SHARED_DEPS)
  target_link_libraries(tn_gsl INTERFACE ${GSL_STATIC_LIB} m)
  target_link_options(tn_gsl INTERFACE "LINKER:--exclude-libs,libgsl.a")
else()
  target_link_libraries(tn_gsl INTERFACE ${GSL_ONLY_LIB} PkgConfig::OPENBLAS m)
endif()

# SUNDIALS: the optimised static build of scripts/build-sundials where it is (TN_SUNDIALS_PREFIX),
# else the distribution's shared libraries (Debian's are compiled without optimisation: the same
# results, simulations about 20% slower; docs/benchmarks.md, "Seventh round"). The static
# archives are PIC and linked with hidden copies (--exclude-libs), as GSL's above.
# (the environment's TN_SUNDIALS_PREFIX, as scripts/build-sundials reads it, sets the default)
set(tn_sundials_default "/opt/tentacle/sundials")
if(DEFINED ENV{TN_SUNDIALS_PREFIX})
  set(tn_sundials_default "$ENV{TN_SUNDIALS_PREFIX}")
endif()
set(TN_SUNDIALS_PREFIX "${tn_sundials_default}" CACHE PATH
    "where scripts/build-sundials installed SUNDIALS (used when it holds libsundials_cvode.a)")
set(tn_sundials_libs sundials_cvode sundials_arkode sundials_nvecserial sundials_sunmatrixdense
    sundials_sunmatrixband sundials_sunlinsoldense sundials_sunlinsolband sundials_sunnonlinsolnewton)
add_library(tn_sundials INTERFACE)
if(EXISTS "${TN_SUNDIALS_PREFIX}/lib/libsundials_cvode.a" AND EXISTS "${TN_SUNDIALS_PREFIX}/include/cvode/cvode.h")
  set(TN_SUNDIALS_FROM "${TN_SUNDIALS_PREFIX} (static, optimised)")
  target_include_directories(tn_sundials SYSTEM BEFORE INTERFACE "${TN_SUNDIALS_PREFIX}/include")
  foreach(lib ${tn_sundials_libs})
    string(TOUPPER ${lib} LIBVAR)
    set(${LIBVAR}_LIB "${TN_SUNDIALS_PREFIX}/lib/lib${lib}.a")
    target_link_options(tn_sundials INTERFACE "LINKER:--exclude-libs,lib${lib}.a")
  endforeach()
else()
  set(TN_SUNDIALS_FROM "the system (not optimised: run scripts/build-sundials)")
  foreach(lib ${tn_sundials_libs})
    string(TOUPPER ${lib} LIBVAR)
    find_library(${LIBVAR}_LIB ${lib} REQUIRED)
  endforeach()
endif()
# SUNDIALS' vectors, matrices and solvers, then CVODE or ARKODE on top: each of the two plugin
# files links only its integrator's library (the sanitizer builds link without --as-needed, so
# a library listed is a library loaded)
target_link_libraries(tn_sundials INTERFACE
  ${SUNDIALS_NVECSERIAL_LIB} ${SUNDIALS_SUNMATRIXDENSE_LIB} ${SUNDIALS_SUNMATRIXBAND_LIB}
  ${SUNDIALS_SUNLINSOLDENSE_LIB} ${SUNDIALS_SUNLINSOLBAND_LIB} ${SUNDIALS_SUNNONLINSOLNEWTON_LIB} m)
add_library(tn_sundials_cvode INTERFACE)
target_link_libraries(tn_sundials_cvode INTERFACE ${SUNDIALS_CVODE_LIB} tn_sundials)
add_library(tn_sundials_arkode INTERFACE)
target_link_libraries(tn_sundials_arkode INTERFACE ${SUNDIALS_ARKODE_LIB} tn_sundials)

set(TN_HAVE_MPI OFF)
if(NOT TN_MPI STREQUAL "OFF")
  if(TN_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(TN_HAVE_MPI ON)
  endif()
endif()
message(STATUS "tentacle: MPI ${TN_HAVE_MPI}, PLplot ${PLPLOT_FOUND}, giflib ${GIFLIB_FOUND}, Check ${CHECK_FOUND}, SUNDIALS from ${TN_SUNDIALS_FROM}")
