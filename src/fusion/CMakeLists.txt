dgpos_module(fusion DEPS core geodesy ins gnss)
