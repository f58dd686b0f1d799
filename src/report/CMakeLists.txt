dgpos_module(report DEPS core io)
