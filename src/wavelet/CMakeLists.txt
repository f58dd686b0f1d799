dgpos_module(wavelet DEPS core signal)
