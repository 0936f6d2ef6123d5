# The analytic test problems as models (ZDT1, DTLZ2 with 2 or 3 objectives, Branin-Currin),
# and the `none` waveform they run with: a study on a problem with a known front.
tn_add_plugin(testproblems SOURCES testproblems.c problems.c)
