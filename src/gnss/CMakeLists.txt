dgpos_module(gnss DEPS core geodesy)
