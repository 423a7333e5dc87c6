// `sightline raster`: the 2D algorithms of raster/, one call each, JSON on stdout.
#include "cli/RasterCommand.h"
#include "cli/Commands.h"

namespace sightline {

void addRasterCommand(CLI::App& app, std::function<int()>& run) {
    CLI::App* raster = app.add_subcommand("raster", "run one 2D raster algorithm; JSON on stdout");
    raster->require_subcommand(1);
    addRasterLineCommands(*raster, run);
    addRasterFillCommands(*raster, run);
    addRasterClipCommands(*raster, run);
    addRasterCardCommand(*raster, run);
}

} // namespace sightline
