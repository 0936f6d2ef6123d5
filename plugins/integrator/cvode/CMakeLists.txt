# CVODE (SUNDIALS): the family cvode-bdf (the default integrator) and cvode-adams.
tn_add_plugin(cvode SOURCES cvode.c cvode_fast.c cvode_band.c LIBS tn_sundials)
# The per-element kernels are vectorised at -O3 (with run-time alias checks).
set_source_files_properties(cvode_fast.c PROPERTIES COMPILE_OPTIONS "-O3")
