# The robots module: see robots/README.md. Targets are added with asmv_add_library().
