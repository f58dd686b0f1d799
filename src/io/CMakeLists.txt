dgpos_module(io DEPS core geodesy gnss photo LIBS yaml-cpp nlohmann_json::nlohmann_json)
