# SUNDIALS: two shared objects, which share the bridge to tn_ode (sun_glue.c): sundials.so for
# cvode-bdf (the default integrator) and cvode-adams, sundials_arkode.so for arkode-erk and
# arkode-dirk, so that a simulation with CVODE does not load ARKODE (issue 17: start-up). The
# file names keep the plugins' order in the registry (files are read in name order).
tn_add_plugin(sundials SOURCES sun_glue.c cvode.c cvode_fast.c cvode_band.c LIBS tn_sundials_cvode)
tn_add_plugin(sundials_arkode SOURCES sun_glue.c arkode.c LIBS tn_sundials_arkode)
target_compile_definitions(tn_plugin_sundials_arkode PRIVATE TN_SUN_ARKODE=1)
# The per-element kernels are vectorised at -O3 (with run-time alias checks), with AVX2 clones
# chosen at load time; no contraction into FMA, so every processor gives the same bits.
set_source_files_properties(cvode_fast.c PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
