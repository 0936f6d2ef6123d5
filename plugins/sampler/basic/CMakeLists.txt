tn_add_plugin(samplers SOURCES samplers.c LIBS tn_gsl)
