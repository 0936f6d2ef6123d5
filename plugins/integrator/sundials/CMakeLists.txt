# SUNDIALS: one shared object for the family cvode-bdf (the default integrator), cvode-adams,
# arkode-erk and arkode-dirk, which share the bridge to tn_ode (sun_glue.c).
tn_add_plugin(sundials SOURCES sun_glue.c cvode.c arkode.c cvode_fast.c cvode_band.c LIBS tn_sundials)
# The per-element kernels are vectorised at -O3 (with run-time alias checks), with AVX2 clones
# chosen at load time; no contraction into FMA, so every processor gives the same bits.
set_source_files_properties(cvode_fast.c PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
