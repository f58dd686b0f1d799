dgpos_module(gnss DEPS core geodesy LIBS nlohmann_json::nlohmann_json)
