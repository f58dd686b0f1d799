dgpos_module(geodesy DEPS core LIBS ${GeographicLib_LIBRARIES} PROJ::proj)
