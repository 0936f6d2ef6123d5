# ARKODE (SUNDIALS): arkode-erk (explicit Runge-Kutta) and arkode-dirk (diagonally implicit).
tn_add_plugin(arkode SOURCES arkode.c LIBS tn_sundials)
