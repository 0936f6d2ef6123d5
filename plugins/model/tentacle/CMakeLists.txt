# The default model: MODEL.md's "tentacle", physically consistent strip theory.
tn_add_plugin(tentacle SOURCES tentacle.c tentacle_eqs.c)
# The right-hand side's loops are the hot path of every simulation: -O3 (no fast-math, so the
# results are those of -O2, bit for bit).
target_compile_options(tn_plugin_tentacle PRIVATE -O3)
