#pragma once

#include <CLI/CLI.hpp>

namespace lvbrt::cli {

/// `lvbrt info SCENE`: what a scene holds.
void register_info(CLI::App& app);

/// `lvbrt render SCENE -o out.png`: the Whitted renderer.
void register_render(CLI::App& app);

/// `lvbrt lvb SCENE`: the LVB preprocess report.
void register_lvb(CLI::App& app);

/// `lvbrt classes SCENE`: the per-triangle visibility classes report.
void register_classes(CLI::App& app);

/// `lvbrt bench accel SCENE`: kd-tree against Embree.
void register_bench(CLI::App& app);
/// `lvbrt bench lvb SCENE`: the shadow pass with LVB culling against Embree (under `bench`).
void register_bench_lvb(CLI::App& bench);

/// `lvbrt sim-mem TRACE | --synthetic KIND`: the simulated memory system on a trace.
void register_sim_mem(CLI::App& app);

/// `lvbrt sim SCENE`: a frame on the simulated T&I engine.
void register_sim(CLI::App& app);

}  // namespace lvbrt::cli
