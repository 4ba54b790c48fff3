# The parts module: see parts/README.md. Targets are added with asmv_add_library().
