dgpos_module(signal DEPS core LIBS PkgConfig::FFTW3)
