# The rank's renderer, in layers; each folder is one library and links only the layers below it:
#   settings → scene → config → gl → gpu → passes → render → frame → reference → app
# (tests/layers_test.py fails on an include that goes up or across).
add_subdirectory(settings)
add_subdirectory(scene)
add_subdirectory(config)
add_subdirectory(gl)
add_subdirectory(gpu)
add_subdirectory(passes)
add_subdirectory(render)
add_subdirectory(frame)
add_subdirectory(reference)
add_subdirectory(app)
