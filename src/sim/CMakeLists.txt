dgpos_module(sim DEPS core geodesy signal ins gnss photo)
