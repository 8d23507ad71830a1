# Components: the runtime first, then each component (a middleware-free core library, a thin
# node over it, tests, and a README).
add_subdirectory(runtime)
add_subdirectory(conversions)
add_subdirectory(projector_output)

# Each component's node library, standalone executable and index entry come from
# mpar_add_component(); the index is written once every component has registered.
mpar_write_component_index()
