# The tentacle model family: one shared object for `tentacle` (MODEL.md's physically consistent
# strip theory, the default) and `tentacle-legacy` (the public Python code's numerics, quirk for
# quirk), which share their parameter table and checks (family.c).
tn_add_plugin(tentacle SOURCES family.c tentacle.c tentacle_eqs.c actuation.c servo.c
              base_torque.c legacy.c
              legacy_eqs.c)
# tentacle's right-hand side's loops are the hot path of every simulation: -O3 (no fast-math, so
# the results are those of -O2, bit for bit).
set_source_files_properties(tentacle.c tentacle_eqs.c base_torque.c PROPERTIES COMPILE_OPTIONS "-O3")
# tentacle-legacy had a file of its own before (tentacle-legacy.so): left in a build or install
# folder, it would be loaded first and refuse this whole file for the name tentacle-legacy.
file(REMOVE ${TN_PLUGIN_BUILD_DIR}/tentacle-legacy.so)
install(CODE "file(REMOVE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${TN_PLUGIN_INSTALL_DIR}/tentacle-legacy.so\")")
