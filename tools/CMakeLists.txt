# Offline tools: evaluation, scene synthesis and image-pair tools that are not flight code.
# They may link the simulated world (platform/sim); nothing under apps/ does.
add_subdirectory(vision)
