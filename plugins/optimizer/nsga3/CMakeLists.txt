# NSGA-III (Deb and Jain 2014), with an external archive of the non-dominated points.
tn_add_plugin(nsga3 SOURCES nsga3.c refdirs.c niching.c variation.c archive.c LIBS tn_gsl_cblas)
