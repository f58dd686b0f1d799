dgpos_module(ins DEPS core geodesy)
