# Hardware simulator modules. Placeholder until the memory system lands.
add_library(lvbrt_sim INTERFACE)
target_link_libraries(lvbrt_sim INTERFACE lvbrt_base)
