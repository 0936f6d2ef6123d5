# The default model: MODEL.md's "tentacle", physically consistent strip theory.
tn_add_plugin(tentacle SOURCES tentacle.c tentacle_eqs.c)
