dgpos_module(core)
