dgpos_module(io DEPS core geodesy gnss photo ins fusion LIBS yaml-cpp nlohmann_json::nlohmann_json)
