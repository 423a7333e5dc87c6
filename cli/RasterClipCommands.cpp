// Placeholder: the clip subcommands of `sightline raster` land here.
#include "cli/RasterCommand.h"

namespace sightline {

void addRasterClipCommands(CLI::App& /*raster*/, std::function<int()>& /*run*/) {}

} // namespace sightline
