# The sim module: see sim/README.md. Targets are added with asmv_add_library().
