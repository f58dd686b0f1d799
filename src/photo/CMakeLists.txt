dgpos_module(photo DEPS core geodesy)
