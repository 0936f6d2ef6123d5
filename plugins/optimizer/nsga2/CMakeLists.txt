# NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002).
tn_add_plugin(nsga2 SOURCES nsga2.c variation.c survival.c LIBS tn_gsl)
