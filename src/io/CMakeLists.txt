dgpos_module(io DEPS core geodesy gnss photo sim LIBS yaml-cpp nlohmann_json::nlohmann_json)
