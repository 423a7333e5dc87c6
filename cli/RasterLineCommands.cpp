// Placeholder: the line subcommands of `sightline raster` land here.
#include "cli/RasterCommand.h"

namespace sightline {

void addRasterLineCommands(CLI::App& /*raster*/, std::function<int()>& /*run*/) {}

} // namespace sightline
