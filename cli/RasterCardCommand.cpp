// Placeholder: the card subcommands of `sightline raster` land here.
#include "cli/RasterCommand.h"

namespace sightline {

void addRasterCardCommand(CLI::App& /*raster*/, std::function<int()>& /*run*/) {}

} // namespace sightline
