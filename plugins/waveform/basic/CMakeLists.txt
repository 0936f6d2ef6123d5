# The built-in waveforms: sawtooth, sine, triangle, square, fourier, ramp (one shared object).
tn_add_plugin(waveforms SOURCES waveforms.c)
