# MODEL.md's "tentacle-legacy": the public Python code's numerics, quirk for quirk.
tn_add_plugin(tentacle-legacy SOURCES legacy.c legacy_eqs.c)
