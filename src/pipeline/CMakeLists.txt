dgpos_module(pipeline DEPS core geodesy signal wavelet ins gnss photo fusion sim io report)
