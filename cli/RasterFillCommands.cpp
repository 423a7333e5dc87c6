// Placeholder: the fill subcommands of `sightline raster` land here.
#include "cli/RasterCommand.h"

namespace sightline {

void addRasterFillCommands(CLI::App& /*raster*/, std::function<int()>& /*run*/) {}

} // namespace sightline
