# GSL's odeiv2: one shared object for the family gsl-msbdf, gsl-bsimp, gsl-rk8pd and gsl-rkf45,
# a second library to compare SUNDIALS with (tentacle bench integrators).
tn_add_plugin(gsl SOURCES gsl_odeiv.c LIBS tn_gsl_cblas)
