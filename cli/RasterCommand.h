// `sightline raster ...`: one subcommand group per family of 2D algorithms (docs/cli.md).
// Each family registers its subcommands on the `raster` app and sets `run` when chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace sightline {

// line, aaline, circle, ellipse, curve (#2-#5, #12).
void addRasterLineCommands(CLI::App& raster, std::function<int()>& run);
// fill, seedfill, encode (#6-#11).
void addRasterFillCommands(CLI::App& raster, std::function<int()>& run);
// clip-line, clip-polygon, convex, transform (#13-#19, #43).
void addRasterClipCommands(CLI::App& raster, std::function<int()>& run);
// card -o CARD.png: every algorithm on one labelled test card.
void addRasterCardCommand(CLI::App& raster, std::function<int()>& run);

} // namespace sightline
