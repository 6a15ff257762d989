#pragma once
// Each subcommand of `tangle` lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>

#include <string>

namespace tangle::apps {

void addUrdf2MjcfCommand(CLI::App& app);  // cmd_urdf2mjcf.cpp
void addSnapshotCommand(CLI::App& app);   // cmd_snapshot.cpp
void addCheckCommand(CLI::App& app);      // cmd_check.cpp
void addRoadmapCommand(CLI::App& app);    // cmd_roadmap.cpp
void addRingCommand(CLI::App& app);       // cmd_ring.cpp
void addRenderCommands(CLI::App& app);    // cmd_render.cpp: render, execute
void addSolveCommand(CLI::App& app);      // cmd_solve.cpp
void addInstancesCommand(CLI::App& app);  // cmd_instances.cpp

// Physics playback of DIR/plan.json filmed to DIR/frames and DIR/video.mp4 (cmd_render.cpp).
int renderRunDir(const std::string& dir, const std::string& size, double fps, const std::string& camera);

}  // namespace tangle::apps
