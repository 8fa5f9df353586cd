# Footage decode/encode and image-based blob metrics (OpenCV, ffmpeg) arrive with the footage issue.
# The target exists so the layout and the link graph are fixed from the start; video never links the engine.
add_library(cohesim_video INTERFACE)
