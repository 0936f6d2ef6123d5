# CVODE (SUNDIALS): the family cvode-bdf (the default integrator) and cvode-adams.
tn_add_plugin(cvode SOURCES cvode.c LIBS tn_sundials)
