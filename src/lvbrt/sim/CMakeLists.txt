# Hardware simulator (tni-simulator.md §2): one static library per layer, linked only to what
# it may use (style-examples.md §6): core <- dram, core <- cache, {cache, dram} <- memsys.
lvbrt_add_module(sim_core
  SOURCES core/engine.cpp core/stats.cpp
  DEPENDS base
  LIBS PUBLIC nlohmann_json::nlohmann_json)

# sim/dram sees sim/core only: no ray or cache types.
lvbrt_add_module(sim_dram
  SOURCES dram/dram_timing.cpp dram/address_map.cpp dram/scheduler.cpp dram/dram_channel.cpp dram/dram.cpp
  DEPENDS sim_core)

# sim/cache talks to memory through sim/core's MemoryPort, never to sim/dram directly.
lvbrt_add_module(sim_cache
  SOURCES cache/cache_config.cpp cache/tag_array.cpp cache/l1_cache.cpp cache/l2_cache.cpp
  DEPENDS sim_core)

# The assembled memory system: configuration (TOML), wiring, traces and the trace front end.
lvbrt_add_module(sim_memsys
  SOURCES memsys/memory_config.cpp memsys/memory_system.cpp memsys/trace.cpp memsys/trace_replay.cpp
  DEPENDS sim_cache sim_dram
  LIBS PUBLIC tomlplusplus::tomlplusplus)

# The units that drive the memory system: the T&I engine's dispatcher, TRV, LIST and IST
# units, the scene's memory image and whole frames. The only part of sim that sees the ray
# tracer: it runs the software traversal's own code (accel) and the LVB bits (lvb).
lvbrt_add_module(sim_units
  SOURCES units/tni_config.cpp units/scene_image.cpp units/tni_machine.cpp units/tni_frame.cpp
  DEPENDS sim_memsys lvb accel scene)

add_library(lvbrt_sim INTERFACE)
target_link_libraries(lvbrt_sim INTERFACE lvbrt_sim_core lvbrt_sim_dram lvbrt_sim_cache lvbrt_sim_memsys lvbrt_sim_units)
