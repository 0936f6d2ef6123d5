# mlp: a multi-layer perceptron surrogate (Adam, early stopping); products with CBLAS's bits.
tn_add_plugin(mlp SOURCES mlp.c mlp_ahead.c mlp_mp.c mlp_net.c mlp_gemm.c mlp_exp.c mlp_io.c mlp_pool.c mlp_par.c mlp_pick.c
              mlp_single.c mlp_single_kern.c ../blas_one.c LIBS tn_gsl PkgConfig::OPENBLAS Threads::Threads)
# precision = single takes tanh and exp sixteen lanes wide from glibc's vector math library
# where there is one (else libm's scalar tanhf and expf).
find_library(TN_LIBMVEC mvec)
if(TN_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(tn_plugin_mlp PRIVATE ${TN_LIBMVEC})
  target_compile_definitions(tn_plugin_mlp PRIVATE MLP_HAVE_MVEC=1)
endif()
# The Adam update and the activations are element-wise loops: let the compiler vectorise them
# (sqrt without errno). Neither flag changes a result: no reassociation, IEEE sqrt either way.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tn_plugin_mlp PRIVATE -O3 -fno-math-errno)
endif()
