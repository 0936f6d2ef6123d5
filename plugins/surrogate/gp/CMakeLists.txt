# gp: a Gaussian-process surrogate (LAPACKE Cholesky, NLopt hyperparameters).
tn_add_plugin(gp SOURCES gp.c gp_lik.c ../blas_one.c LIBS tn_gsl PkgConfig::LAPACKE PkgConfig::NLOPT
  PkgConfig::OPENBLAS Threads::Threads)
