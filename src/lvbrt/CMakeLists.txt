# One static library per module; DEPENDS is the allowed dependency direction
# (docs/ARCHITECTURE.md): base <- geometry <- scene <- io.
configure_file(base/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/lvbrt/base/version.h @ONLY)

lvbrt_add_module(base
  SOURCES base/diagnostics.cpp base/error.cpp base/file_bytes.cpp base/host_memory.cpp base/output_file.cpp
          base/parse_number.cpp
  LIBS PUBLIC TBB::tbb)
target_include_directories(lvbrt_base PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

lvbrt_add_module(geometry
  SOURCES geometry/transform.cpp
  DEPENDS base)

lvbrt_add_module(scene
  SOURCES scene/animation.cpp scene/snapshot.cpp scene/tessellate.cpp scene/framing.cpp scene/pinhole.cpp
          scene/builtin_scenes.cpp scene/scene_description.cpp
  DEPENDS geometry)

lvbrt_add_module(io
  SOURCES io/aff_lexer.cpp io/aff_cursor.cpp io/aff_keyframes.cpp io/aff_reader.cpp io/ply_reader.cpp io/obj_reader.cpp
          io/image_reader.cpp io/scene_loader.cpp
  DEPENDS scene
  LIBS PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB)

# accel sees only geometry: it is given triangles, never the scene.
lvbrt_add_module(accel
  SOURCES accel/kdtree_build.cpp accel/kdtree_events.h accel/kdtree_memory.h accel/kdtree_subtree.h accel/kdtree_traverse.cpp
          accel/kdtree_packet.cpp accel/kdtree_config.cpp accel/clip.cpp
          accel/embree_scene.cpp accel/kdtree_io.cpp
  DEPENDS geometry
  LIBS PRIVATE embree)

# lvb: light visibility bits over the kd-tree (uses accel and scene).
lvbrt_add_module(lvb
  SOURCES lvb/shaft.cpp lvb/lvb_builder.cpp lvb/lvb_file.cpp lvb/lvb_mode.cpp lvb/hit_rays.cpp
  DEPENDS accel scene)

# visibility: per-triangle visibility classes over the kd-tree's triangles (beside lvb).
lvbrt_add_module(visibility
  SOURCES visibility/shadow_shaft.cpp visibility/triangle_classes.cpp visibility/class_file.cpp
  DEPENDS accel)

# render: rays, shading, images, LVB culling (uses lvb, visibility, accel and scene; never sim).
lvbrt_add_module(render
  SOURCES render/ray_sets.cpp render/image.cpp render/texture_sampler.cpp render/surface.cpp
          render/render_stats.cpp render/render_options.cpp render/renderer.cpp render/lvb_shadow_policy.cpp
          render/class_shadow_policy.cpp render/class_ceiling.cpp render/shadow_cache.cpp
          render/light_test_map.cpp render/shadow_workload.cpp render/image_file.cpp
  LIBS PRIVATE PkgConfig::STB OpenEXR::OpenEXR
  DEPENDS lvb visibility accel scene)

# The hardware simulator (sim/core, sim/cache, sim/dram, later sim/units) has its own file.
add_subdirectory(sim)

# Everything the library offers, for the CLI, tests and benchmarks.
add_library(lvbrt INTERFACE)
target_link_libraries(lvbrt INTERFACE lvbrt_io lvbrt_accel lvbrt_lvb lvbrt_visibility lvbrt_render lvbrt_sim)
