# Single-objective search with NLopt: a global method then a local polish.
tn_add_plugin(nlopt SOURCES nlopt_plugin.c scalarize.c LIBS PkgConfig::NLOPT tn_gsl)
