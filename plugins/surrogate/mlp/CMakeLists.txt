# mlp: a multi-layer perceptron surrogate (Adam, early stopping); products with CBLAS's bits.
tn_add_plugin(mlp SOURCES mlp.c mlp_net.c mlp_gemm.c mlp_exp.c mlp_io.c mlp_pool.c mlp_par.c ../blas_one.c LIBS tn_gsl PkgConfig::OPENBLAS Threads::Threads)
# The Adam update and the activations are element-wise loops: let the compiler vectorise them
# (sqrt without errno). Neither flag changes a result: no reassociation, IEEE sqrt either way.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tn_plugin_mlp PRIVATE -O3 -fno-math-errno)
endif()
