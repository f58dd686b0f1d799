dgpos_module(sim DEPS core geodesy signal ins gnss photo LIBS PkgConfig::FFTW3)
